#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "commands.h"
#include "libtopo/joint_centre.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_fit.h"
#include "libtopo/rigid_mutual_information.h"
#include "libtopo/spm_fit.h"
#include "libtopo/topology.h"
#include "mocap_io/assimp_bridge.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"
#include "mocap_io/segment_map.h"
#include "figures.h"
#include "marker_topology.h"
#include "rigid_bodies.h"
#include "segment_points.h"
#include "topology_json.h"

namespace app {
namespace {

struct SkeletonArgs {
  std::string input, segments, markerset, output, json, gltf, root, view = "auto";
  std::string model = "auto";
  std::string weights;  // default: joint, or mi with --model spm
  std::string figures, dot;
  // The most any pair must turn (rms, radians) before a topology is told: T.trc, a held T-pose,
  // turns at most 4.4 degrees; every shared motion recording turns some pair far more.
  double min_rotation = 0.1;
};

// The two coordinate axes along which the markers spread most: the default projection plane
// of the paper's 2-D model.
std::pair<int, int> ViewAxes(const mocap::MarkerRecording& rec, const std::string& view) {
  if (view == "xy") return {0, 1};
  if (view == "xz") return {0, 2};
  if (view == "yz") return {1, 2};
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t t = 0; t < rec.NumFrames(); ++t) {
    for (size_t p = 0; p < rec.NumPoints(); ++p) {
      if (!rec.Present(t, p)) continue;
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], rec.At(t, p, a));
        hi[a] = std::max(hi[a], rec.At(t, p, a));
      }
    }
  }
  int smallest = 0;
  for (int a = 1; a < 3; ++a) {
    if (hi[a] - lo[a] < hi[smallest] - lo[smallest]) smallest = a;
  }
  return smallest == 0 ? std::pair{1, 2} : smallest == 1 ? std::pair{0, 2} : std::pair{0, 1};
}

// The paper's own setting: SPM poses fitted to the markers projected on a plane.
std::vector<topo::PoseTrack> SpmTracks(const mocap::MarkerRecording& recording,
                                       const mocap::ResolvedSegments& segments, std::pair<int, int> axes) {
  std::vector<topo::PoseTrack> tracks;
  for (const auto& segment : SegmentPointsInPlane(recording, segments, axes)) {
    tracks.push_back(topo::FitPoseTrack(segment, {2.0 * 5.0, 50}));
  }
  return tracks;
}

