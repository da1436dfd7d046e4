#include <iomanip>
#include <map>
#include <sstream>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphviz.hpp>

#include "figures.h"
#include "mocap_io/atomic_file.h"

namespace app {

void WriteDot(const std::string& path, const topo::Topology& topology) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  Graph graph(topology.segments.size());
  std::map<std::pair<size_t, size_t>, std::string> weights;
  for (const auto& e : topology.edges) {
    const auto parent = static_cast<size_t>(e.parent), child = static_cast<size_t>(e.child);
    boost::add_edge(parent, child, graph);
    std::ostringstream weight;
    weight << std::fixed << std::setprecision(3) << e.weight;
    weights[{parent, child}] = weight.str();
  }
  const auto edge_label = [&](std::ostream& out, const Graph::edge_descriptor& e) {
    out << "[label=\"" << weights.at({boost::source(e, graph), boost::target(e, graph)}) << "\"]";
  };
  mocap::WriteFileAtomically(path, [&](std::ostream& out) {
    boost::write_graphviz(out, graph, boost::make_label_writer(topology.segments.data()), edge_label);
  });
}

}  // namespace app
