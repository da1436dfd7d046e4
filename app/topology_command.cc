#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include <spdlog/spdlog.h>

#include "commands.h"
#include "libtopo/edge_alternatives.h"
#include "libtopo/joint_centre.h"
#include "libtopo/known_motion.h"
#include "libtopo/rigid_mutual_information.h"
#include "libtopo/spm_fit.h"
#include "libtopo/topology.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/io_error.h"
#include "mocap_io/bvh.h"
#include "mocap_io/points2d.h"
#include "mocap_io/recording_file.h"
#include "figures.h"
#include "pipeline/rigid_bodies.h"
#include "pipeline/segment_points.h"
#include "progress_log.h"
#include "solve_options.h"
#include "topology_json.h"

namespace app {
namespace {

struct TopologyArgs {
  std::string input, json, root, figures, dot;
  std::string weights = "mi";  // BVH input only
  RigidMiArgs rigid_mi;
  int replicas = topo::BootstrapOptions{}.replicas;  // points2d: half-samples for the alternatives
  topo::MutualInformationOptions mi;
  topo::SpmFitOptions fit;
};

std::optional<int> FindRoot(const std::vector<std::string>& names, const std::string& root) {
  for (size_t s = 0; s < names.size(); ++s) {
    if (names[s] == root) return static_cast<int>(s);
  }
  return std::nullopt;
}

// How the MI summed, as the report states it: the way, and when sampled the tolerance on each
// entropy's standard error.
void AddMiMethod(const RigidMiArgs& mi, nlohmann::json& json) {
  json["mi_method"] = mi.method;
  if (mi.method == "sampled") json["mi_tolerance"] = mi.tolerance;
}

// Three frames spread over the recording: first, middle, last.
std::vector<size_t> ShownFrames(size_t frames) { return {0, frames / 2, frames - 1}; }

// What the data cannot decide: each tree edge's replacements that weigh as much in `replicas`
// (resamplings of the frames), and with `exact` (known motion) those that are exact joints as
// the edge is, go into the edge's "alternatives", and into a warning. True for the edges that
// have some.
std::vector<bool> AddAlternatives(const topo::Topology& topology, const std::vector<Eigen::MatrixXd>& replicas,
                                  nlohmann::json& json,
                                  const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>* exact = nullptr) {
  std::vector<topo::UndirectedEdge> tree;
  for (const auto& e : topology.edges) tree.emplace_back(e.parent, e.child);
  auto alternatives = topo::EdgeAlternatives(topology.mi, tree, replicas);
  if (exact) topo::AddExactJointAlternatives(topology.mi, tree, *exact, alternatives);
  std::vector<bool> flagged(tree.size(), false);
  for (size_t e = 0; e < tree.size(); ++e) {
    json["edges"][e]["alternatives"] = AlternativesJson(topology, e, alternatives[e]);
    if (alternatives[e].empty()) continue;
    flagged[e] = true;
    spdlog::warn("edge {} -> {} is not decided by the data: these could replace it: {}",
                 topology.segments[topology.edges[e].parent], topology.segments[topology.edges[e].child],
                 AlternativesText(topology, e, alternatives[e]));
  }
  return flagged;
}

// The MIs resample by half-samples, the joint weights by the block bootstrap: `what` names it.
topo::BootstrapOptions Resamples(const TopologyArgs& args, const std::string& what = "half-sample") {
  topo::BootstrapOptions options;
  options.replicas = args.replicas;
  options.progress =
      CountedProgressLog([what](int done, int total) { return fmt::format("{} {} of {} weighed", what, done, total); });
  return options;
}

int Report(const TopologyArgs& args, const topo::Topology& topology, nlohmann::json json,
           const std::vector<StickFrame>& frames, const std::vector<bool>& flagged = {}) {
  for (const topo::TopologyEdge& e : topology.edges) {
    std::cout << topology.segments[e.parent] << " -> " << topology.segments[e.child]
              << "  (weight " << e.weight << ")\n";
  }
  try {
    if (!args.json.empty()) WriteJson(args.json, json);
    if (!args.dot.empty()) WriteDot(args.dot, topology);
    if (!args.figures.empty()) {
      WriteFigures(args.figures, topology, json["weights"] == "mi" ? "mutual information" : "joint weight", frames,
                   flagged);
    }
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  return kExitOk;
}

// A BVH: every joint a rigid segment with its known global motion (the paper's setting); the
// file's hierarchy is ignored and recovered with the joint-centre weights or the 3-D MI.
int RunBvhTopology(const TopologyArgs& args) {
  mocap::Skeleton skeleton;
  try {
    skeleton = mocap::ReadBvh(args.input);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  const topo::PreparedBodies bodies = topo::PrepareKnownMotion(pipeline::KnownBodies(skeleton));
  for (const std::string& note : bodies.notes) spdlog::info("{}", note);
  std::vector<std::string> names;
  for (const auto& t : bodies.tracks) names.push_back(t.name);
  if (names.size() < 2 || skeleton.num_frames < topo::JointFitOptions{}.min_frames) {
    spdlog::error("{}: too little motion to tell the topology ({} segments, {} frames)", args.input,
                  names.size(), skeleton.num_frames);
    return kExitTooLittle;
  }
  std::optional<int> root;
  if (!args.root.empty() && !(root = FindRoot(names, args.root))) {
    spdlog::error("--root {}: no such segment", args.root);
    return kExitBadInput;
  }
  const bool mi = args.weights == "mi";
  spdlog::info("{} over {} segment pairs", mi ? "3-D MI" : "joint fits", names.size() * (names.size() - 1) / 2);
  if (args.replicas > 0) {
    spdlog::info("{} {} of the frames for each edge's alternatives", args.replicas,
                 mi ? "half-samples" : "bootstrap replicas");
  }
  Eigen::MatrixXd weights;
  std::vector<Eigen::MatrixXd> replicas;
  if (mi) {
    weights = topo::RigidMutualInformationMatrix(bodies.tracks, ToRigidMiOptions(args.rigid_mi));
    if (args.replicas > 0) {
      replicas = topo::HalfSampleRigidMutualInformation(bodies.tracks, ToRigidMiOptions(args.rigid_mi), Resamples(args));
    }
  } else if (args.replicas > 0) {
    // The weights from the bootstrap's own robust fits: fitting each pair is most of the time.
    topo::PairwiseJoints whole;
    replicas = topo::BootstrapJointWeights(bodies.tracks, {}, {}, Resamples(args, "bootstrap replica"), &whole);
    weights = std::move(whole.weight);
  } else {
    weights = topo::JointWeights(bodies.tracks).weight;
  }
  const topo::Topology topology = topo::TreeFromWeights(names, weights, root);
  nlohmann::json json = TopologyToJson(topology);
  json["weights"] = args.weights;
  if (mi) AddMiMethod(args.rigid_mi, json);
  json["notes"] = bodies.notes;
  const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> exact = topo::ExactJoints(bodies.tracks);
  const std::vector<bool> flagged = AddAlternatives(topology, replicas, json, &exact);
  // Seen from the front (BVH's x and y): bone ends as markers, segment origins as joints.
  std::vector<StickFrame> frames;
  for (const size_t t : ShownFrames(skeleton.num_frames)) {
    StickFrame frame{"frame " + std::to_string(t), {}, {}, {}};
    for (const auto& track : bodies.tracks) {
      const Eigen::Isometry3d& pose = *track.poses[t];
      frame.joints.emplace_back(pose.translation().x(), pose.translation().y());
      for (const auto& p : track.model_points) {
        const Eigen::Vector3d w = pose * p;
        frame.markers.emplace_back(w.x(), w.y());
      }
    }
    for (const auto& e : topology.edges) frame.bones.emplace_back(e.parent, e.child);
    frames.push_back(std::move(frame));
  }
  return Report(args, topology, std::move(json), frames, flagged);
}

int RunTopology(const TopologyArgs& args) {
  try {
    // Every output checked before the work, so that a run that cannot write them all fails whole.
    for (const std::string& path : {args.json, args.dot}) {
      if (!path.empty()) mocap::CheckWritable(path);
      mocap::CheckNotAnInput(path, {args.input});
    }
    if (!args.figures.empty()) CheckFiguresDirectory(args.figures);
    if (mocap::DetectFormat(args.input) == mocap::FileFormat::kBvh) return RunBvhTopology(args);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  mocap::Points2d points;
  try {
    points = mocap::ReadPoints2d(args.input);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  spdlog::info("{}: {} points in {} segments, {} frames", args.input,
               points.recording.NumPoints(), points.segments.segments.size(),
               points.recording.NumFrames());

  // Every segment of 2 or more points, seen in the image plane.
  const mocap::ResolvedSegments resolved = mocap::ResolveSegments(points.segments, points.recording, 2);
  for (const std::string& name : resolved.dropped) {
    spdlog::warn("segment {} left out: a pose needs at least 2 of its points", name);
  }
  const std::vector<topo::SegmentPoints2d> plane = pipeline::SegmentPointsInPlane(points.recording, resolved, {0, 1});
  // Each segment's poses, the segments in parallel (issue #14: pose fits parallel).
  std::vector<topo::PoseTrack> tracks(plane.size());
#pragma omp parallel for schedule(dynamic)
  for (size_t s = 0; s < plane.size(); ++s) tracks[s] = topo::FitPoseTrack(plane[s], args.fit);
  for (const topo::PoseTrack& t : tracks) {
    size_t fitted = 0;
    for (const auto& p : t.poses) fitted += p.has_value();
    spdlog::debug("segment {}: {} of {} frames posed, angle sigma {:.4f} rad, shift sigma {:.3f}",
                  t.name, fitted, t.poses.size(), t.angle_sigma, t.shift_sigma);
  }
  if (tracks.size() < 2) {
    spdlog::error("{}: a topology needs at least 2 segments with poses, found {}", args.input,
                  tracks.size());
    return kExitTooLittle;
  }
  if (points.recording.NumFrames() < static_cast<size_t>(args.mi.min_common_frames)) {
    spdlog::error("{}: {} frames is too little motion to tell the topology (need {})", args.input,
                  points.recording.NumFrames(), args.mi.min_common_frames);
    return kExitTooLittle;
  }

  topo::TopologyOptions options;
  options.mutual_information = args.mi;
  options.mutual_information.entropy.method = ToRigidMiOptions(args.rigid_mi).method;
  options.mutual_information.entropy.sampled = ToRigidMiOptions(args.rigid_mi).sampled;
  if (!args.root.empty()) {
    std::vector<std::string> names;
    for (const auto& t : tracks) names.push_back(t.name);
    if (!(options.root = FindRoot(names, args.root))) {
      spdlog::error("--root {}: no such segment", args.root);
      return kExitBadInput;
    }
  }
  spdlog::info("mutual information over {} segment pairs", tracks.size() * (tracks.size() - 1) / 2);
  const topo::Topology topology = topo::RecoverTopology(tracks, options);
  nlohmann::json json = TopologyToJson(topology);
  json["weights"] = "mi";
  AddMiMethod(args.rigid_mi, json);
  const std::vector<bool> flagged =
      args.replicas > 0
          ? AddAlternatives(topology, topo::HalfSampleMutualInformation(tracks, options.mutual_information, Resamples(args)),
                            json)
          : std::vector<bool>(topology.edges.size(), false);
  // The points, and each segment's centroid joined along the recovered tree.
  std::vector<StickFrame> frames;
  const mocap::MarkerRecording& rec = points.recording;
  for (const size_t t : ShownFrames(rec.NumFrames())) {
    StickFrame frame{"frame " + std::to_string(t), {}, {}, {}};
    for (size_t p = 0; p < rec.NumPoints(); ++p) {
      if (rec.Present(t, p)) frame.markers.emplace_back(rec.At(t, p, 0), rec.At(t, p, 1));
    }
    for (const auto& segment : resolved.segments) {
      Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
      int present = 0;
      for (const size_t p : segment.points) {
        if (!rec.Present(t, p)) continue;
        centroid += Eigen::Vector2d(rec.At(t, p, 0), rec.At(t, p, 1));
        ++present;
      }
      frame.joints.push_back(present > 0 ? Eigen::Vector2d(centroid / present) : centroid);
    }
    for (const auto& e : topology.edges) frame.bones.emplace_back(e.parent, e.child);
    frames.push_back(std::move(frame));
  }
  return Report(args, topology, std::move(json), frames, flagged);
}

}  // namespace

void AddTopologyCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<TopologyArgs>();
  CLI::App* cmd = cli.add_subcommand("topology", "Recover the topology of tracked segments (points2d, BVH) by the paper's method");
  cmd->footer("Recover the articulated topology of tracked rigid segments. Fits an SPM pose to each "
      "segment's points in each frame (Cauchy loss, reweighted least squares), estimates the mutual information of "
      "every pair of segment motions (kernel density estimate of scaled twists, Eqs. 10-14), "
      "and prints the maximum spanning tree hung from its root."
      "\n\nExample:\n  mocaptopo topology body.csv --json tree.json --figures figs/");
  cmd->add_option("FILE", args->input,
                  "Points file (points2d CSV, as 'synth' writes), or a BVH: its joints become rigid "
                  "segments with their known motion, a ground-projection root is left out, joints "
                  "that never move against their parent are merged, and the hierarchy is recovered "
                  "with --weights (the file's own is ignored)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", args->json,
                  R"(Write {"segments", "mi", "root", "edges": [{parent, child, weight}]} here)");
  cmd->add_option("--root", args->root, "Root segment (default: the tree's centre)");
  cmd->add_option("--figures", args->figures,
                  "Write mi.svg/png (the weight matrix), tree.svg/png (the tree) and frames.svg/png "
                  "(the points and the tree at three frames) here");
  cmd->add_option("--dot", args->dot, "Write the tree in Graphviz DOT");
  cmd->add_option("--weights", args->weights,
                  "BVH input: mi (default: the paper's MI carried to 3-D relative motion; with the "
                  "known motion of a BVH it recovers every shared Bandai hierarchy and 24 of 26 "
                  "CMU 01_01 edges) or joint (the joint-centre residual: 23 of 26). Points2d "
                  "input always uses the paper's 2-D MI")
      ->check(CLI::IsMember({"joint", "mi"}))
      ->capture_default_str();
  AddRigidMiOptions(cmd, args->rigid_mi);
  cmd->add_option("--replicas", args->replicas,
                  "Resamplings of the frames that decide each edge's \"alternatives\": the edges "
                  "that weigh as much as it in at least 10 % of them, warned of and drawn dashed. "
                  "With an MI, half-samples (half the blocks of 15 frames); with --weights joint, "
                  "blocks drawn with replacement. 0: none. On a BVH, an edge that is an exact joint "
                  "of the known motion also lists the replacements that are exact joints as well, "
                  "whatever this is")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--rotation-sigmas", args->mi.rotation_sigmas,
                  "A motion whose rotation is within this many noise standard deviations of none "
                  "counts as a translation (the noise is measured from the pose-fit residuals)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--shift-sigmas", args->mi.shift_sigmas,
                  "...and as the identity when its displacement is also within this many")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--loss-scale", args->fit.loss_scale,
                  "Cauchy loss scale of the pose fit, in the points' units (about 2x their noise)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([args, exit_code] { *exit_code = RunTopology(*args); });
}

}  // namespace app