int RunSkeleton(const SkeletonArgs& args) {
  const auto started = std::chrono::steady_clock::now();
  mocap::LoadedRecording loaded;
  mocap::SegmentMap map;
  try {
    // Every output checked before the work, so that a run that cannot write all fails whole.
    for (const std::string& path : {args.output, args.json, args.dot}) {
      if (!path.empty()) mocap::CheckWritable(path);
    }
    if (!args.gltf.empty()) mocap::CheckExportable(args.gltf);
    if (!args.figures.empty()) CheckFiguresDirectory(args.figures);
    loaded = mocap::LoadRecording(args.input);
    map = args.segments.empty() ? mocap::SegmentMapPreset(args.markerset) : mocap::ReadSegmentMap(args.segments);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    spdlog::error("--markerset: {}", e.what());
    return kExitBadInput;
  }
  const mocap::MarkerRecording& rec = loaded.recording;
  if (rec.dims != 3 || loaded.format == mocap::FileFormat::kBvh) {
    spdlog::error("{}: skeleton needs 3-D labelled markers (C3D or TRC); for a BVH use 'topology'",
                  args.input);
    return kExitBadInput;
  }
  const std::string weights = !args.weights.empty() ? args.weights : args.model == "spm" ? "mi" : "joint";
  if (args.model == "spm" && weights == "joint") {
    spdlog::error("--weights joint needs 3-D poses: use --model rigid or auto, or --weights mi");
    return kExitBadInput;
  }
  // A rigid 3-D pose needs 3 markers; the axis model (auto) and the SPM get by with 2.
  const size_t min_markers = args.model == "rigid" ? 3 : 2;
  const mocap::ResolvedSegments resolved = mocap::ResolveSegments(map, rec, min_markers);
  for (const auto& name : resolved.dropped) {
    spdlog::warn("segment {} left out: fewer than {} of its markers", name, min_markers);
  }
  spdlog::info("{}: {} frames, {} segments; {} labels in no segment ignored", args.input,
               rec.NumFrames(), resolved.segments.size(), resolved.unknown.size());
  if (resolved.segments.size() < 2) {
    // The file and the map name different markers: say what the file has, so that a map can be
    // written for it.
    std::string sample;
    for (size_t i = 0; i < resolved.unknown.size() && i < 8; ++i) {
      sample += (i ? ", " : "") + resolved.unknown[i];
    }
    if (resolved.unknown.size() > 8) sample += ", ...";
    spdlog::error("{}: a skeleton needs at least 2 segments with {} of their markers, found {}; {} names "
                  "markers the file does not have{}{}",
                  args.input, min_markers, resolved.segments.size(),
                  args.segments.empty() ? "--markerset " + args.markerset : args.segments,
                  sample.empty() ? "" : " (its labels: " + sample + ")",
                  args.segments.empty() ? ": give a segment map for them with --segments MAP.json" : "");
    return kExitBadInput;
  }
  const topo::JointFitOptions fit_options;
  if (rec.NumFrames() < fit_options.min_frames) {
    spdlog::error("{}: {} frames is too little motion to tell the topology", args.input, rec.NumFrames());
    return kExitTooLittle;
  }
  std::vector<std::string> names;
  for (const auto& s : resolved.segments) names.push_back(s.name);
  if (!args.root.empty() && std::find(names.begin(), names.end(), args.root) == names.end()) {
    spdlog::error("--root {}: no such segment", args.root);
    return kExitBadInput;
  }
  spdlog::info("pose fits of {} segments", names.size());
  const std::vector<topo::RigidTrack> tracks = FitMarkerTracks(rec, resolved);
  for (const auto& t : tracks) {
    if (args.model == "rigid" && t.model != topo::RigidModel::kRigid) {
      spdlog::warn("segment {}: never 3 of its markers in one frame, so only its axis is posed", t.name);
    }
    const size_t posed = static_cast<size_t>(std::count_if(t.poses.begin(), t.poses.end(), [](const auto& p) { return p.has_value(); }));
    spdlog::info("segment {:<11} model {:<5} fit rms {:.2f} mm, {} of {} frames posed", t.name,
                 topo::ToString(t.model), t.rms, posed, t.poses.size());
  }
  // Gaps: no two segments posed together in enough frames to weigh them.
  size_t most_common = 0;
  for (size_t a = 0; a < tracks.size(); ++a) {
    for (size_t b = a + 1; b < tracks.size(); ++b) {
      size_t common = 0;
      for (size_t t = 0; t < tracks[a].poses.size(); ++t) common += tracks[a].poses[t] && tracks[b].poses[t];
      most_common = std::max(most_common, common);
    }
  }
  if (most_common < fit_options.min_frames) {
    spdlog::error("{}: too little motion to tell the topology: no two segments are posed together in more "
                  "than {} of its {} frames, and {} are needed (a segment is posed in a frame where 3 of its "
                  "markers are present, or 2 for its axis alone)",
                  args.input, most_common, rec.NumFrames(), fit_options.min_frames);
    return kExitTooLittle;
  }
  // The joint weights, when they are the tree's: their fits give the turning figures too.
  const bool joint_weights = args.model != "spm" && weights == "joint";
  topo::PairwiseJoints joints;
  if (joint_weights) {
    spdlog::info("joint fits over {} segment pairs", names.size() * (names.size() - 1) / 2);
    joints = topo::JointWeights(tracks, fit_options);
  }
  // A static pose: no pair turns against another enough to locate a joint.
  const double most_turning =
      (joint_weights ? joints.rotation_rms : topo::RelativeRotationRms(tracks, fit_options.min_frames)).maxCoeff();
  if (most_turning < args.min_rotation) {
    spdlog::error("{}: too little motion to tell the topology: no two segments turn against each "
                  "other by more than {:.1f} degrees rms (a static or too short recording; at "
                  "least {:.1f} is needed)",
                  args.input, most_turning * 180.0 / M_PI, args.min_rotation * 180.0 / M_PI);
    return kExitTooLittle;
  }
  // The tree: from the joint weights, or from the MI of 3-D or of SPM poses.
  Eigen::MatrixXd weight_matrix = joints.weight;
  std::vector<topo::PoseTrack> spm_tracks;
  if (args.model == "spm") {
    const auto axes = ViewAxes(rec, args.view);
    spdlog::info("SPM poses in the plane of axes {} and {}, weighed by their MI", "xyz"[axes.first], "xyz"[axes.second]);
    spm_tracks = SpmTracks(rec, resolved, axes);
    weight_matrix = topo::MutualInformationMatrix(spm_tracks);
  } else if (weights == "mi") {
    spdlog::info("3-D rigid poses weighed by their MI");
    weight_matrix = topo::RigidMutualInformationMatrix(tracks);
  }
  const topo::Topology topology =
      topo::TreeFromWeights(names, weight_matrix, SegmentIndex(tracks, args.root.empty() ? "Pelvis" : args.root));
  std::vector<topo::UndirectedEdge> tree;
  std::vector<topo::DirectedEdge> directed;
  for (const auto& e : topology.edges) {
    tree.emplace_back(std::min(e.parent, e.child), std::max(e.parent, e.child));
    directed.push_back({e.parent, e.child});
  }
  const std::vector<double> margins = topo::EdgeMargins(weight_matrix, tree);
  const topo::RecoveredSkeleton skeleton = topo::BuildSkeleton(tracks, directed, topology.root, fit_options);
  const double frame_time = rec.rate > 0 ? 1.0 / rec.rate : 1.0 / 30.0;
  const mocap::Skeleton bvh = ToBvhSkeleton(skeleton, frame_time);

  nlohmann::json report = TopologyToJson(topology);
  report["weights"] = weights;
  report["model"] = args.model;
  const topo::JointChainSummary chain = topo::SummariseJointChain(skeleton);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const int child_segment = topology.edges[e].child;
    size_t s = 0;
    while (skeleton.track[s] != child_segment) ++s;
    const Eigen::Vector3d& mean = chain.mean_position[s];
    report["edges"][e]["joint_centre_mean_mm"] = {mean.x(), mean.y(), mean.z()};
    report["edges"][e]["joint_centre_in_parent_mm"] = {skeleton.joint[s].in_a.x(), skeleton.joint[s].in_a.y(), skeleton.joint[s].in_a.z()};
    report["edges"][e]["joint_fit_rms_mm"] = skeleton.joint[s].rms;
    report["edges"][e]["bone_deviation_rms_mm"] = chain.deviation_rms[s];
    report["edges"][e]["confidence"] = std::isfinite(margins[e]) ? nlohmann::json(margins[e]) : nlohmann::json(nullptr);
  }
  nlohmann::json segments = nlohmann::json::object();
  for (size_t s = 0; s < tracks.size(); ++s) {
    const auto& t = tracks[s];
    if (spm_tracks.empty()) {
      segments[t.name] = {{"model", topo::ToString(t.model)}, {"fit_rms_mm", t.rms}};
    } else {
      // The tree came from the SPM fits; the joints and the BVH's motion from the 3-D ones.
      segments[t.name] = {{"model", "spm"}, {"fit_rms_mm", spm_tracks[s].rms},
                          {"skeleton_model", topo::ToString(t.model)}, {"skeleton_fit_rms_mm", t.rms}};
    }
  }
  report["segment_fits"] = segments;
  try {
    mocap::WriteFileAtomically(args.output, [&](std::ostream& out) { mocap::WriteBvh(out, bvh); });
    if (!args.gltf.empty()) mocap::ExportSkeleton(bvh, args.gltf);
    if (!args.json.empty()) WriteJson(args.json, report);
    if (!args.dot.empty()) WriteDot(args.dot, topology);
    if (!args.figures.empty()) {
      // The stick figure over the markers at the first, middle and last frame, seen in the
      // projection plane.
      const auto [u, v] = ViewAxes(rec, args.view);
      std::vector<StickFrame> frames;
      for (const size_t t : {size_t{0}, rec.NumFrames() / 2, rec.NumFrames() - 1}) {
        StickFrame frame{"frame " + std::to_string(t), {}, {}, {}};
        for (size_t p = 0; p < rec.NumPoints(); ++p) {
          if (rec.Present(t, p)) frame.markers.emplace_back(rec.At(t, p, u), rec.At(t, p, v));
        }
        for (const Eigen::Vector3d& j : topo::JointPositions(skeleton, t)) frame.joints.emplace_back(j[u], j[v]);
        for (size_t s = 0; s < skeleton.names.size(); ++s) {
          if (skeleton.parent[s] >= 0) frame.bones.emplace_back(skeleton.parent[s], static_cast<int>(s));
        }
        frames.push_back(std::move(frame));
      }
      WriteFigures(args.figures, topology, weights == "mi" ? "mutual information" : "joint weight", frames);
    }
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    std::cout << topology.segments[topology.edges[e].parent] << " -> "
              << topology.segments[topology.edges[e].child] << "  (weight " << topology.edges[e].weight
              << ", margin " << margins[e] << ")\n";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  spdlog::info("wrote {} ({} joints, {} frames) in {:.2f} s", args.output, bvh.joints.size(), bvh.num_frames, seconds);
  return kExitOk;
}

}  // namespace

void AddSkeletonCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<SkeletonArgs>();
  CLI::App* cmd = cli.add_subcommand(
      "skeleton",
      "Labelled markers (C3D or TRC) -> skeleton -> BVH. Fits each segment's pose in each frame "
      "(by default 3-D rigid: Kabsch, then Ceres under a Cauchy loss; segments of 2 markers get "
      "an axis without spin; see --model), weighs every pair of segments, takes the maximum "
      "spanning tree (root Pelvis when present, else the tree's centre), fits each joint's centre as the point fixed "
      "in both segments' frames (robust least squares over all frames, then each frame weighed by "
      "its predicted pose noise), and writes the hierarchy "
      "with constant bone offsets and the whole motion.");
  cmd->add_option("INPUT", args->input, "C3D or TRC recording of labelled markers")->required()->check(CLI::ExistingFile);
  auto* segments = cmd->add_option("--segments", args->segments,
                                   R"(Segment map JSON: {"segments": {"SEGMENT": ["LABEL", ...]}})")
                       ->check(CLI::ExistingFile);
  auto* markerset = cmd->add_option("--markerset", args->markerset, "Built-in marker set")
                        ->check(CLI::IsMember({"cmu41", "plugin-gait"}));
  segments->excludes(markerset);
  cmd->add_option("-o,--output", args->output, "BVH to write")->required();
  cmd->add_option("--json", args->json,
                  "Report: segments, the weight matrix (\"mi\"), root, edges with weight, joint "
                  "centre and confidence (margin over the best replacing edge), per-segment model "
                  "and fit RMS in mm");
  cmd->add_option("--gltf", args->gltf, "Also write the skeleton and motion as glTF 2.0 (.gltf/.glb) or Collada (.dae)");
  cmd->add_option("--root", args->root, "Root segment (default Pelvis when present, else the tree's centre)");
  cmd->add_option("--figures", args->figures,
                  "Write mi.svg/png (the weight matrix), tree.svg/png (the tree) and frames.svg/png "
                  "(the skeleton over the markers at three frames, in the --view plane) here");
  cmd->add_option("--dot", args->dot, "Write the tree in Graphviz DOT");
  cmd->add_option("--model", args->model,
                  "Pose model for finding the tree: auto (default: a 3-D rigid pose for every "
                  "segment of 3 or more markers, an axis without spin for those of 2; the log and "
                  "the report say which each got), rigid (3-D rigid only; segments of fewer than "
                  "3 markers are left out) or spm (the paper's 2-D scaled prismatic model of the "
                  "markers projected on the --view plane; implies --weights mi). The joints and "
                  "the BVH's motion always come from the 3-D fits.")
      ->check(CLI::IsMember({"auto", "rigid", "spm"}))
      ->capture_default_str();
  cmd->add_option("--weights", args->weights,
                  "Edge weights: joint (default with 3-D poses: the joint-centre residual of "
                  "O'Brien et al. 2000, credited only once a pair turns 0.02 rad against each "
                  "other) or mi (the paper's mutual information: of 3-D relative motion, its "
                  "kernel comparing how far two motions are from sharing a fixed point, or of "
                  "2-D SPM poses with --model spm)")
      ->check(CLI::IsMember({"joint", "mi"}));
  cmd->add_option("--view", args->view,
                  "Projection plane for --model spm and the figures: xy, xz, yz, or auto "
                  "(default: the plane of the two coordinate axes along which the markers spread "
                  "most, which for a standing subject is the frontal or the sagittal plane)")
      ->check(CLI::IsMember({"auto", "xy", "xz", "yz"}))
      ->capture_default_str();
  cmd->callback([args, exit_code, cmd] {
    if (args->segments.empty() && args->markerset.empty()) {
      throw CLI::RequiredError("one of --segments or --markerset");
    }
    (void)cmd;
    *exit_code = RunSkeleton(*args);
  });
}

}  // namespace app
