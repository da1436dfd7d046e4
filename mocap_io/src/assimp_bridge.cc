#include "mocap_io/assimp_bridge.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include "mocap_io/atomic_file.h"
#include "mocap_io/io_error.h"

namespace mocap {
namespace {

Eigen::Isometry3d ToIsometry(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Drop any scale: a skeleton's joints are rigid.
  Eigen::Matrix3d linear = e.topLeftCorner<3, 3>();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(linear, Eigen::ComputeFullU | Eigen::ComputeFullV);
  pose.linear() = svd.matrixU() * svd.matrixV().transpose();
  pose.translation() = e.topRightCorner<3, 1>();
  return pose;
}

// The key at or before `time` among n sorted keys, and how far towards the next one `time` is
// (0 to 1; 0 past the last key).
template <typename Key>
std::pair<unsigned, float> Bracket(const Key* keys, unsigned n, double time) {
  unsigned k = 0;
  while (k + 1 < n && keys[k + 1].mTime <= time) ++k;
  if (k + 1 >= n || keys[k + 1].mTime <= keys[k].mTime) return {k, 0.0f};
  const auto a = static_cast<float>((time - keys[k].mTime) / (keys[k + 1].mTime - keys[k].mTime));
  return {k, std::clamp(a, 0.0f, 1.0f)};
}

// A node's local transform at `time`: its animation channel where it has one, linear in
// position and spherical in rotation between keys; its rest transform otherwise.
Eigen::Isometry3d Sample(const aiNode* node, const aiNodeAnim* channel, double time) {
  Eigen::Isometry3d pose = ToIsometry(node->mTransformation);
  if (!channel) return pose;
  if (const unsigned n = channel->mNumPositionKeys; n > 0) {
    const aiVectorKey* keys = channel->mPositionKeys;
    const auto [k, a] = Bracket(keys, n, time);
    const aiVector3D v = a > 0.0f ? keys[k].mValue + (keys[k + 1].mValue - keys[k].mValue) * a : keys[k].mValue;
    pose.translation() = Eigen::Vector3d(v.x, v.y, v.z);
  }
  if (const unsigned n = channel->mNumRotationKeys; n > 0) {
    const aiQuatKey* keys = channel->mRotationKeys;
    const auto [k, a] = Bracket(keys, n, time);
    aiQuaternion q = keys[k].mValue;
    if (a > 0.0f) aiQuaternion::Interpolate(q, keys[k].mValue, keys[k + 1].mValue, a);
    pose.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  }
  return pose;
}

// Six channel values for a local pose: position, then Z, Y, X rotations in degrees, so that
// R = Rz Ry Rx as the channel order says.
void AppendChannels(const Eigen::Isometry3d& pose, std::vector<double>& motion) {
  const Eigen::Vector3d t = pose.translation();
  const Eigen::Vector3d zyx = pose.linear().eulerAngles(2, 1, 0) * (180.0 / M_PI);
  motion.insert(motion.end(), {t.x(), t.y(), t.z(), zyx[0], zyx[1], zyx[2]});
}

const std::vector<Channel> kSixChannels{Channel::kXposition, Channel::kYposition,
                                        Channel::kZposition, Channel::kZrotation,
                                        Channel::kYrotation, Channel::kXrotation};

// assimp's exporter id for the path's extension.
std::string ExportFormat(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  const std::string format = extension == ".gltf" ? "gltf2"
                             : extension == ".glb" ? "glb2"
                             : extension == ".dae" ? "collada"
                             // ASCII FBX: the binary writer of Debian's assimp (5.2.5) leaves out
                             // the records' null terminators (assimp issue 4686), and no reader,
                             // assimp's own included, takes what it writes (pinned by a test).
                             : extension == ".fbx" ? "fbxa"
                                                   : "";
  if (format.empty()) {
    throw IoError(path, "", "unknown export format '" + extension + "' (use .gltf, .glb, .dae or .fbx)");
  }
  return format;
}

// A thin bone shape from `from` to `to` (an octahedron, widest a fifth of the way along, its width
// a tenth of its length), as 8 flat triangles: 24 vertices with their face normals.
void AppendBoneShape(const Eigen::Vector3d& from, const Eigen::Vector3d& to, std::vector<Eigen::Vector3d>& vertices,
                     std::vector<Eigen::Vector3d>& normals) {
  const Eigen::Vector3d axis = to - from;
  const double length = axis.norm();
  const Eigen::Vector3d along = axis / length;
  // Two directions across the bone.
  const Eigen::Vector3d helper = std::abs(along.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = along.cross(helper).normalized(), v = along.cross(u);
  const Eigen::Vector3d middle = from + 0.2 * axis;
  const double radius = 0.1 * length;
  const Eigen::Vector3d ring[4] = {middle + radius * u, middle + radius * v, middle - radius * u, middle - radius * v};
  const auto triangle = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    for (const auto* p : {&a, &b, &c}) {
      vertices.push_back(*p);
      normals.push_back(n);
    }
  };
  for (int k = 0; k < 4; ++k) {
    triangle(from, ring[(k + 1) % 4], ring[k]);
    triangle(to, ring[k], ring[(k + 1) % 4]);
  }
}

// The skeleton's rest pose as a skinned mesh: one bone shape for each segment a joint carries
// (towards each child and its end site; a small one at a joint with neither), bound wholly to
// that joint, so that a viewer shows the skeleton moving. Returned with its bones: one a joint,
// its offset matrix the inverse of the joint's rest (bind) transform.
aiMesh* BoneMesh(const Skeleton& skeleton) {
  const size_t n = skeleton.joints.size();
  std::vector<Eigen::Vector3d> rest(n);  // rest positions: offsets summed, no rotation
  std::vector<std::vector<Eigen::Vector3d>> targets(n);
  double total = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const int parent = skeleton.joints[j].parent;
    rest[j] = skeleton.joints[j].offset + (parent >= 0 ? rest[static_cast<size_t>(parent)] : Eigen::Vector3d::Zero());
    if (parent >= 0 && skeleton.joints[j].offset.norm() > 0) {
      targets[static_cast<size_t>(parent)].push_back(skeleton.joints[j].offset);
      total += skeleton.joints[j].offset.norm();
    }
    if (skeleton.joints[j].end_site && skeleton.joints[j].end_site->norm() > 0) {
      targets[j].push_back(*skeleton.joints[j].end_site);
    }
  }
  const double small = n > 1 && total > 0 ? 0.2 * total / static_cast<double>(n - 1) : 1.0;
  std::vector<Eigen::Vector3d> vertices, normals;
  std::vector<std::pair<unsigned, unsigned>> ranges(n);  // per joint: its first vertex and count
  for (size_t j = 0; j < n; ++j) {
    if (targets[j].empty()) targets[j].push_back(Eigen::Vector3d(0, small, 0));
    const auto first = static_cast<unsigned>(vertices.size());
    for (const auto& t : targets[j]) AppendBoneShape(rest[j], rest[j] + t, vertices, normals);
    ranges[j] = {first, static_cast<unsigned>(vertices.size()) - first};
  }
  auto* mesh = new aiMesh();
  mesh->mName = "bones";
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mMaterialIndex = 0;
  mesh->mNumVertices = static_cast<unsigned>(vertices.size());
  mesh->mVertices = new aiVector3D[vertices.size()];
  mesh->mNormals = new aiVector3D[vertices.size()];
  for (size_t k = 0; k < vertices.size(); ++k) {
    mesh->mVertices[k] = aiVector3D(static_cast<ai_real>(vertices[k].x()), static_cast<ai_real>(vertices[k].y()),
                                    static_cast<ai_real>(vertices[k].z()));
    mesh->mNormals[k] = aiVector3D(static_cast<ai_real>(normals[k].x()), static_cast<ai_real>(normals[k].y()),
                                   static_cast<ai_real>(normals[k].z()));
  }
  mesh->mNumFaces = mesh->mNumVertices / 3;
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    mesh->mFaces[f].mNumIndices = 3;
    mesh->mFaces[f].mIndices = new unsigned[3]{3 * f, 3 * f + 1, 3 * f + 2};
  }
  mesh->mNumBones = static_cast<unsigned>(n);
  mesh->mBones = new aiBone*[n];
  for (size_t j = 0; j < n; ++j) {
    auto* bone = new aiBone();
    bone->mName = skeleton.joints[j].name;
    bone->mOffsetMatrix = aiMatrix4x4();  // the inverse of the rest transform, a translation
    bone->mOffsetMatrix.a4 = static_cast<ai_real>(-rest[j].x());
    bone->mOffsetMatrix.b4 = static_cast<ai_real>(-rest[j].y());
    bone->mOffsetMatrix.c4 = static_cast<ai_real>(-rest[j].z());
    bone->mNumWeights = ranges[j].second;
    bone->mWeights = new aiVertexWeight[ranges[j].second];
    for (unsigned k = 0; k < ranges[j].second; ++k) bone->mWeights[k] = aiVertexWeight(ranges[j].first + k, 1.0f);
    mesh->mBones[j] = bone;
  }
  return mesh;
}

}  // namespace

