// Pictures of a result, like the paper's Figures 6.1-6.3: the weight matrix as a heat map
// (panel d), the recovered tree (panel e) and stick figures at three frames (panels a-c), as SVG
// and PNG; and the tree in Graphviz DOT.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "libtopo/topology.h"

namespace app {

// One frame seen in the projection plane.
struct StickFrame {
  std::string title;
  std::vector<Eigen::Vector2d> markers;
  std::vector<Eigen::Vector2d> joints;
  std::vector<std::pair<int, int>> bones;  // between joints
};

// The weight matrix: one labelled row and column a segment, one cell an entry, a colour bar.
std::string MatrixSvg(const topo::Topology& topology, const std::string& weight_name);
// The tree, root on top, edge width by weight, each edge labelled with its weight; the edges
// `flagged` (in topology.edges' order: the data cannot decide them) dashed, with a legend.
std::string TreeSvg(const topo::Topology& topology, const std::vector<bool>& flagged = {});
// The stick figures side by side, all at one scale. y points up, as in the recordings.
std::string FramesSvg(const std::vector<StickFrame>& frames);

// Renders SVG text to a PNG file (librsvg and Cairo). Throws mocap::IoError.
void WritePng(const std::string& svg, const std::string& path);

// Throws the IoError WriteFigures would for a directory it could neither create nor write into
// (checked on the nearest part of the path that exists); creates and writes nothing.
void CheckFiguresDirectory(const std::string& directory);

// Writes mi, tree and frames as .svg and .png into `directory` (created if needed); `flagged`
// as TreeSvg takes it.
void WriteFigures(const std::string& directory, const topo::Topology& topology,
                  const std::string& weight_name, const std::vector<StickFrame>& frames,
                  const std::vector<bool>& flagged = {});

// The tree in Graphviz DOT through Boost.Graph's write_graphviz.
void WriteDot(const std::string& path, const topo::Topology& topology);

}  // namespace app
