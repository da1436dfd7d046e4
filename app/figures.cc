#include "figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "mocap_io/atomic_file.h"
#include "mocap_io/io_error.h"
#include "module_symbol.h"
#include "png_render.h"

namespace app {
namespace {

std::string Escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Fixed(double v, int digits = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// A perceptually ordered ramp (viridis, sampled at five stops), t in [0, 1].
std::string Colour(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int k = std::min(3, static_cast<int>(t));
  const double f = t - k;
  std::ostringstream s;
  s << "rgb(";
  for (int c = 0; c < 3; ++c) s << (c ? "," : "") << static_cast<int>(stops[k][c] + f * (stops[k + 1][c] - stops[k][c]));
  s << ")";
  return s.str();
}

std::string Header(double width, double height) {
  std::ostringstream s;
  s << R"svg(<?xml version="1.0" encoding="UTF-8"?>)svg" << "\n"
    << R"svg(<svg xmlns="http://www.w3.org/2000/svg" width=")svg" << width << R"svg(" height=")svg" << height
    << R"svg(" viewBox="0 0 )svg" << width << ' ' << height << R"svg(" font-family="DejaVu Sans, sans-serif">)svg" << "\n"
    << R"svg(<rect width="100%" height="100%" fill="white"/>)svg" << "\n";
  return s.str();
}

}  // namespace

std::string MatrixSvg(const topo::Topology& topology, const std::string& weight_name) {
  const auto n = static_cast<int>(topology.segments.size());
  const double cell = 24, margin = 120, bar = 70;
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      lo = std::min(lo, topology.mi(i, j));
      hi = std::max(hi, topology.mi(i, j));
    }
  }
  if (!(hi > lo)) hi = lo + 1.0;
  const double size = n * cell;
  std::ostringstream s;
  s << Header(margin + size + bar + 60, margin + size + 30);
  s << R"svg(<text x=")svg" << margin << R"svg(" y="18" font-size="13">)svg" << Escape(weight_name) << " between segments</text>\n";
  for (int i = 0; i < n; ++i) {
    const double y = margin + i * cell + cell * 0.7, x = margin + i * cell + cell * 0.65;
    s << R"svg(<text class="row-label" x=")svg" << margin - 6 << R"svg(" y=")svg" << y
      << R"svg(" font-size="11" text-anchor="end">)svg" << Escape(topology.segments[i]) << "</text>\n";
    s << R"svg(<text class="column-label" transform="translate()svg" << x << ',' << margin - 6
      << R"svg() rotate(-90)" font-size="11">)svg" << Escape(topology.segments[i]) << "</text>\n";
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double v = topology.mi(i, j);
      s << R"svg(<rect class="cell" x=")svg" << margin + j * cell << R"svg(" y=")svg" << margin + i * cell
        << R"svg(" width=")svg" << cell << R"svg(" height=")svg" << cell << R"svg(" fill=")svg"
        << (i == j ? std::string("rgb(230,230,230)") : Colour((v - lo) / (hi - lo)))
        << R"svg(" stroke="white" stroke-width="0.5"><title>)svg" << Escape(topology.segments[i]) << " - "
        << Escape(topology.segments[j]) << ": " << Fixed(v, 3) << "</title></rect>\n";
    }
  }
  // The colour bar, with its lowest, middle and highest values.
  const double bx = margin + size + 24;
  for (int k = 0; k < 50; ++k) {
    s << R"svg(<rect x=")svg" << bx << R"svg(" y=")svg" << margin + size * (49 - k) / 50.0 << R"svg(" width="16" height=")svg"
      << size / 50.0 + 0.5 << R"svg(" fill=")svg" << Colour(k / 49.0) << R"svg("/>)svg" << "\n";
  }
  for (int k = 0; k <= 2; ++k) {
    s << R"svg(<text class="bar-label" x=")svg" << bx + 20 << R"svg(" y=")svg" << margin + size * (1.0 - k / 2.0) + 4
      << R"svg(" font-size="10">)svg" << Fixed(lo + (hi - lo) * k / 2.0) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string TreeSvg(const topo::Topology& topology, const std::vector<bool>& flagged) {
  const auto n = static_cast<int>(topology.segments.size());
  std::vector<std::vector<int>> children(n);
  std::vector<int> depth(n, 0);
  for (const auto& e : topology.edges) {
    children[e.parent].push_back(e.child);
    depth[e.child] = depth[e.parent] + 1;  // edges come breadth first
  }
  // Leaves evenly spaced in depth-first order, each parent centred over its children.
  std::vector<double> x(n, 0.0);
  double next_leaf = 0.0;
  const std::function<void(int)> place = [&](int v) {
    if (children[v].empty()) {
      x[v] = next_leaf++;
      return;
    }
    for (const int c : children[v]) place(c);
    x[v] = 0.5 * (x[children[v].front()] + x[children[v].back()]);
  };
  place(topology.root);
  const int depth_max = *std::max_element(depth.begin(), depth.end());
  // Leaves far enough apart that the longest two names (11 px, at most 0.62 em a character)
  // cannot meet.
  size_t longest = 0;
  for (const auto& name : topology.segments) longest = std::max(longest, name.size());
  const double dx = std::max(96.0, 0.62 * 11.0 * static_cast<double>(longest) + 12.0), dy = 80, pad = 60;
  const auto px = [&](int v) { return pad + 0.5 * dx + x[v] * dx; };
  const auto py = [&](int v) { return pad + depth[v] * dy; };
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& e : topology.edges) {
    lo = std::min(lo, e.weight);
    hi = std::max(hi, e.weight);
  }
  std::ostringstream s;
  s << Header(2 * pad + std::max(0.0, next_leaf - 1) * dx + dx, 2 * pad + depth_max * dy);
  bool any_flagged = false;
  for (size_t k = 0; k < topology.edges.size(); ++k) {
    const auto& e = topology.edges[k];
    const double width = 1.0 + 5.0 * (hi > lo ? (e.weight - lo) / (hi - lo) : 0.5);
    // An edge the data cannot decide is drawn dashed.
    const bool dashed = k < flagged.size() && flagged[k];
    any_flagged |= dashed;
    s << R"svg(<line class=")svg" << (dashed ? "edge flagged" : "edge") << R"svg(" x1=")svg" << px(e.parent)
      << R"svg(" y1=")svg" << py(e.parent) << R"svg(" x2=")svg" << px(e.child) << R"svg(" y2=")svg" << py(e.child)
      << R"svg(" stroke="rgb(59,82,139)" stroke-width=")svg" << width << '"'
      << (dashed ? R"svg( stroke-dasharray="7,5")svg" : "") << "/>\n";
    s << R"svg(<text class="edge-label" x=")svg" << 0.5 * (px(e.parent) + px(e.child)) + 4 << R"svg(" y=")svg"
      << 0.5 * (py(e.parent) + py(e.child)) << R"svg(" font-size="10" fill="rgb(120,20,20)" stroke="white" stroke-width="3" paint-order="stroke">)svg"
      << Fixed(e.weight) << "</text>\n";
  }
  if (any_flagged) {
    s << R"svg(<text class="legend" x=")svg" << pad * 0.25 << R"svg(" y=")svg" << pad * 0.4
      << R"svg(" font-size="11">dashed: an edge the data cannot decide (it has alternatives, or its pair hardly turns)</text>)svg"
      << "\n";
  }
  for (int v = 0; v < n; ++v) {
    s << R"svg(<circle class="node" cx=")svg" << px(v) << R"svg(" cy=")svg" << py(v) << R"svg(" r="6" fill=")svg"
      << (v == topology.root ? "rgb(253,231,37)" : "white") << R"svg(" stroke="black"/>)svg" << "\n";
    s << R"svg(<text class="node-label" x=")svg" << px(v) << R"svg(" y=")svg" << py(v) - 11
      << R"svg(" font-size="11" text-anchor="middle" stroke="white" stroke-width="3" paint-order="stroke">)svg" << Escape(topology.segments[v]) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string FramesSvg(const std::vector<StickFrame>& frames) {
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const auto& f : frames) {
    for (const auto* points : {&f.markers, &f.joints}) {
      for (const auto& p : *points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  }
  const double panel = 300, pad = 20;
  const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-9});
  const double scale = (panel - 2 * pad) / extent;
  std::ostringstream s;
  s << Header(panel * static_cast<double>(frames.size()), panel + 24);
  for (size_t k = 0; k < frames.size(); ++k) {
    const double ox = panel * static_cast<double>(k);
    const auto X = [&](const Eigen::Vector2d& p) { return ox + pad + (p.x() - lo.x()) * scale; };
    const auto Y = [&](const Eigen::Vector2d& p) { return panel - pad - (p.y() - lo.y()) * scale; };
    const StickFrame& f = frames[k];
    s << R"svg(<g class="frame"><text x=")svg" << ox + pad << R"svg(" y=")svg" << panel + 16 << R"svg(" font-size="12">)svg"
      << Escape(f.title) << "</text>\n";
    for (const auto& m : f.markers) {
      s << R"svg(<circle class="marker" cx=")svg" << X(m) << R"svg(" cy=")svg" << Y(m) << R"svg(" r="2" fill="rgb(150,150,150)"/>)svg" << "\n";
    }
    for (const auto& [a, b] : f.bones) {
      s << R"svg(<line class="bone" x1=")svg" << X(f.joints[a]) << R"svg(" y1=")svg" << Y(f.joints[a]) << R"svg(" x2=")svg"
        << X(f.joints[b]) << R"svg(" y2=")svg" << Y(f.joints[b]) << R"svg(" stroke="rgb(33,145,140)" stroke-width="2.5"/>)svg" << "\n";
    }
    for (const auto& j : f.joints) {
      s << R"svg(<circle class="joint" cx=")svg" << X(j) << R"svg(" cy=")svg" << Y(j) << R"svg(" r="3" fill="rgb(68,1,84)"/>)svg" << "\n";
    }
    s << "</g>\n";
  }
  s << "</svg>\n";
  return s.str();
}

