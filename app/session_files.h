// A session's files: its trials read as the solver takes them, their output names, and the
// outputs of a solved session written into one folder.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/skeleton_solve.h"

namespace app {

// A C3D or TRC file's markers as a trial named after the file. Throws mocap::IoError for a file
// that cannot be read or is not 3-D markers (a BVH, a points2d CSV).
pipeline::Trial ReadTrial(const std::string& path, std::vector<std::string>* warnings = nullptr);

// The trials at `paths`, each named as TrialNames names it, logging each one's size and what its
// reader noticed. Throws mocap::IoError for the first that cannot be read.
std::vector<pipeline::Trial> ReadTrials(const std::vector<std::string>& paths);

// Output names for the trials at `paths`: each file's name without its extension, made unique
// with "_2", "_3", ... where two would clash (case aside, as on case-insensitive disks) or where
// one is `reserved` (the names of a session's own files).
std::vector<std::string> TrialNames(const std::vector<std::string>& paths,
                                    const std::vector<std::string>& reserved = {"skeleton"});

// Writes `report` as skeleton.json and each used trial's motion on the session's skeleton as
// <trial>.bvh into `directory` (created if needed), each file atomically. Returns the paths
// written. Throws mocap::IoError.
std::vector<std::string> WriteSessionOutputs(const std::string& directory, const pipeline::SkeletonSolution& solution,
                                             const nlohmann::json& report);

}  // namespace app
