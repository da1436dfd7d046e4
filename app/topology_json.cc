#include "topology_json.h"

#include <cmath>

#include <fstream>

#include "mocap_io/atomic_file.h"
#include "mocap_io/io_error.h"

namespace app {

nlohmann::json TopologyToJson(const topo::Topology& topology) {
  nlohmann::json mi = nlohmann::json::array();
  for (Eigen::Index i = 0; i < topology.mi.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < topology.mi.cols(); ++j) row.push_back(topology.mi(i, j));
    mi.push_back(std::move(row));
  }
  nlohmann::json edges = nlohmann::json::array();
  for (const topo::TopologyEdge& e : topology.edges) {
    edges.push_back({{"parent", topology.segments[e.parent]},
                     {"child", topology.segments[e.child]},
                     {"weight", e.weight}});
  }
  return {{"segments", topology.segments},
          {"mi", std::move(mi)},
          {"root", topology.segments[topology.root]},
          {"edges", std::move(edges)}};
}

nlohmann::json AlternativesJson(const topo::Topology& topology, size_t e,
                                const std::vector<topo::EdgeAlternative>& alternatives) {
  // The child's side of the cut: its subtree. A replacement's end there is the new child.
  std::vector<bool> below(topology.segments.size(), false);
  below[topology.edges[e].child] = true;
  for (const auto& edge : topology.edges) {  // breadth first: parents come before children
    if (below[edge.parent]) below[edge.child] = true;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const topo::EdgeAlternative& alt : alternatives) {
    const int child = below[alt.a] ? alt.a : alt.b, parent = below[alt.a] ? alt.b : alt.a;
    list.push_back({{"parent", topology.segments[parent]}, {"child", topology.segments[child]},
                    {"weight", alt.weight}, {"share", alt.share}});
    if (alt.exact_joint) list.back()["exact_joint"] = true;
    if (alt.still_with >= 0) list.back()["still_with"] = topology.segments[static_cast<size_t>(alt.still_with)];
  }
  return list;
}

std::string AlternativesText(const topo::Topology& topology, size_t e,
                             const std::vector<topo::EdgeAlternative>& alternatives) {
  std::string names;
  for (const auto& alt : alternatives) {
    std::vector<std::string> why;
    if (alt.exact_joint) why.push_back("an exact joint as well");
    if (alt.share > 0.0) {
      why.push_back("weighs as much in " + std::to_string(static_cast<int>(std::lround(100 * alt.share))) +
                    " % of resampled frames");
    }
    if (alt.still_with >= 0) {
      // The tree edge's end that the replacement does not keep: one body with still_with.
      const int far = alt.a == alt.still_with ? alt.b : alt.a;
      const int own = topology.edges[e].parent == far ? topology.edges[e].child : topology.edges[e].parent;
      why.push_back(topology.segments[static_cast<size_t>(alt.still_with)] + " moves as one with " +
                    topology.segments[static_cast<size_t>(own)] + " within the noise");
    }
    std::string reasons;
    for (const std::string& w : why) reasons += (reasons.empty() ? "" : "; ") + w;
    names += (names.empty() ? "" : ", ") + topology.segments[alt.a] + "-" + topology.segments[alt.b] + " (" + reasons + ")";
  }
  return names;
}

nlohmann::json EdgesToJson(const std::vector<NamedEdge>& edges) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [parent, child] : edges) list.push_back({{"parent", parent}, {"child", child}});
  return {{"edges", std::move(list)}};
}

std::vector<NamedEdge> ReadEdges(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw mocap::IoError(path, "", "cannot open the file");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw mocap::IoError(path, "byte " + std::to_string(e.byte), "not valid JSON");
  }
  const nlohmann::json& list = json.is_object() && json.contains("edges") ? json["edges"] : json;
  if (!list.is_array()) {
    throw mocap::IoError(path, "", R"(expected {"edges": [...]} or [[parent, child], ...])");
  }
  std::vector<NamedEdge> edges;
  for (size_t k = 0; k < list.size(); ++k) {
    const nlohmann::json& e = list[k];
    if (e.is_object() && e.contains("parent") && e.contains("child") && e["parent"].is_string() &&
        e["child"].is_string()) {
      edges.emplace_back(e["parent"], e["child"]);
    } else if (e.is_array() && e.size() == 2 && e[0].is_string() && e[1].is_string()) {
      edges.emplace_back(e[0], e[1]);
    } else {
      throw mocap::IoError(path, "edge " + std::to_string(k),
                           R"(an edge is {"parent": name, "child": name} or [parent, child])");
    }
  }
  return edges;
}

void WriteJson(const std::string& path, const nlohmann::json& json) {
  mocap::WriteFileAtomically(path, [&](std::ostream& out) { out << json.dump(2) << '\n'; });
}

}  // namespace app