namespace {

// The renderer module, loaded once; NULL with the reason in `why` when it cannot be.
decltype(&mocaptopo_svg_to_png) PngRenderer(std::string& why) {
  static std::string reason;
  static const auto render =
      reinterpret_cast<decltype(&mocaptopo_svg_to_png)>(ModuleSymbol(MOCAPTOPO_PNG_MODULE, "mocaptopo_svg_to_png", reason));
  why = reason;
  return render;
}

}  // namespace

void WritePng(const std::string& svg, const std::string& path) {
  std::string why;
  const auto render = PngRenderer(why);
  if (!render) throw mocap::IoError(path, "", "cannot load the PNG renderer: " + why);
  mocap::WriteFileAtomically(path, [&](std::ostream& out) {
    const PngSink sink = [](void* closure, const unsigned char* data, unsigned int length) {
      static_cast<std::ostream*>(closure)->write(reinterpret_cast<const char*>(data), length);
      return 0;
    };
    char error[512] = "";
    if (render(svg.data(), svg.size(), sink, &out, error, sizeof error) != 0) throw mocap::IoError(path, "", error);
  });
}

void CheckFiguresDirectory(const std::string& directory) {
  namespace fs = std::filesystem;
  fs::path existing = fs::absolute(fs::path(directory));
  std::error_code ec;
  while (!fs::exists(existing, ec) && existing.has_parent_path() && existing.parent_path() != existing) {
    existing = existing.parent_path();
  }
  if (!fs::is_directory(existing, ec)) throw mocap::IoError(directory, "", "cannot create the directory: " + existing.string() + " is not one");
  mocap::CheckWritable((existing / "mi.svg").string());
}

void WriteFigures(const std::string& directory, const topo::Topology& topology,
                  const std::string& weight_name, const std::vector<StickFrame>& frames,
                  const std::vector<bool>& flagged) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw mocap::IoError(directory, "", "cannot create the directory: " + ec.message());
  const std::pair<const char*, std::string> figures[] = {
      {"mi", MatrixSvg(topology, weight_name)}, {"tree", TreeSvg(topology, flagged)}, {"frames", FramesSvg(frames)}};
  for (const auto& [name, svg] : figures) {
    const std::string base = (std::filesystem::path(directory) / name).string();
    mocap::WriteFileAtomically(base + ".svg", [&](std::ostream& out) { out << svg; });
    WritePng(svg, base + ".png");
  }
}


}  // namespace app
