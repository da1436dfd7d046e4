#include <algorithm>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

#include "commands.h"
#include "libtopo/rigid_mutual_information.h"
#include "pipeline/marker_topology.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "topology_json.h"
#include "virtual_markers.h"

namespace app {
namespace {

struct VirtualArgs {
  std::string clip, json;
  int seeds = 20;
  std::string weights = "joint";
  VirtualMarkerOptions options;
};

std::string Join(const std::vector<std::string>& items) {
  std::string joined;
  for (const auto& item : items) joined += (joined.empty() ? "" : ", ") + item;
  return joined;
}

int RunVirtualMarkers(const VirtualArgs& args) {
  mocap::Skeleton clip;
  try {
    if (!args.json.empty()) mocap::CheckWritable(args.json);  // before the long work, not after
    clip = mocap::ReadBvh(args.clip);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  int exact = 0;
  size_t edges_right = 0, edges_total = 0;
  std::vector<double> joint_errors;
  std::map<std::string, double> error_sum;
  std::map<std::string, int> missed_count;
  nlohmann::json per_seed = nlohmann::json::array();
  const auto name = [](const std::set<std::string>& edge) { return *edge.begin() + "-" + *edge.rbegin(); };
  for (int seed = 1; seed <= args.seeds; ++seed) {
    const VirtualMarkerSet set = MakeVirtualMarkers(clip, args.options, static_cast<std::uint64_t>(seed));
    if (seed == 1) spdlog::info("{}: {:.4g} mm a unit (its hips taken to stand 0.9 m high)", args.clip, set.mm_per_unit);
    const mocap::ResolvedSegments segments = mocap::ResolveSegments(set.map, set.recording);
    std::vector<topo::RigidTrack> tracks;
    topo::Topology t;
    if (args.weights == "mi") {
      tracks = pipeline::FitMarkerTracks(set.recording, segments);
      t = topo::TreeFromWeights(pipeline::SegmentNames(tracks), topo::RigidMutualInformationMatrix(tracks));
    } else {
      pipeline::MarkerTopology recovered = pipeline::RecoverMarkerTopology(set.recording, segments);
      tracks = std::move(recovered.tracks);
      t = std::move(recovered.topology);
    }
    std::set<std::set<std::string>> found;
    for (const auto& e : t.edges) found.insert({t.segments[e.parent], t.segments[e.child]});
    size_t right = 0;
    std::vector<std::string> missed, took;
    for (const auto& e : set.truth) {
      right += found.count(e);
      if (!found.count(e)) missed.push_back(name(e));
    }
    for (const auto& e : found) {
      if (!set.truth.count(e)) took.push_back(name(e));
    }
    for (const auto& e : missed) ++missed_count[e];
    exact += right == set.truth.size();
    edges_right += right;
    edges_total += set.truth.size();
    for (const auto& [joint, error] : JointCentreErrors(set, tracks)) {
      joint_errors.push_back(error);
      error_sum[joint] += error;
    }
    spdlog::info("seed {}: {} of {} edges{}{}", seed, right, set.truth.size(),
                 missed.empty() ? "" : "; missed " + Join(missed), took.empty() ? "" : "; took " + Join(took));
    per_seed.push_back({{"seed", seed}, {"edges_right", right}, {"missed", missed}, {"took", took}});
  }
  // The true edges missed most often, most first.
  std::vector<std::pair<std::string, int>> most_missed(missed_count.begin(), missed_count.end());
  std::stable_sort(most_missed.begin(), most_missed.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::cout << args.clip << ": " << args.weights << " weights, " << args.options.markers_per_segment
            << " markers a segment, noise " << args.options.noise_mm << " mm, "
            << args.options.missing * 100 << " % missing: exact tree " << exact << " / " << args.seeds << ", edges " << edges_right
            << " / " << edges_total << "\n";
  if (!most_missed.empty()) {
    std::cout << "missed most often:";
    for (size_t k = 0; k < most_missed.size() && k < 5; ++k) {
      std::cout << (k ? ", " : " ") << most_missed[k].first << " (" << most_missed[k].second << ")";
    }
    std::cout << "\n";
  }
  nlohmann::json report = {{"clip", args.clip},          {"weights", args.weights},
                           {"markers_per_segment", args.options.markers_per_segment},
                           {"noise_mm", args.options.noise_mm}, {"missing", args.options.missing},
                           {"seeds", args.seeds},        {"exact_trees", exact},
                           {"edges_right", edges_right}, {"edges_total", edges_total},
                           {"missed", missed_count},     {"per_seed", per_seed}};
  if (!joint_errors.empty()) {
    std::sort(joint_errors.begin(), joint_errors.end());
    const auto worst = std::max_element(error_sum.begin(), error_sum.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
    std::cout << "joint centres (the true edges' own, fitted as skeleton fits them): rms distance from the true "
              << "joint, median " << std::fixed << std::setprecision(1)
              << joint_errors[joint_errors.size() / 2] << " mm, 90th percentile "
              << joint_errors[joint_errors.size() * 9 / 10] << " mm; farthest on average: " << worst->first << "'s, "
              << worst->second / args.seeds << " mm\n";
    report["joint_centre_error_mm"] = {{"median", joint_errors[joint_errors.size() / 2]},
                                       {"p90", joint_errors[joint_errors.size() * 9 / 10]}};
  }
  if (!args.json.empty()) {
    try {
      WriteJson(args.json, report);
    } catch (const mocap::IoError& e) {
      spdlog::error("{}", e.what());
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace

void AddVirtualMarkersCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<VirtualArgs>();
  CLI::App* cmd = cli.add_subcommand(
      "virtual-markers",
      "Measure the main job on a BVH clip: put 4 markers (--markers) on each of its rigid segments at random "
      "places a few centimetres from the bone, add Gaussian noise and drop some samples, recover "
      "the tree as 'skeleton' does, and count how often it is the clip's own (ground root left "
      "out, locked joints merged), and how far the joint centres fitted as 'skeleton' fits them are "
      "from the clip's own joints. Units are set by taking the hips to stand 0.9 m high.");
  cmd->add_option("CLIP", args->clip, "BVH clip")->required()->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->seeds, "Marker placements and noise draws (seeds 1..N)")
      ->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--weights", args->weights, "Edge weights, as skeleton's: joint or mi (3-D)")
      ->check(CLI::IsMember({"joint", "mi"}))
      ->capture_default_str();
  cmd->add_option("--noise", args->options.noise_mm, "Marker noise, mm")->capture_default_str()->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--missing", args->options.missing, "Fraction of samples dropped")->capture_default_str()->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--markers", args->options.markers_per_segment, "Markers a segment")
      ->capture_default_str()
      ->check(CLI::Range(3, 32));
  cmd->add_option("--json", args->json,
                  "Also write the counts as JSON: exact_trees, edges_right / edges_total, missed (true "
                  "edge -> seeds that missed it), per_seed (missed and took), joint_centre_error_mm");
  cmd->callback([args, exit_code] { *exit_code = RunVirtualMarkers(*args); });
}

}  // namespace app
