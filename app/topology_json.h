// The topology JSON other tools read: "segments", "mi", "root", "edges" [{parent, child, weight}].
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "libtopo/edge_alternatives.h"
#include "libtopo/topology.h"

namespace app {

using NamedEdge = std::pair<std::string, std::string>;  // (parent, child)

nlohmann::json TopologyToJson(const topo::Topology& topology);

// Tree edge e's alternatives as [{"parent", "child", "weight", "share"}], each replacing edge
// directed as the tree would hang it: its end below the cut is the child.
nlohmann::json AlternativesJson(const topo::Topology& topology, size_t e,
                                const std::vector<topo::EdgeAlternative>& alternatives);

// The alternatives of tree edge `e` for messages: "a-b (weighs as much in 35 % of resampled
// frames), c-d (an exact joint as well), a-e (a moves as one with b within the noise)", each
// with its share of the replicas or why it is listed.
std::string AlternativesText(const topo::Topology& topology, size_t e,
                             const std::vector<topo::EdgeAlternative>& alternatives);

// `{"edges": [{"parent": a, "child": b}, ...]}`, as written for truth files.
nlohmann::json EdgesToJson(const std::vector<NamedEdge>& edges);

// The edges of a topology or truth file: `{"edges": [{"parent": a, "child": b}, ...]}` or
// `[[a, b], ...]`. Throws mocap::IoError naming the file and the fault.
std::vector<NamedEdge> ReadEdges(const std::string& path);

// Writes `json` to path through a temporary file; throws mocap::IoError.
void WriteJson(const std::string& path, const nlohmann::json& json);

}  // namespace app
