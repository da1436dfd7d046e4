// The report `skeleton` and `batch` write beside the BVH: the tree, its evidence, each segment's
// fit and each trial's fit to the session's skeleton.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/skeleton_solve.h"

namespace app {

// The topology's fields (segments, mi, root, edges) and per edge its joint centre (mean place in
// the world and in the parent's frame, mm), fit residual, bone deviation, confidence and
// alternatives (AlternativesJson); "weights",
// "model", "segment_fits" (model, fit RMS and outlying samples and frames per segment, over all
// trials) and "trials" (TrialJson
// of each).
nlohmann::json SkeletonReport(const pipeline::SkeletonSolution& solution);

// Empty, or what a segment's fit left out: its outlying marker samples and the frames they
// unposed (topo::RigidTrack::outlying_samples, outlying_frames), for the logs.
std::string OutlierNote(const topo::RigidTrack& track);

// Empty, or which segments a used trial of a session has no marker of while another trial has
// (a trial labelled otherwise, or a marker set changed mid-session), with the trial's labels in
// no segment; for the logs.
std::string MissingSegmentsNote(const pipeline::SkeletonSolution& solution, size_t trial);

// A figure as JSON: null where it is not finite (JSON has no NaN or infinity).
nlohmann::json JsonNumber(double value);

// Tree edge e's alternatives: [{"parent", "child", "weight", "share"}], each replacement
// directed as it would hang in the tree; "share" is the bootstrap replicas it outweighs e in.
nlohmann::json AlternativesJson(const pipeline::SkeletonSolution& solution, size_t e);

// One trial: name, frames, rate, "status" ("used" or "rejected", with "error"), and per segment
// its fit RMS and the RMS and largest distance between its markers and where the skeleton puts
// them (mm); NaN figures as null.
nlohmann::json TrialJson(const pipeline::SkeletonSolution& solution, size_t trial);

}  // namespace app
