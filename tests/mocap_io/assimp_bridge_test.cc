#include "mocap_io/assimp_bridge.h"

#include <sstream>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <gtest/gtest.h>

#include "../shared_data.h"
#include "../test_names.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "test_files.h"

namespace mocap {
namespace {

// Largest distance between the same joints' global positions in two skeletons, over frames.
double WorstJointDistance(const Skeleton& a, const Skeleton& b) {
  double worst = 0.0;
  const size_t step = std::max<size_t>(1, a.num_frames / 25);
  for (size_t t = 0; t < a.num_frames; t += step) {
    const auto ga = GlobalPoses(a, t), gb = GlobalPoses(b, t);
    for (size_t j = 0; j < a.joints.size(); ++j) {
      const int k = b.Find(a.joints[j].name);
      if (k < 0) return 1e9;
      worst = std::max(worst, (ga[j].translation() - gb[k].translation()).norm());
    }
  }
  return worst;
}

void ExpectSameHierarchy(const Skeleton& a, const Skeleton& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    const int k = b.Find(a.joints[j].name);
    ASSERT_GE(k, 0) << a.joints[j].name;
    const int pa = a.joints[j].parent, pb = b.joints[k].parent;
    EXPECT_EQ(pa < 0 ? "" : a.joints[pa].name, pb < 0 ? "" : b.joints[pb].name) << a.joints[j].name;
  }
}

class AssimpSamples : public ::testing::TestWithParam<const char*> {};

TEST_P(AssimpSamples, AssimpReadsTheSameSkeletonAsOurReader) {
  REQUIRE_SHARED_DATA(shared);
  const std::string path = (shared / "samples" / GetParam()).string();
  const Skeleton ours = ReadBvh(path);
  const Skeleton theirs = ImportSkeleton(path);
  ExpectSameHierarchy(ours, theirs);
  EXPECT_EQ(theirs.num_frames, ours.num_frames);
  EXPECT_NEAR(theirs.frame_time, ours.frame_time, 1e-6);
  EXPECT_LT(WorstJointDistance(ours, theirs), 1e-3);  // assimp works in single precision
}

TEST_P(AssimpSamples, OurBvhFilesReadBackInAssimp) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const Skeleton ours = ReadBvh((shared / "samples" / GetParam()).string());
  const std::string written = dir.File("written.bvh");
  WriteFileAtomically(written, [&](std::ostream& out) { WriteBvh(out, ours); });
  const Skeleton theirs = ImportSkeleton(written);
  ExpectSameHierarchy(ours, theirs);
  EXPECT_EQ(theirs.num_frames, ours.num_frames);
  EXPECT_LT(WorstJointDistance(ours, theirs), 1e-3);
}

// Every export format read back by assimp: the same joints, frames and motion, and the skinned
// bone mesh (one bone a joint, every vertex bound) that makes viewers show a skeleton.
TEST_P(AssimpSamples, ExportsKeepHierarchyMotionAndTheSkin) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const Skeleton ours = ReadBvh((shared / "samples" / GetParam()).string());
  for (const char* name : {"out.gltf", "out.glb", "out.dae", "out.fbx"}) {
    SCOPED_TRACE(name);
    ExportSkeleton(ours, dir.File(name));
    const Skeleton back = ImportSkeleton(dir.File(name));
    ExpectSameHierarchy(ours, back);
    EXPECT_EQ(back.num_frames, ours.num_frames);
    EXPECT_NEAR(back.frame_time, ours.frame_time, 1e-4);
    EXPECT_LT(WorstJointDistance(ours, back), 1e-2);
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(dir.File(name), 0);
    ASSERT_NE(scene, nullptr) << importer.GetErrorString();
    ASSERT_EQ(scene->mNumMeshes, 1u);
    const aiMesh* mesh = scene->mMeshes[0];
    EXPECT_GT(mesh->mNumFaces, 0u);
    std::set<std::string> bones;
    size_t weights = 0;
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      bones.insert(mesh->mBones[b]->mName.C_Str());
      for (unsigned w = 0; w < mesh->mBones[b]->mNumWeights; ++w) weights += mesh->mBones[b]->mWeights[w].mWeight > 0.5f;
    }
    std::set<std::string> joints;
    for (const auto& j : ours.joints) joints.insert(j.name);
    EXPECT_EQ(bones, joints);
    EXPECT_EQ(weights, mesh->mNumVertices);
  }
  // Only the files asked for (and the .gltf's buffer) are left: no staging directory.
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"out.gltf", "out.bin", "out.glb", "out.dae", "out.fbx"}));
}

