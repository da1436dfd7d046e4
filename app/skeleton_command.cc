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
  std::string input, segments, markerset, output, json, gltf, root, weights = "joint", view = "auto";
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

// The paper's weights: MI of SPM poses fitted to the markers projected on a plane.
Eigen::MatrixXd SpmMutualInformation(const mocap::MarkerRecording& recording,
                                     const mocap::ResolvedSegments& segments, std::pair<int, int> axes) {
  std::vector<topo::PoseTrack> tracks;
  for (const auto& segment : SegmentPointsInPlane(recording, segments, axes)) {
    tracks.push_back(topo::FitPoseTrack(segment, {2.0 * 5.0, 50}));
  }
  return topo::MutualInformationMatrix(tracks);
}

int RunSkeleton(const SkeletonArgs& args) {
  const auto started = std::chrono::steady_clock::now();
  mocap::LoadedRecording loaded;
  mocap::SegmentMap map;
  try {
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
  const mocap::ResolvedSegments resolved = mocap::ResolveSegments(map, rec, 2);
  for (const auto& name : resolved.dropped) spdlog::warn("segment {} left out: fewer than 2 of its markers", name);
  spdlog::info("{}: {} frames, {} segments; {} labels in no segment ignored", args.input,
               rec.NumFrames(), resolved.segments.size(), resolved.unknown.size());
  if (resolved.segments.size() < 2) {
    spdlog::error("{}: a skeleton needs at least 2 segments with markers, found {}", args.input,
                  resolved.segments.size());
    return kExitTooLittle;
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
  spdlog::info("pose fits and joint fits over {} segment pairs", names.size() * (names.size() - 1) / 2);
  MarkerTopology recovered =
      RecoverMarkerTopology(rec, resolved, args.root.empty() ? "Pelvis" : args.root, fit_options);
  const std::vector<topo::RigidTrack>& tracks = recovered.tracks;
  for (const auto& t : tracks) {
    const size_t posed = static_cast<size_t>(std::count_if(t.poses.begin(), t.poses.end(), [](const auto& p) { return p.has_value(); }));
    spdlog::info("segment {:<11} model {:<5} fit rms {:.2f} mm, {} of {} frames posed", t.name,
                 topo::ToString(t.model), t.rms, posed, t.poses.size());
  }
  // A static pose: no pair turns against another enough to locate a joint.
  const double most_turning = recovered.joints.rotation_rms.maxCoeff();
  if (most_turning < args.min_rotation) {
    spdlog::error("{}: too little motion to tell the topology: no two segments turn against each "
                  "other by more than {:.1f} degrees rms (a static or too short recording; at "
                  "least {:.1f} is needed)",
                  args.input, most_turning * 180.0 / M_PI, args.min_rotation * 180.0 / M_PI);
    return kExitTooLittle;
  }
  Eigen::MatrixXd weights = recovered.joints.weight;
  topo::Topology topology = std::move(recovered.topology);
  if (args.weights == "mi") {
    const auto axes = ViewAxes(rec, args.view);
    spdlog::info("MI of SPM poses in the plane of axes {} and {}", "xyz"[axes.first], "xyz"[axes.second]);
    weights = SpmMutualInformation(rec, resolved, axes);
    std::optional<int> root;
    if (topology.segments[topology.root] == (args.root.empty() ? "Pelvis" : args.root)) root = topology.root;
    topology = topo::TreeFromWeights(names, weights, root);
  }
  std::vector<topo::UndirectedEdge> tree;
  std::vector<topo::DirectedEdge> directed;
  for (const auto& e : topology.edges) {
    tree.emplace_back(std::min(e.parent, e.child), std::max(e.parent, e.child));
    directed.push_back({e.parent, e.child});
  }
  const std::vector<double> margins = topo::EdgeMargins(weights, tree);
  const topo::RecoveredSkeleton skeleton = topo::BuildSkeleton(tracks, directed, topology.root, fit_options);
  const double frame_time = rec.rate > 0 ? 1.0 / rec.rate : 1.0 / 30.0;
  const mocap::Skeleton bvh = ToBvhSkeleton(skeleton, frame_time);

  nlohmann::json report = TopologyToJson(topology);
  report["weights"] = args.weights;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const int child_segment = topology.edges[e].child;
    size_t s = 0;
    while (skeleton.track[s] != child_segment) ++s;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t t = 0; t < skeleton.poses[s].size(); ++t) mean += topo::JointPositions(skeleton, t)[s];
    mean /= static_cast<double>(std::max<size_t>(1, skeleton.poses[s].size()));
    report["edges"][e]["joint_centre_mean_mm"] = {mean.x(), mean.y(), mean.z()};
    report["edges"][e]["joint_centre_in_parent_mm"] = {skeleton.joint[s].in_a.x(), skeleton.joint[s].in_a.y(), skeleton.joint[s].in_a.z()};
    report["edges"][e]["joint_fit_rms_mm"] = skeleton.joint[s].rms;
    report["edges"][e]["bone_deviation_rms_mm"] = topo::JointDeviation(skeleton, s);
    report["edges"][e]["confidence"] = std::isfinite(margins[e]) ? nlohmann::json(margins[e]) : nlohmann::json(nullptr);
  }
  nlohmann::json segments = nlohmann::json::object();
  for (const auto& t : tracks) segments[t.name] = {{"model", topo::ToString(t.model)}, {"fit_rms_mm", t.rms}};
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
      WriteFigures(args.figures, topology, args.weights == "mi" ? "mutual information" : "joint weight", frames);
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
      "Labelled markers (C3D or TRC) -> skeleton -> BVH. Fits each segment's 3-D rigid pose in "
      "each frame (Kabsch, then Ceres under a Cauchy loss; segments of 2 markers get an axis "
      "without spin), weighs every pair of segments, takes the maximum spanning tree (root "
      "Pelvis when present, else the tree's centre), fits each joint's centre as the point fixed "
      "in both segments' frames (robust least squares over all frames), and writes the hierarchy "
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
  cmd->add_option("--weights", args->weights,
                  "Edge weights: joint (default; log of how far two segments move against each "
                  "other over their joint-centre residual, after O'Brien et al. 2000) or mi (the "
                  "paper's mutual information of 2-D SPM poses in the --view plane)")
      ->check(CLI::IsMember({"joint", "mi"}))
      ->capture_default_str();
  cmd->add_option("--view", args->view,
                  "Projection plane for --weights mi: xy, xz, yz, or auto (default: the two axes "
                  "along which the markers spread most)")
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
