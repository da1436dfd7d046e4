#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

#include "commands.h"
#include "found_segments.h"
#include "libtopo/rigid_mutual_information.h"
#include "pipeline/marker_topology.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"
#include "mocap_io/segment_map.h"
#include "topology_json.h"
#include "session_experiment.h"
#include "virtual_markers.h"

namespace app {
namespace {

struct VirtualArgs {
  std::vector<std::string> clips;
  std::string clip, json;
  std::string markers_out;  // one clip: the first seed's markers, as C3D or TRC
  bool alone = false;
  bool join_rigid_groups = false;  // sessions: the tree joins each rigid group first
  bool find_segments = false;  // sessions: labels shuffled, segments found from the motion
  pipeline::SegmentFindingOptions finding;
  int seeds = 20;
  int first_seed = 1;
  std::string weights = "joint";
  VirtualMarkerOptions options;
};

std::string Join(const std::vector<std::string>& items) {
  std::string joined;
  for (const auto& item : items) joined += (joined.empty() ? "" : ", ") + item;
  return joined;
}

// Where --write-markers puts the markers' segment map: beside them, as NAME.segments.json.
std::string MarkersMapPath(const std::string& markers) {
  return std::filesystem::path(markers).replace_extension(".segments.json").string();
}

// Writes the --json report; the exit code.
int WriteReport(const std::string& path, const nlohmann::json& report) {
  try {
    WriteJson(path, report);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  return kExitOk;
}

// One trial of a session: CLIP[:standing|:arms-still][@FIRST-LAST] (frames counted from 0).
struct TrialSpec {
  std::string path, variant, name;
  size_t first = 0, last = 0;  // last 0: to the end
};

TrialSpec ParseTrialSpec(const std::string& text) {
  TrialSpec spec;
  spec.path = text;
  if (const size_t at = spec.path.rfind('@'); at != std::string::npos && spec.path.find('/', at) == std::string::npos) {
    const std::string range = spec.path.substr(at + 1);
    spec.path.resize(at);
    const size_t dash = range.find('-');
    if (dash == std::string::npos) throw std::invalid_argument(text + ": a range is @FIRST-LAST");
    spec.first = std::stoul(range.substr(0, dash));
    spec.last = std::stoul(range.substr(dash + 1));
    if (spec.last <= spec.first) throw std::invalid_argument(text + ": the range's LAST must follow its FIRST");
  }
  for (const char* variant : {"standing", "arms-still"}) {
    const std::string suffix = std::string(":") + variant;
    if (spec.path.size() > suffix.size() && spec.path.ends_with(suffix)) {
      spec.variant = variant;
      spec.path.resize(spec.path.size() - suffix.size());
    }
  }
  spec.name = std::filesystem::path(spec.path).stem().string() + (spec.variant.empty() ? "" : "-" + spec.variant) +
              (spec.last ? "-" + std::to_string(spec.first) : "");
  return spec;
}

mocap::Skeleton TrialClip(const TrialSpec& spec) {
  mocap::Skeleton clip = mocap::ReadBvh(spec.path);
  if (spec.last) {
    const size_t last = std::min(spec.last, clip.num_frames);
    if (spec.first >= last) throw mocap::IoError(spec.path, "", "the range starts past the clip's end");
    const size_t width = clip.NumChannels();
    clip.motion = std::vector<double>(clip.motion.begin() + static_cast<std::ptrdiff_t>(spec.first * width),
                                      clip.motion.begin() + static_cast<std::ptrdiff_t>(last * width));
    clip.num_frames = last - spec.first;
  }
  if (spec.variant == "standing") clip = HoldJoints(clip, LegJoints(clip));
  if (spec.variant == "arms-still") clip = HoldJoints(clip, ArmJoints(clip));
  return clip;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<size_t>(q * static_cast<double>(values.size())))];
}

// The trees of trials solved alone, added up.
struct AloneTally {
  int exact = 0, trials = 0;
  size_t edges = 0, right = 0, silent = 0, flagged_right = 0;
  void Add(const TreeScore& t) {
    exact += t.Exact();
    ++trials;
    edges += t.total;
    right += t.right;
    silent += t.silent;
    flagged_right += t.flagged_right;
  }
  std::string Line() const {
    return "exact " + std::to_string(exact) + " / " + std::to_string(trials) + ", edges " + std::to_string(right) + " / " +
           std::to_string(edges) + "; silent errors " + std::to_string(silent) + " of " + std::to_string(edges) +
           " edges, right edges flagged " + std::to_string(flagged_right) + " of " + std::to_string(right);
  }
  nlohmann::json Json() const {
    return {{"exact", exact}, {"trials", trials}, {"edges_total", edges}, {"edges_right", right},
            {"silent_errors", silent}, {"right_flagged", flagged_right}};
  }
};

// Several clips: each seed is one session of them, one marker placement on all.
int RunVirtualSession(const VirtualArgs& args) {
  std::vector<TrialSpec> specs;
  std::vector<mocap::Skeleton> clips;
  try {
    if (!args.json.empty()) mocap::CheckWritable(args.json);
    for (const std::string& text : args.clips) {
      specs.push_back(ParseTrialSpec(text));
      mocap::CheckNotAnInput(args.json, {specs.back().path});
      clips.push_back(TrialClip(specs.back()));
    }
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  }
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.name);
  pipeline::SkeletonSolveOptions options;
  options.weights = args.weights == "mi" ? pipeline::EdgeWeights::kMi : pipeline::EdgeWeights::kJoint;
  options.join_rigid_groups = args.join_rigid_groups;
  int exact = 0;
  size_t silent = 0, flagged_right = 0;
  AloneTally alone_tally, folded_tally;
  size_t edges_right = 0, edges_total = 0;
  std::map<std::string, int> missed_count;
  std::map<std::string, std::vector<double>> joint_errors, hinge_axial;
  std::vector<double> aris;
  int count_right = 0, eigengap_right = 0;
  std::map<std::string, std::vector<double>> unfound;  // true segment -> its joint's turning / noise, each miss
  int warned_right = 0, warned_wrong = 0;
  std::vector<double> weakest_z;  // the oracle: each session's weakest true joint by the two-body test
  std::map<std::string, int> weakest_joint;
  nlohmann::json per_seed = nlohmann::json::array();
  for (int seed = 1; seed <= args.seeds; ++seed) {
    std::vector<VirtualMarkerSet> sets;
    try {
      sets = MakeVirtualSession(clips, args.options, static_cast<std::uint64_t>(args.first_seed + seed - 1));
    } catch (const std::invalid_argument& e) {
      spdlog::error("{}", e.what());
      return kExitBadInput;
    }
    SessionScore score;
    try {
      score = ScoreSession(sets, names, options, args.alone, args.find_segments ? &args.finding : nullptr,
                           static_cast<std::uint64_t>(args.first_seed + seed - 1));
    } catch (const pipeline::SolveError& e) {
      spdlog::error("seed {}: {}", seed, e.what());
      return kExitTooLittle;
    }
    nlohmann::json segments_json = nullptr;
    if (score.segments) {
      const FoundSegmentsScore& f = *score.segments;
      aris.push_back(f.ari);
      count_right += f.found == f.truth;
      eigengap_right += f.eigengap == f.truth;
      segments_json = {{"ari", f.ari}, {"found", f.found}, {"truth", f.truth}, {"eigengap", f.eigengap},
                       {"left_out", f.left_out}, {"unfound", f.unfound}, {"weakest_joint", f.weakest_joint},
                       {"weakest_joint_z", std::isnan(f.weakest_joint_z) ? nlohmann::json() : nlohmann::json(f.weakest_joint_z)}};
      segments_json["weakest_parting_z"] = std::isnan(f.weakest_parting_z) ? nlohmann::json() : nlohmann::json(f.weakest_parting_z);
      // Sessions whose found segments the log warns about (found_segments.cc), by whether they are right.
      if (f.weakest_parting_z < kWeakPartingZ) ++(f.ari >= 0.95 ? warned_right : warned_wrong);
      if (!std::isnan(f.weakest_joint_z)) {
        weakest_z.push_back(f.weakest_joint_z);
        ++weakest_joint[f.weakest_joint];
      }
      for (const auto& [segment, turning] : f.unfound) unfound[segment].push_back(turning);
      spdlog::info("session {}: {} segments found ({} true, eigengap {}), adjusted Rand index {:.3f}",
                   args.first_seed + seed - 1, f.found, f.truth, f.eigengap, f.ari);
    }
    exact += score.session.Exact();
    edges_right += score.session.right;
    edges_total += score.session.total;
    for (const auto& e : score.session.missed) ++missed_count[e];
    nlohmann::json alone = nlohmann::json::array(), evidence = nlohmann::json::array();
    const auto add_evidence = [&](const TreeScore& t, int trial) {
      for (const auto& e : t.evidence) {
        evidence.push_back({trial >= 0, e.right, e.turning_over_noise, e.best_share, e.undetermined, e.rigid, e.inside,
                            std::isnan(e.true_turning_over_noise) ? nlohmann::json() : nlohmann::json(e.true_turning_over_noise),
                            trial, e.edge, e.alternatives});
      }
    };
    add_evidence(score.session, -1);
    silent += score.session.silent;
    flagged_right += score.session.flagged_right;
    for (const TreeScore& t : score.alone) {
      alone_tally.Add(t);
      alone.push_back(t.right);
    }
    // The trials' evidence as issue #12 counts them (their locked joints folded).
    for (size_t k = 0; k < score.alone_folded.size(); ++k) {
      add_evidence(score.alone_folded[k], static_cast<int>(k));
      folded_tally.Add(score.alone_folded[k]);
    }
    for (const auto& [joint, errors] : score.joint_error_mm) {
      joint_errors[joint].insert(joint_errors[joint].end(), errors.begin(), errors.end());
    }
    for (const auto& [joint, errors] : score.hinge_axial_mm) {
      hinge_axial[joint].insert(hinge_axial[joint].end(), errors.begin(), errors.end());
    }
    spdlog::info("session {}: {} of {} edges{}{}", args.first_seed + seed - 1, score.session.right, score.session.total,
                 score.session.missed.empty() ? "" : "; missed " + Join(score.session.missed),
                 score.session.took.empty() ? "" : "; took " + Join(score.session.took));
    per_seed.push_back({{"seed", args.first_seed + seed - 1}, {"segments", segments_json}, {"edges_right", score.session.right},
                        {"missed", score.session.missed}, {"took", score.session.took}, {"alone_edges_right", alone},
                        // [alone, right, turning / noise, best alternative's share, undetermined, rigid,
                        // inside a body of locked joints, a right edge's true turning / noise, the
                        // trial's index in "trials" or -1 for the session's tree, the edge as
                        // parent-child, how many alternatives it lists] a tree edge; a trial's,
                        // its locked joints folded
                        {"edge_evidence", evidence}});
  }
  std::vector<double> all_errors;
  nlohmann::json per_joint = nlohmann::json::object();
  for (const auto& [joint, errors] : joint_errors) {
    all_errors.insert(all_errors.end(), errors.begin(), errors.end());
    per_joint[joint] = {{"median", Percentile(errors, 0.5)}, {"p90", Percentile(errors, 0.9)}};
    if (hinge_axial.count(joint)) {
      per_joint[joint]["axial_median"] = Percentile(hinge_axial[joint], 0.5);
      per_joint[joint]["axial_p90"] = Percentile(hinge_axial[joint], 0.9);
    }
  }
  std::cout << "session of " << Join(names) << ": " << args.options.markers_per_segment << " markers a segment, noise "
            << args.options.noise_mm << " mm, " << args.options.missing * 100 << " % missing: exact tree " << exact
            << " / " << args.seeds << ", edges " << edges_right << " / " << edges_total << "\n";
  const auto at_least = [&](double bar) { return std::count_if(aris.begin(), aris.end(), [&](double a) { return a >= bar; }); };
  if (args.find_segments) {
    std::cout << "segments found from the motion (labels shuffled): adjusted Rand index >= 0.95 in " << at_least(0.95)
              << " / " << args.seeds << " sessions (median " << Percentile(aris, 0.5) << ", lowest "
              << Percentile(aris, 0.0) << "); count right " << count_right << " / " << args.seeds
              << " by the rigidity test, " << eigengap_right << " / " << args.seeds << " by the eigengap\n";
    const auto wrong = static_cast<int>(aris.size()) - static_cast<int>(at_least(0.95));
    std::cout << "  warned that the motion barely parts two found segments (two-body z below " << kWeakPartingZ
              << "): " << warned_wrong << " of the " << wrong << " sessions below 0.95, " << warned_right << " of the "
              << aris.size() - static_cast<size_t>(wrong) << " at or above\n";
    if (!weakest_z.empty()) {
      std::cout << "  oracle, the true map's weakest joint by rigid fits (two-body z): median " << Percentile(weakest_z, 0.5)
                << ", below 3 in " << std::count_if(weakest_z.begin(), weakest_z.end(), [](double z) { return z < 3.0; })
                << " / " << weakest_z.size() << " sessions, below 5 in "
                << std::count_if(weakest_z.begin(), weakest_z.end(), [](double z) { return z < 5.0; }) << " (";
      bool first = true;
      for (const auto& [joint, n] : weakest_joint) {
        std::cout << (first ? "" : ", ") << joint << " " << n;
        first = false;
      }
      std::cout << ")\n";
    }
    for (const auto& [segment, turnings] : unfound) {
      std::cout << "  " << segment << " not found in " << turnings.size() << " sessions; its joint turns (true map) "
                << Percentile(turnings, 0.5) << " times what noise alone turns it (median; below "
                << options.undetermined_sigmas << " an edge is undetermined)\n";
    }
  }
  std::cout << "session trees: silent errors (wrong edges without alternatives, neither undetermined nor rigid) " << silent
            << " of " << edges_total << " edges; right edges flagged " << flagged_right << " of " << edges_right << "\n";
  if (args.alone) {
    std::cout << "trials alone: " << alone_tally.Line() << "\n"
              << "trials alone, each trial's locked joints folded into one body (issue #12's count): "
              << folded_tally.Line() << "\n";
  }
  if (!missed_count.empty()) {
    std::cout << "missed:";
    for (const auto& [edge, n] : missed_count) std::cout << " " << edge << " (" << n << ")";
    std::cout << "\n";
  }
  std::cout << std::fixed << std::setprecision(1) << "joints of the trials' BVH against the clips' (rms over each trial, mm): median "
            << Percentile(all_errors, 0.5) << ", 90th percentile " << Percentile(all_errors, 0.9) << "\n";
  for (const auto& [joint, errors] : joint_errors) {
    std::cout << "  " << joint << ": median " << Percentile(errors, 0.5) << ", p90 " << Percentile(errors, 0.9);
    if (hinge_axial.count(joint)) {
      std::cout << " (along the hinge axis: median " << Percentile(hinge_axial[joint], 0.5) << ", p90 "
                << Percentile(hinge_axial[joint], 0.9) << ")";
    }
    std::cout << "\n";
  }
  if (!args.json.empty()) {
    nlohmann::json report = {{"trials", names},       {"weights", args.weights},
                                   {"markers_per_segment", args.options.markers_per_segment},
                                   {"noise_mm", args.options.noise_mm}, {"missing", args.options.missing},
                                   {"sessions", args.seeds}, {"first_seed", args.first_seed},
                                   {"exact_trees", exact},  {"edges_right", edges_right},
                                   {"edges_total", edges_total}, {"missed", missed_count},
                                   {"alone_exact", alone_tally.exact}, {"alone_total", alone_tally.trials},
                                   {"silent_errors", silent}, {"right_flagged", flagged_right},
                                   {"alone_edges_total", alone_tally.edges}, {"alone_edges_right", alone_tally.right},
                                   {"alone_silent_errors", alone_tally.silent}, {"alone_right_flagged", alone_tally.flagged_right},
                                   {"alone_folded", folded_tally.Json()},
                                   {"joint_error_mm", {{"median", Percentile(all_errors, 0.5)},
                                                       {"p90", Percentile(all_errors, 0.9)},
                                                       {"per_joint", per_joint}}},
                                   {"per_seed", per_seed}};
    if (args.find_segments) {
      report["find_segments"] = {{"ari_at_least_0_95", at_least(0.95)}, {"ari_median", Percentile(aris, 0.5)},
                                 {"ari_lowest", Percentile(aris, 0.0)}, {"count_right", count_right},
                                 {"eigengap_count_right", eigengap_right},
                                 {"rigidity", args.finding.rigidity}};
    }
    return WriteReport(args.json, report);
  }
  return kExitOk;
}