Skeleton ImportSkeleton(const std::string& path) {
  Assimp::Importer importer;
  // FBX: one node a joint, not assimp's helper nodes for each pivot transform.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene || !scene->mRootNode) {
    throw IoError(path, "", std::string("assimp cannot read it: ") + importer.GetErrorString());
  }
  const aiAnimation* animation = scene->mNumAnimations > 0 ? scene->mAnimations[0] : nullptr;
  std::map<std::string, const aiNodeAnim*> channels;
  if (animation) {
    for (unsigned c = 0; c < animation->mNumChannels; ++c) {
      channels[animation->mChannels[c]->mNodeName.C_Str()] = animation->mChannels[c];
    }
  }
  // Which nodes are joints: animated ones, and those between an animated ancestor and an
  // animated descendant. Without animation, every node below the scene root.
  std::map<const aiNode*, bool> has_animated_below;
  const std::function<bool(const aiNode*)> mark = [&](const aiNode* node) {
    bool below = false;
    for (unsigned c = 0; c < node->mNumChildren; ++c) below |= mark(node->mChildren[c]);
    has_animated_below[node] = below;
    return below || channels.count(node->mName.C_Str()) > 0;
  };
  mark(scene->mRootNode);

  Skeleton skeleton;
  std::vector<const aiNode*> nodes;           // per joint
  std::vector<Eigen::Isometry3d> above_root;  // per joint: what its excluded ancestors add
  const std::function<void(const aiNode*, int, bool, const Eigen::Isometry3d&)> visit =
      [&](const aiNode* node, int parent, bool animated_above, const Eigen::Isometry3d& global) {
        const bool animated = channels.count(node->mName.C_Str()) > 0;
        const bool joint = animation ? animated || (animated_above && has_animated_below[node])
                                     : node != scene->mRootNode;
        int index = parent;
        if (joint) {
          index = static_cast<int>(skeleton.joints.size());
          SkeletonJoint j;
          j.name = node->mName.C_Str();
          j.parent = parent;
          j.offset = (parent < 0 ? global * ToIsometry(node->mTransformation)
                                 : ToIsometry(node->mTransformation)).translation();
          j.channels = kSixChannels;
          skeleton.joints.push_back(j);
          nodes.push_back(node);
          above_root.push_back(parent < 0 ? global : Eigen::Isometry3d::Identity());
        } else if (parent >= 0 && node->mNumChildren == 0 && !skeleton.joints[parent].end_site) {
          // A bare leaf under a joint is its tip (a BVH End Site).
          skeleton.joints[parent].end_site = ToIsometry(node->mTransformation).translation();
        }
        const Eigen::Isometry3d below = joint ? Eigen::Isometry3d::Identity()
                                              : global * ToIsometry(node->mTransformation);
        for (unsigned c = 0; c < node->mNumChildren; ++c) {
          visit(node->mChildren[c], index, animated_above || animated, parent < 0 && !joint ? below : Eigen::Isometry3d::Identity());
        }
      };
  visit(scene->mRootNode, -1, false, Eigen::Isometry3d::Identity());
  if (skeleton.joints.empty()) throw IoError(path, "", "the scene has no joints to animate");

  // Sample every frame: at the keys' commonest spacing, from the first key to the last. A reader
  // may add keys between frames (assimp's FBX reader adds one where an Euler angle wraps), so the
  // keys of the channel with the most of them are not the frames.
  double first_key = 0.0, last_key = 0.0;
  std::map<long long, size_t> spacings;  // in millionths of a tick
  bool any_key = false;
  for (const auto& [name, channel] : channels) {
    const auto add = [&](double time, double previous, bool has_previous) {
      first_key = any_key ? std::min(first_key, time) : time;
      last_key = any_key ? std::max(last_key, time) : time;
      any_key = true;
      if (has_previous && time > previous) ++spacings[std::llround((time - previous) * 1e6)];
    };
    for (unsigned k = 0; k < channel->mNumRotationKeys; ++k) {
      add(channel->mRotationKeys[k].mTime, k ? channel->mRotationKeys[k - 1].mTime : 0.0, k > 0);
    }
    for (unsigned k = 0; k < channel->mNumPositionKeys; ++k) {
      add(channel->mPositionKeys[k].mTime, k ? channel->mPositionKeys[k - 1].mTime : 0.0, k > 0);
    }
  }
  std::vector<double> times{first_key};
  if (!spacings.empty()) {
    const auto commonest = std::max_element(spacings.begin(), spacings.end(),
                                            [](const auto& a, const auto& b) { return a.second < b.second; });
    // The span over the whole number of such steps in it: the frames, without the rounding.
    const auto steps = static_cast<size_t>(
        std::max(1LL, std::llround((last_key - first_key) / (static_cast<double>(commonest->first) * 1e-6))));
    times.resize(steps + 1);
    for (size_t k = 0; k <= steps; ++k) {
      times[k] = first_key + (last_key - first_key) * static_cast<double>(k) / static_cast<double>(steps);
    }
  }
  const double ticks = animation && animation->mTicksPerSecond > 0 ? animation->mTicksPerSecond : 25.0;
  skeleton.num_frames = times.size();
  skeleton.frame_time = times.size() > 1 ? (times.back() - times.front()) / (times.size() - 1) / ticks : 0.0;
  skeleton.motion.reserve(times.size() * skeleton.joints.size() * 6);
  for (const double time : times) {
    for (size_t j = 0; j < skeleton.joints.size(); ++j) {
      const auto it = channels.find(skeleton.joints[j].name);
      const Eigen::Isometry3d local = Sample(nodes[j], it == channels.end() ? nullptr : it->second, time);
      AppendChannels(above_root[j] * local, skeleton.motion);
    }
  }
  return skeleton;
}

