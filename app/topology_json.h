// The topology JSON other tools read: "segments", "mi", "root", "edges" [{parent, child, weight}].
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "libtopo/topology.h"

namespace app {

using NamedEdge = std::pair<std::string, std::string>;  // (parent, child)

nlohmann::json TopologyToJson(const topo::Topology& topology);

// `{"edges": [{"parent": a, "child": b}, ...]}`, as written for truth files.
nlohmann::json EdgesToJson(const std::vector<NamedEdge>& edges);

// The edges of a topology or truth file: `{"edges": [{"parent": a, "child": b}, ...]}` or
// `[[a, b], ...]`. Throws mocap::IoError naming the file and the fault.
std::vector<NamedEdge> ReadEdges(const std::string& path);

// Writes `json` to path through a temporary file; throws mocap::IoError.
void WriteJson(const std::string& path, const nlohmann::json& json);

}  // namespace app
