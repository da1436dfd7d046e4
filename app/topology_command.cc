#include <iostream>

#include <spdlog/spdlog.h>

#include "commands.h"
#include "libtopo/spm_fit.h"
#include "libtopo/topology.h"
#include "mocap_io/io_error.h"
#include "mocap_io/points2d.h"
#include "segment_points.h"
#include "topology_json.h"

namespace app {
namespace {

struct TopologyArgs {
  std::string input, json, root;
  topo::MutualInformationOptions mi;
  topo::SpmFitOptions fit;
};

int RunTopology(const TopologyArgs& args) {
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

  std::vector<topo::PoseTrack> tracks;
  for (const topo::SegmentPoints2d& segment : SegmentPoints(points.recording, points.segments)) {
    tracks.push_back(topo::FitPoseTrack(segment, args.fit));
    const auto& t = tracks.back();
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
  if (!args.root.empty()) {
    for (size_t s = 0; s < tracks.size(); ++s) {
      if (tracks[s].name == args.root) options.root = static_cast<int>(s);
    }
    if (!options.root) {
      spdlog::error("--root {}: no such segment", args.root);
      return kExitBadInput;
    }
  }
  spdlog::info("mutual information over {} segment pairs", tracks.size() * (tracks.size() - 1) / 2);
  const topo::Topology topology = topo::RecoverTopology(tracks, options);

  for (const topo::TopologyEdge& e : topology.edges) {
    std::cout << topology.segments[e.parent] << " -> " << topology.segments[e.child]
              << "  (MI " << e.weight << ")\n";
  }
  if (!args.json.empty()) {
    try {
      WriteJson(args.json, TopologyToJson(topology));
    } catch (const mocap::IoError& e) {
      spdlog::error("{}", e.what());
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace

void AddTopologyCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<TopologyArgs>();
  CLI::App* cmd = cli.add_subcommand(
      "topology",
      "Recover the articulated topology of tracked rigid segments. Fits an SPM pose to each "
      "segment's points in each frame (Ceres, Cauchy loss), estimates the mutual information of "
      "every pair of segment motions (kernel density estimate of scaled twists, Eqs. 10-14), "
      "and prints the maximum spanning tree hung from its root.");
  cmd->add_option("FILE", args->input, "Points file (points2d CSV, as 'synth' writes)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", args->json,
                  R"(Write {"segments", "mi", "root", "edges": [{parent, child, weight}]} here)");
  cmd->add_option("--root", args->root, "Root segment (default: the tree's centre)");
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
