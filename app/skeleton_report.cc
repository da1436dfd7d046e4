#include "skeleton_report.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "topology_json.h"

namespace app {
namespace {

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string OutlierNote(const topo::RigidTrack& t) {
  if (t.outlying_samples == 0) return {};
  std::string note = "segment " + t.name + ": " + std::to_string(t.outlying_samples) +
                     " marker samples lie far from where its poses put them (spikes, ghosts or swaps: farther than "
                     "the segment's markers lie from their centre), left out of its fit rms and noise";
  if (t.outlying_frames > 0) {
    note += "; unposed in " + std::to_string(t.outlying_frames) +
            " frames where fewer of its markers fit than a pose needs";
  }
  return note;
}

std::string MissingSegmentsNote(const pipeline::SkeletonSolution& solution, size_t trial) {
  const pipeline::TrialResult& t = solution.trials.at(trial);
  if (!t.rejected.empty()) return {};
  std::string missing;
  for (size_t s = 0; s < solution.tracks.size() && s < t.fit_rms_mm.size(); ++s) {
    if (std::isfinite(t.fit_rms_mm[s])) continue;
    const bool elsewhere = std::any_of(solution.trials.begin(), solution.trials.end(), [&](const auto& other) {
      return other.rejected.empty() && s < other.fit_rms_mm.size() && std::isfinite(other.fit_rms_mm[s]);
    });
    if (elsewhere) missing += (missing.empty() ? "" : ", ") + solution.tracks[s].name;
  }
  if (missing.empty()) return {};
  std::string note = "trial " + t.name + " has no marker of " + missing + ", which the session's other trials have";
  if (!t.unknown_labels.empty()) {
    note += "; its labels in no segment: ";
    for (size_t i = 0; i < t.unknown_labels.size() && i < 8; ++i) note += (i ? ", " : "") + t.unknown_labels[i];
    if (t.unknown_labels.size() > 8) note += ", ...";
  }
  return note + " (labelled otherwise?)";
}

nlohmann::json JsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json TrialJson(const pipeline::SkeletonSolution& solution, size_t trial) {
  const pipeline::TrialResult& t = solution.trials.at(trial);
  nlohmann::json json = {{"name", t.name}, {"frames", t.frames}, {"rate", t.rate}};
  if (!t.source.empty()) json["file"] = t.source;
  if (!t.rejected.empty()) {
    json["status"] = "rejected";
    json["error"] = t.rejected;
    return json;
  }
  json["status"] = "used";
  nlohmann::json segments = nlohmann::json::object();
  std::optional<double> worst;
  for (size_t s = 0; s < solution.tracks.size(); ++s) {
    segments[solution.tracks[s].name] = {{"fit_rms_mm", JsonNumber(t.fit_rms_mm[s])},
                                         {"marker_rms_mm", JsonNumber(t.marker_rms_mm[s])},
                                         {"marker_max_mm", JsonNumber(t.marker_max_mm[s])}};
    if (std::isfinite(t.marker_rms_mm[s])) worst = std::max(worst.value_or(0.0), t.marker_max_mm[s]);
  }
  json["segments"] = std::move(segments);
  // The whole trial's figure: the segments' rms combined, and the largest distance of any.
  json["marker_rms_mm"] = JsonNumber(t.MarkerRmsMm());
  json["marker_max_mm"] = worst ? nlohmann::json(*worst) : nlohmann::json(nullptr);
  if (!t.misfit.empty()) json["misfit"] = t.misfit;
  if (!t.unknown_labels.empty()) json["labels_in_no_segment"] = t.unknown_labels;
  return json;
}

nlohmann::json SkeletonReport(const pipeline::SkeletonSolution& solution) {
  const topo::Topology& topology = solution.topology;
  const topo::RecoveredSkeleton& skeleton = solution.skeleton;
  nlohmann::json report = TopologyToJson(topology);
  report["weights"] = pipeline::ToString(solution.weights);
  if (solution.rigid_mi) {
    report["mi_method"] = topo::ToString(solution.rigid_mi->method);
    if (solution.rigid_mi->method == topo::MiMethod::kSampled) {
      report["mi_tolerance"] = solution.rigid_mi->sampled.tolerance;
      report["mi_references"] = solution.rigid_mi->sampled.most;
    }
  }
  report["model"] = pipeline::ToString(solution.model);
  const topo::JointChainSummary chain = topo::SummariseJointChain(skeleton, solution.tracks);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const int child_segment = topology.edges[e].child;
    size_t s = 0;
    while (skeleton.track[s] != child_segment) ++s;
    nlohmann::json& edge = report["edges"][e];
    edge["joint_centre_mean_mm"] = Vector(chain.mean_position[s]);
    edge["joint_centre_in_parent_mm"] = Vector(skeleton.joint[s].in_a);
    edge["joint_fit_rms_mm"] = skeleton.joint[s].rms;
    // A hinge whose place along its axis the motion leaves free: set level with its neighbours.
    edge["hinge_levelled"] = skeleton.joint[s].levelled_axis_in_a.has_value();
    if (const auto& axis = skeleton.joint[s].levelled_axis_in_a) edge["hinge_axis_in_parent"] = Vector(*axis);
    edge["bone_deviation_rms_mm"] = chain.deviation_rms[s];
    edge["confidence"] = JsonNumber(solution.margins[e]);
    edge["alternatives"] = AlternativesJson(solution.topology, e, solution.alternatives[e]);
    edge["undetermined"] = static_cast<bool>(solution.undetermined[e]);
    edge["rigid"] = static_cast<bool>(solution.rigid[e]);
    edge["turning_rms_rad"] = solution.turning[e];
    edge["noise_turning_rms_rad"] = solution.noise_turning[e];
  }
  nlohmann::json groups = nlohmann::json::array();
  for (const auto& group : solution.rigid_groups) {
    nlohmann::json& names = groups.emplace_back(nlohmann::json::array());
    for (const int s : group) names.push_back(solution.tracks[s].name);
  }
  report["rigid_groups"] = std::move(groups);
  nlohmann::json segments = nlohmann::json::object();
  for (size_t s = 0; s < solution.tracks.size(); ++s) {
    const auto& t = solution.tracks[s];
    if (solution.spm_tracks.empty()) {
      segments[t.name] = {{"model", topo::ToString(t.model)}, {"fit_rms_mm", t.rms}};
    } else {
      // The tree came from the SPM fits; the joints and the BVH's motion from the 3-D ones.
      segments[t.name] = {{"model", "spm"}, {"fit_rms_mm", solution.spm_tracks[s].rms},
                          {"skeleton_model", topo::ToString(t.model)}, {"skeleton_fit_rms_mm", t.rms}};
    }
    segments[t.name]["outlying_samples"] = t.outlying_samples;
    segments[t.name]["outlying_frames"] = t.outlying_frames;
  }
  report["segment_fits"] = std::move(segments);
  nlohmann::json left_out = nlohmann::json::array();
  for (const auto& dropped : solution.dropped_segments) left_out.push_back({{"segment", dropped.name}, {"reason", dropped.reason}});
  report["left_out_segments"] = std::move(left_out);
  nlohmann::json trials = nlohmann::json::array();
  for (size_t i = 0; i < solution.trials.size(); ++i) trials.push_back(TrialJson(solution, i));
  report["trials"] = std::move(trials);
  return report;
}

}  // namespace app