int RunVirtualMarkers(const VirtualArgs& args) {
  mocap::Skeleton clip;
  try {
    if (!args.json.empty()) mocap::CheckWritable(args.json);  // before the long work, not after
    if (!args.markers_out.empty()) {
      mocap::CheckWritable(args.markers_out);
      mocap::CheckWritable(MarkersMapPath(args.markers_out));
      mocap::CheckNotAnInput(MarkersMapPath(args.markers_out), {args.clip});
    }
    for (const std::string& path : {args.json, args.markers_out}) mocap::CheckNotAnInput(path, {args.clip});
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
    const VirtualMarkerSet set =
        MakeVirtualMarkers(clip, args.options, static_cast<std::uint64_t>(args.first_seed + seed - 1));
    if (seed == 1) spdlog::info("{}: {:.4g} mm a unit (its hips taken to stand 0.9 m high)", args.clip, set.mm_per_unit);
    if (seed == 1 && !args.markers_out.empty()) {
      try {
        mocap::WriteMarkerFile(args.markers_out, set.recording);
        const std::string map = MarkersMapPath(args.markers_out);
        mocap::WriteFileAtomically(map, [&](std::ostream& out) { mocap::WriteSegmentMap(out, set.map); });
        spdlog::info("markers of seed {} -> {} (segment map {})", args.first_seed, args.markers_out, map);
      } catch (const mocap::IoError& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
      }
    }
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
  return args.json.empty() ? kExitOk : WriteReport(args.json, report);
}

}  // namespace

void AddVirtualMarkersCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<VirtualArgs>();
  CLI::App* cmd = cli.add_subcommand("virtual-markers", "Measure the main job on BVH clips: virtual markers, noise, gaps; trees and joints scored");
  cmd->footer("Measure the main job on a BVH clip: put 4 markers (--markers) on each of its rigid segments at random "
      "places a few centimetres from the bone, add Gaussian noise and drop some samples, recover "
      "the tree as 'skeleton' does, and count how often it is the clip's own (ground root left "
      "out, locked joints merged), and how far the joint centres fitted as 'skeleton' fits them are "
      "from the clip's own joints. Units are set by taking the hips to stand 0.9 m high."
      "\n\nExample:\n  mocaptopo virtual-markers clip.bvh --seeds 20 --noise 1");
  cmd->add_option("CLIP", args->clips,
                  "BVH clip; several (one subject, one hierarchy) are the trials of a session, each seed one "
                  "marker placement on all of them, solved as 'skeleton' solves a session. A trial may be "
                  "CLIP:standing (hips and legs held still), CLIP:arms-still, and CLIP@FIRST-LAST (those frames)")
      ->required();
  cmd->add_flag("--alone", args->alone, "Sessions: also solve each trial alone and count its exact trees");
  cmd->add_flag("--join-rigid-groups", args->join_rigid_groups,
                "Sessions: join each rigid group (segments still against each other within the noise) within itself "
                "before the edges between bodies, as an experiment (skeleton does not: it loses trees)");
  cmd->add_flag("--find-segments", args->find_segments,
                "Sessions: shuffle the labels (one shuffle a session), find the segments from the motion as "
                "'segments' does, score them (adjusted Rand index) and solve with them");
  cmd->add_option("--rigidity", args->finding.rigidity,
                  "With --find-segments: the rigidity threshold in noise floors, as 'segments' takes it")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--first-seed", args->first_seed, "The first seed (held-out seeds: measure on others than you tuned on)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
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
  cmd->add_option("--write-markers", args->markers_out,
                  "One clip: also write the first seed's markers (.c3d or .trc, by the extension) and their segment "
                  "map beside them (NAME.segments.json), for 'skeleton' or other tools")
      ->type_name("FILE.c3d|.trc");
  cmd->add_option("--json", args->json,
                  "Also write the counts as JSON: exact_trees, edges_right / edges_total, missed (true "
                  "edge -> seeds that missed it), per_seed (missed and took), joint_centre_error_mm");
  cmd->callback([args, exit_code] {
    const bool session = args->clips.size() > 1 || args->clips[0].find_first_of(":@") != std::string::npos;
    if (session && !args->markers_out.empty()) {
      spdlog::error("--write-markers takes one clip");
      *exit_code = kExitUsage;
      return;
    }
    args->clip = args->clips[0];
    *exit_code = session ? RunVirtualSession(*args) : RunVirtualMarkers(*args);
  });
}

}  // namespace app
