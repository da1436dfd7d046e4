#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "commands.h"
#include "figures.h"
#include "found_segments.h"
#include "mocap_io/assimp_bridge.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "pipeline/skeleton_solve.h"
#include "progress_log.h"
#include "session_files.h"
#include "skeleton_report.h"
#include "solve_options.h"
#include "topology_json.h"

namespace app {
namespace {

struct SkeletonArgs {
  std::vector<std::string> inputs;
  std::string output, json, exported, figures, dot;
  SolveArgs solve;
};

// The stick figure over the first used trial's markers at its first, middle and last frame, seen
// in the projection plane.
std::vector<StickFrame> FigureFrames(const pipeline::SkeletonSolution& solution, const pipeline::Trial& trial,
                                     const pipeline::TrialResult& result) {
  const auto [u, v] = solution.view_axes;
  const mocap::MarkerRecording& rec = trial.recording;
  const topo::RecoveredSkeleton& skeleton = solution.skeleton;
  std::vector<StickFrame> frames;
  for (const size_t t : {size_t{0}, rec.NumFrames() / 2, rec.NumFrames() - 1}) {
    StickFrame frame{"frame " + std::to_string(t), {}, {}, {}};
    for (size_t p = 0; p < rec.NumPoints(); ++p) {
      if (rec.Present(t, p)) frame.markers.emplace_back(rec.At(t, p, u), rec.At(t, p, v));
    }
    for (const Eigen::Vector3d& j : topo::JointPositions(skeleton, result.begin + t)) frame.joints.emplace_back(j[u], j[v]);
    for (size_t s = 0; s < skeleton.names.size(); ++s) {
      if (skeleton.parent[s] >= 0) frame.bones.emplace_back(skeleton.parent[s], static_cast<int>(s));
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

void LogSolution(const pipeline::SkeletonSolution& solution, bool rigid_only) {
  for (const auto& dropped : solution.dropped_segments) spdlog::warn("segment {} left out: {}", dropped.name, dropped.reason);
  for (const auto& trial : solution.trials) {
    if (!trial.misfit.empty()) spdlog::warn("trial {}: {}", trial.name, trial.misfit);
  }
  if (!solution.unknown_labels.empty()) {
    spdlog::info("{} labels in no segment ignored", solution.unknown_labels.size());
  }
  for (const auto& t : solution.tracks) {
    if (rigid_only && t.model != topo::RigidModel::kRigid) {
      spdlog::warn("segment {}: never 3 of its markers in one frame, so only its axis is posed", t.name);
    }
    const auto posed = std::count_if(t.poses.begin(), t.poses.end(), [](const auto& p) { return p.has_value(); });
    spdlog::info("segment {:<11} model {:<5} fit rms {:.2f} mm, {} of {} frames posed", t.name,
                 topo::ToString(t.model), t.rms, posed, t.poses.size());
    if (const std::string note = OutlierNote(t); !note.empty()) spdlog::warn("{}", note);
  }
  for (size_t k = 0; k < solution.trials.size(); ++k) {
    const auto& t = solution.trials[k];
    if (!t.rejected.empty()) spdlog::warn("trial {} left out: {}", t.name, t.rejected);
    if (const std::string note = MissingSegmentsNote(solution, k); !note.empty()) spdlog::warn("{}", note);
  }
  for (const auto& group : solution.rigid_groups) {
    std::string names;
    for (const int s : group) names += (names.empty() ? "" : ", ") + solution.tracks[s].name;
    spdlog::warn("segments {} do not move against each other beyond the poses' noise: one rigid body in this "
                 "recording. The recording does not show the joints between them: their tree edges are marked "
                 "\"rigid\" and the BVH holds each of those joints at one rotation",
                 names);
  }
  // Once an edge the data do not decide, naming what could replace it.
  const topo::Topology& topology = solution.topology;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    spdlog::debug("edge {} -> {}: turns {:.4f} rad rms, noise alone {:.4f}", topology.segments[topology.edges[e].parent],
                  topology.segments[topology.edges[e].child], solution.turning[e], solution.noise_turning[e]);
    if (solution.undetermined[e] && !solution.rigid[e]) {  // a rigid group's edges are warned of with the group
      spdlog::warn("edge {} -> {} is undetermined: the pair turns {:.1f} degrees rms against each other, no more than "
                   "the poses' noise would turn it; the recording does not show a joint there",
                   topology.segments[topology.edges[e].parent], topology.segments[topology.edges[e].child],
                   solution.turning[e] * 180.0 / M_PI);
    }
    if (solution.alternatives[e].empty()) continue;
    spdlog::warn("edge {} -> {} is not decided by the data: these could replace it: {}",
                 topology.segments[topology.edges[e].parent], topology.segments[topology.edges[e].child],
                 AlternativesText(topology, e, solution.alternatives[e]));
  }
  // The hinges whose place along the axis came from their neighbours, not from the motion.
  const topo::RecoveredSkeleton& skeleton = solution.skeleton;
  std::string levelled;
  for (size_t s = 0; s < skeleton.names.size(); ++s) {
    if (skeleton.parent[s] >= 0 && skeleton.joint[s].levelled_axis_in_a) {
      levelled += (levelled.empty() ? "" : ", ") + skeleton.names[static_cast<size_t>(skeleton.parent[s])] + " -> " +
                  skeleton.names[s];
    }
  }
  if (!levelled.empty()) {
    spdlog::info("hinges whose place along their axis the motion does not fix, set level with their neighbouring "
                 "joints (\"hinge_levelled\" in the report): {}",
                 levelled);
  }
}

int RunSkeleton(const SkeletonArgs& args) {
  const auto started = std::chrono::steady_clock::now();
  const bool session = args.inputs.size() > 1;
  if (session && !args.exported.empty()) {
    spdlog::error("--export takes one input; a session's trials are written as BVH into the -o folder");
    return kExitUsage;
  }
  // A new folder named like a file would be taken for one by the next tool (a glob of *.bvh).
  if (session && !std::filesystem::exists(args.output)) {
    std::string extension = std::filesystem::path(args.output).extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (extension == ".bvh" || extension == ".json" || extension == ".gltf" || extension == ".glb") {
      spdlog::error("-o {}: several inputs are one session, written as a folder (skeleton.json and one BVH a "
                    "trial); give -o a folder's name, or one input for one BVH",
                    args.output);
      return kExitUsage;
    }
  }
  std::vector<pipeline::Trial> trials;
  mocap::SegmentMap map;
  try {
    // Every output checked before the work, so that a run that cannot write all fails whole.
    if (session) {
      if (std::filesystem::exists(args.output) && !std::filesystem::is_directory(args.output)) {
        throw mocap::IoError(args.output, "", "several inputs are a session, and -o names the folder for its "
                                              "outputs, but this is a file");
      }
      CheckFiguresDirectory(args.output);
    } else {
      mocap::CheckWritable(args.output);
    }
    for (const std::string& path : {args.json, args.dot}) {
      if (!path.empty()) mocap::CheckWritable(path);
    }
    if (!args.exported.empty()) mocap::CheckExportable(args.exported);
    std::vector<std::string> read = args.inputs;
    if (!args.solve.segments.empty()) read.push_back(args.solve.segments);
    for (const std::string& path : {args.output, args.json, args.dot, args.exported}) mocap::CheckNotAnInput(path, read);
    if (!args.figures.empty()) CheckFiguresDirectory(args.figures);
    if (!args.solve.AutoSegments()) map = ReadSegmentMapArgs(args.solve);
    trials = ReadTrials(args.inputs);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  std::optional<nlohmann::ordered_json> found_json;
  if (args.solve.AutoSegments()) {
    try {
      const pipeline::FoundSegments found = FindTrialSegments(trials, args.solve.finding);
      LogFoundSegments(found, args.solve.finding);
      map = found.map;
      found_json = FoundSegmentsJson(found, args.solve.finding, args.inputs);
    } catch (const pipeline::SolveError& e) {
      spdlog::error("--segments auto: {}", e.what());
      return e.kind() == pipeline::SolveError::Kind::kTooLittleMotion ? kExitTooLittle : kExitBadInput;
    }
  }
  pipeline::SkeletonSolveOptions options = ToSolveOptions(args.solve);
  options.progress = [](const std::string& step) { spdlog::info("{}", step); };
  options.bootstrap.progress = CountedProgressLog([](int done, int total) {
    return fmt::format("bootstrap replicas: {} of {} pairs resampled (for each edge's alternatives)", done, total);
  });
  if (const std::string fault = options.Validate(); !fault.empty()) {
    spdlog::error("{}", fault);
    return kExitBadInput;
  }
  pipeline::SkeletonSolution solution;
  try {
    spdlog::info("solving {} from {} trial{}", session ? "a session" : "a trial", trials.size(), session ? "s" : "");
    solution = pipeline::SolveSkeleton(trials, map, options);
  } catch (const pipeline::SolveError& e) {
    spdlog::error("{}", e.what());
    if (e.kind() == pipeline::SolveError::Kind::kTooLittleMotion) return kExitTooLittle;
    if (e.kind() == pipeline::SolveError::Kind::kMapDoesNotFit) {
      spdlog::error("{} does not fit this recording's markers{}", SegmentMapSource(args.solve),
                    args.solve.segments.empty() ? ": give a segment map for them with --segments MAP.json" : "");
    }
    return kExitBadInput;
  }
  LogSolution(solution, options.model == pipeline::PoseModel::kRigid);
  const topo::Topology& topology = solution.topology;
  nlohmann::json report = SkeletonReport(solution);
  // The map found, in the report: what the segments S1, S2, ... hold, and what was left out.
  if (found_json) report["segments_found"] = nlohmann::json::parse(found_json->dump());
  size_t first_used = 0;
  while (!solution.trials[first_used].rejected.empty()) ++first_used;
  try {
    if (session) {
      WriteSessionOutputs(args.output, solution, report);
    } else {
      const mocap::Skeleton bvh = solution.TrialBvh(0);
      mocap::WriteFileAtomically(args.output, [&](std::ostream& out) { mocap::WriteBvh(out, bvh); });
      if (!args.exported.empty()) mocap::ExportSkeleton(bvh, args.exported);
    }
    if (!args.json.empty()) WriteJson(args.json, report);
    if (!args.dot.empty()) WriteDot(args.dot, topology);
    if (!args.figures.empty()) {
      std::vector<bool> flagged(topology.edges.size(), false);
      for (size_t e = 0; e < flagged.size(); ++e) {
        flagged[e] = (e < solution.undetermined.size() && solution.undetermined[e]) ||
                     (e < solution.rigid.size() && solution.rigid[e]) ||
                     (e < solution.alternatives.size() && !solution.alternatives[e].empty());
      }
      WriteFigures(args.figures, topology,
                   solution.weights == pipeline::EdgeWeights::kMi ? "mutual information" : "joint weight",
                   FigureFrames(solution, trials[first_used], solution.trials[first_used]), flagged);
    }
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    std::cout << topology.segments[topology.edges[e].parent] << " -> "
              << topology.segments[topology.edges[e].child] << "  (weight " << topology.edges[e].weight
              << ", margin " << solution.margins[e] << ")\n";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  spdlog::info("wrote {} ({} joints; {} of {} trials, {} frames) in {:.2f} s", args.output,
               solution.skeleton.names.size(), solution.UsedTrials(), trials.size(),
               solution.tracks.front().poses.size(), seconds);
  return kExitOk;
}

}  // namespace

void AddSkeletonCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<SkeletonArgs>();
  CLI::App* cmd = cli.add_subcommand("skeleton", "Labelled markers (C3D, TRC) of one trial or a session -> the skeleton, as BVH");
  cmd->footer("Labelled markers (C3D or TRC) -> skeleton -> BVH. Fits each segment's pose in each frame "
      "(by default 3-D rigid: Kabsch, then reweighted Kabsch fits to a Cauchy loss's minimum; segments of 2 markers get "
      "an axis without spin; see --model), weighs every pair of segments, takes the maximum "
      "spanning tree (root Pelvis when present, else the tree's centre), fits each joint's centre as the point fixed "
      "in both segments' frames (robust least squares over all frames, then each frame weighed by "
      "its predicted pose noise), and writes the hierarchy with constant bone offsets and the "
      "whole motion. Several inputs are one session (one marker placement, several trials): one "
      "skeleton is solved from all of them, each pair's evidence pooled over every trial, and "
      "each trial's motion is put on it; -o is then a folder that receives skeleton.json and one "
      "<trial>.bvh per input. A trial too short or static is left out with a warning."
      "\n\nExample:\n  mocaptopo skeleton trial.c3d --markerset cmu41 -o trial.bvh --export trial.glb\n  mocaptopo skeleton walk.trc rom.trc --segments segments.json -o session/"
      "\n  mocaptopo skeleton Dance.c3d --segments auto -o dance.bvh   (unlabelled markers: segments from the motion)");
  cmd->add_option("INPUT", args->inputs, "C3D or TRC recordings of labelled markers: one trial, or a session's trials")
      ->required()
      ->check(CLI::ExistingFile);
  AddSegmentMapOptions(cmd, args->solve);
  cmd->add_option("-o,--output", args->output, "BVH to write; with several inputs, the folder for the session's outputs")
      ->required();
  cmd->add_option("--json", args->json,
                  "Report: segments, the weight matrix (\"mi\"), root, edges with weight, joint "
                  "centre and confidence (margin over the best replacing edge), per-segment model "
                  "and fit RMS in mm, and per trial its fit to the skeleton (\"trials\"); a "
                  "session's is also written as skeleton.json in its folder");
  cmd->add_option("--export,--gltf", args->exported,
                  "Also write the skeleton and its motion with a skinned bone mesh, for viewers, game engines and "
                  "DCC tools, by the extension: .glb / .gltf (glTF 2.0), .dae (Collada) or .fbx (ASCII FBX 7.4); "
                  "one input only")
      ->type_name("OUT.glb|.gltf|.dae|.fbx");
  cmd->add_option("--figures", args->figures,
                  "Write mi.svg/png (the weight matrix), tree.svg/png (the tree) and frames.svg/png "
                  "(the skeleton over the first trial's markers at three frames, in the --view plane) here");
  cmd->add_option("--dot", args->dot, "Write the tree in Graphviz DOT");
  AddSolveOptions(cmd, args->solve);
  cmd->callback([args, exit_code] {
    if (args->solve.segments.empty() && args->solve.markerset.empty()) {
      throw CLI::RequiredError("one of --segments or --markerset");
    }
    *exit_code = RunSkeleton(*args);
  });
}

}  // namespace app