void CheckExportable(const std::string& path) {
  ExportFormat(path);
  CheckWritable(path);
}

void ExportSkeleton(const Skeleton& skeleton, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const std::string format = ExportFormat(path);
  if (skeleton.joints.empty()) throw IoError(path, "", "the skeleton has no joints");

  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("Scene");
  std::vector<aiNode*> nodes(skeleton.joints.size());
  std::vector<std::vector<aiNode*>> children(skeleton.joints.size() + 1);  // last: the scene's
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    nodes[j] = new aiNode(skeleton.joints[j].name);
    const Eigen::Vector3d& o = skeleton.joints[j].offset;
    nodes[j]->mTransformation = aiMatrix4x4();
    nodes[j]->mTransformation.a4 = static_cast<ai_real>(o.x());
    nodes[j]->mTransformation.b4 = static_cast<ai_real>(o.y());
    nodes[j]->mTransformation.c4 = static_cast<ai_real>(o.z());
    const int parent = skeleton.joints[j].parent;
    children[parent < 0 ? skeleton.joints.size() : static_cast<size_t>(parent)].push_back(nodes[j]);
  }
  const auto attach = [](aiNode* parent, const std::vector<aiNode*>& kids) {
    if (kids.empty()) return;
    parent->mNumChildren = static_cast<unsigned>(kids.size());
    parent->mChildren = new aiNode*[kids.size()];
    for (size_t k = 0; k < kids.size(); ++k) {
      parent->mChildren[k] = kids[k];
      kids[k]->mParent = parent;
    }
  };
  // The skinned bone mesh on the scene's root node (a skinned mesh's node should have no parent
  // transform, which glTF would ignore), with one plain material (readers such as assimp's own
  // refuse a mesh without one).
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  attach(scene->mRootNode, children.back());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) attach(nodes[j], children[j]);
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1]{BoneMesh(skeleton)};
  auto* material = new aiMaterial();
  const aiString material_name("bone");
  material->AddProperty(&material_name, AI_MATKEY_NAME);
  const aiColor4D grey(0.8f, 0.8f, 0.8f, 1.0f);
  material->AddProperty(&grey, 1, AI_MATKEY_COLOR_DIFFUSE);
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1]{material};

  // One animation, a key a frame for every joint; time in seconds (one tick a second), which
  // the Collada exporter writes as it is and the glTF one divides by the tick rate.
  const double frame_time = skeleton.frame_time > 0 ? skeleton.frame_time : 1.0 / 30.0;
  auto* animation = new aiAnimation();
  animation->mName = "motion";
  animation->mTicksPerSecond = 1.0;
  animation->mDuration = skeleton.num_frames > 0 ? (skeleton.num_frames - 1) * frame_time : 0.0;
  animation->mNumChannels = static_cast<unsigned>(skeleton.joints.size());
  animation->mChannels = new aiNodeAnim*[skeleton.joints.size()];
  const std::vector<size_t> starts = skeleton.ChannelStarts();
  const size_t frames = std::max<size_t>(skeleton.num_frames, 1);
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    auto* channel = new aiNodeAnim();
    channel->mNodeName = skeleton.joints[j].name;
    // As many scaling keys as the others: assimp's Collada exporter writes a channel's key
    // sources only when the three counts agree.
    channel->mNumPositionKeys = channel->mNumRotationKeys = channel->mNumScalingKeys =
        static_cast<unsigned>(frames);
    channel->mPositionKeys = new aiVectorKey[frames];
    channel->mRotationKeys = new aiQuatKey[frames];
    channel->mScalingKeys = new aiVectorKey[frames];
    for (size_t t = 0; t < frames; ++t) {
      const Eigen::Isometry3d local =
          skeleton.num_frames > 0 ? LocalPose(skeleton, j, t, starts)
                                  : Eigen::Isometry3d(Eigen::Translation3d(skeleton.joints[j].offset));
      const Eigen::Vector3f p = local.translation().cast<float>();
      const Eigen::Quaternionf q(local.linear().cast<float>());
      const double time = static_cast<double>(t) * frame_time;
      channel->mPositionKeys[t] = aiVectorKey(time, aiVector3D(p.x(), p.y(), p.z()));
      channel->mRotationKeys[t] = aiQuatKey(time, aiQuaternion(q.w(), q.x(), q.y(), q.z()));
      channel->mScalingKeys[t] = aiVectorKey(time, aiVector3D(1, 1, 1));
    }
    animation->mChannels[j] = channel;
  }
  scene->mNumAnimations = 1;
  scene->mAnimations = new aiAnimation*[1]{animation};
  if (format == "fbxa") {
    // assimp's FBX writer turns the duration into the stack's LocalStop in whole seconds (its
    // reader then drops the keys past it): with none, every key is kept. And it takes the frame
    // rate from the scene's TimeMode (14: custom, at CustomFrameRate), 24 a second otherwise.
    animation->mDuration = 0.0;
    scene->mMetaData = aiMetadata::Alloc(2);
    scene->mMetaData->Set(0, "TimeMode", static_cast<int32_t>(14));
    scene->mMetaData->Set(1, "CustomFrameRate", 1.0 / frame_time);
  }

  // Export into a fresh directory beside the target (a .gltf brings its .bin), then move the
  // files into place.
  const fs::path directory = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const fs::path staging = directory / (".mocaptopo-export-" + std::to_string(std::random_device{}()));
  std::error_code ec;
  if (!fs::create_directory(staging, ec)) {
    throw IoError(path, "", "cannot create a temporary directory beside it: " + ec.message());
  }
  const auto cleanup = [&] { fs::remove_all(staging, ec); };
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), format, (staging / target.filename()).string()) != AI_SUCCESS) {
    const std::string reason = exporter.GetErrorString();
    cleanup();
    throw IoError(path, "", "assimp could not export it: " + reason);
  }
  for (const auto& entry : fs::directory_iterator(staging)) {
    fs::rename(entry.path(), directory / entry.path().filename(), ec);
    if (ec) {
      cleanup();
      throw IoError(path, "", "cannot move the exported file into place: " + ec.message());
    }
  }
  cleanup();
}

}  // namespace mocap