INSTANTIATE_TEST_SUITE_P(Clips, AssimpSamples,
                         ::testing::Values("bvh/bandai/dataset-1_run_normal_001.bvh",
                                           "cmu/01_01.bvh"),
                         [](const auto& info) { return testing_names::FileStem(info.param); });

// No FBX sample is shared, so assimp writes one (ASCII FBX) from a BVH clip. Its exporter
// folds the clip's top node into the FBX scene and resamples the keys, so what can be compared
// is the hierarchy below that node and the pose in the first frame.
TEST(Assimp, FbxImportGivesTheHierarchyAndPose) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string clip = (shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh").string();
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(clip, 0);
  ASSERT_NE(scene, nullptr);
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, "fbxa", dir.File("clip.fbx")), AI_SUCCESS) << exporter.GetErrorString();
  const Skeleton ours = ReadBvh(clip);
  const Skeleton fbx = ImportSkeleton(dir.File("clip.fbx"));
  ASSERT_EQ(fbx.joints.size(), ours.joints.size() - 1);
  for (const SkeletonJoint& j : fbx.joints) {
    const int k = ours.Find(j.name);
    ASSERT_GE(k, 1) << j.name;
    const int p = ours.joints[k].parent;
    if (j.parent >= 0) {
      EXPECT_EQ(fbx.joints[j.parent].name, ours.joints[p].name);
    }
  }
  const auto a = GlobalPoses(ours, 0), b = GlobalPoses(fbx, 0);
  const int ha = ours.Find("Hips"), hb = fbx.Find("Hips");
  for (size_t j = 0; j < fbx.joints.size(); ++j) {
    const int k = ours.Find(fbx.joints[j].name);
    EXPECT_LT(((a[k].translation() - a[ha].translation()) - (b[j].translation() - b[hb].translation())).norm(), 1e-2)
        << fbx.joints[j].name;
  }
}

// Why .fbx is written as ASCII FBX: the binary FBX that Debian's assimp writes cannot be read,
// not even by assimp. Should a later assimp mend it, this fails, and .fbx can become binary FBX
// (which Blender's importer needs).
TEST(Assimp, BinaryFbxFromThisAssimpDoesNotReadBack) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile((shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh").string(), 0);
  ASSERT_NE(scene, nullptr);
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, "fbx", dir.File("binary.fbx")), AI_SUCCESS) << exporter.GetErrorString();
  Assimp::Importer reader;
  EXPECT_EQ(reader.ReadFile(dir.File("binary.fbx"), 0), nullptr);
  EXPECT_NE(std::string(reader.GetErrorString()).find("FBX-Tokenize"), std::string::npos) << reader.GetErrorString();
}

TEST(Assimp, UnreadableFileIsAnIoError) {
  testing_files::ScratchDir dir;
  EXPECT_THROW(ImportSkeleton(dir.Write("junk.bvh", "not a bvh")), IoError);
}

TEST(Assimp, UnknownExportExtensionIsAnIoError) {
  Skeleton s;
  s.joints.push_back({"A", -1, Eigen::Vector3d::Zero(), {}, std::nullopt});
  EXPECT_THROW(ExportSkeleton(s, "/tmp/x.obj"), IoError);
}

// What ExportSkeleton would refuse, refused beforehand, and nothing written for what it takes.
TEST(Assimp, CheckExportableRefusesWhatExportWouldAndWritesNothing) {
  testing_files::ScratchDir dir;
  EXPECT_THROW(CheckExportable(dir.File("x.obj")), IoError);
  EXPECT_THROW(CheckExportable("/nonexistent-dir/x.gltf"), IoError);
  for (const char* name : {"x.gltf", "x.glb", "x.dae", "x.fbx"}) EXPECT_NO_THROW(CheckExportable(dir.File(name))) << name;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace mocap
