// The pictures: well-formed SVG with what the paper's panels show, PNGs of the right size that
// are not blank, and labels that do not collide at 20 segments.
#include "figures.h"

#include <cairo.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "../mocap_io/test_files.h"
#include "mocap_io/io_error.h"

namespace app {
namespace {

// A 20-segment chain-and-branches topology with long names, as a worst case for labels.
topo::Topology TwentySegments() {
  std::vector<std::string> names;
  for (int s = 0; s < 20; ++s) names.push_back("Segment_" + std::to_string(s + 1) + (s % 2 ? "_Left" : "_Right"));
  Eigen::MatrixXd w(20, 20);
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) w(i, j) = i == j ? 0.0 : std::sin(i * 7.0 + j * 7.0) + ((i / 2 == j / 2) ? 3.0 : 0.0);
  }
  return topo::TreeFromWeights(names, w);
}

std::vector<const tinyxml2::XMLElement*> ElementsWithClass(const tinyxml2::XMLElement* root, const std::string& cls) {
  std::vector<const tinyxml2::XMLElement*> found;
  std::vector<const tinyxml2::XMLElement*> stack{root};
  while (!stack.empty()) {
    const auto* e = stack.back();
    stack.pop_back();
    if (const char* c = e->Attribute("class"); c && cls == c) found.push_back(e);
    for (const auto* child = e->FirstChildElement(); child; child = child->NextSiblingElement()) stack.push_back(child);
  }
  return found;
}

struct Svg {
  tinyxml2::XMLDocument doc;
  explicit Svg(const std::string& text) {
    EXPECT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS) << "not well-formed XML";
  }
  const tinyxml2::XMLElement* root() const { return doc.RootElement(); }
};

TEST(Figures, MatrixHasALabelPerSegmentOnBothAxesAndACellPerEntry) {
  const topo::Topology t = TwentySegments();
  Svg svg(MatrixSvg(t, "mutual information"));
  ASSERT_NE(svg.root(), nullptr);
  const auto rows = ElementsWithClass(svg.root(), "row-label");
  const auto columns = ElementsWithClass(svg.root(), "column-label");
  ASSERT_EQ(rows.size(), 20u);
  ASSERT_EQ(columns.size(), 20u);
  EXPECT_EQ(ElementsWithClass(svg.root(), "cell").size(), 400u);
  EXPECT_EQ(ElementsWithClass(svg.root(), "bar-label").size(), 3u);
  std::set<std::string> names;
  for (const auto* r : rows) names.insert(r->GetText());
  EXPECT_EQ(names.size(), 20u);
  // Legible: rows at least a font height apart.
  std::vector<double> ys;
  for (const auto* r : rows) ys.push_back(r->DoubleAttribute("y"));
  std::sort(ys.begin(), ys.end());
  for (size_t k = 1; k < ys.size(); ++k) EXPECT_GE(ys[k] - ys[k - 1], 12.0);
}

// Edges the data cannot decide are dashed, the others not, and a legend says what dashes mean.
TEST(Figures, FlaggedTreeEdgesAreDashed) {
  const topo::Topology t = TwentySegments();
  std::vector<bool> flagged(t.edges.size(), false);
  flagged[2] = flagged[7] = true;
  Svg svg(TreeSvg(t, flagged));
  ASSERT_NE(svg.root(), nullptr);
  const auto dashed = ElementsWithClass(svg.root(), "edge flagged");
  ASSERT_EQ(dashed.size(), 2u);
  for (const auto* line : dashed) EXPECT_NE(line->Attribute("stroke-dasharray"), nullptr);
  for (const auto* line : ElementsWithClass(svg.root(), "edge")) EXPECT_EQ(line->Attribute("stroke-dasharray"), nullptr);
  EXPECT_EQ(ElementsWithClass(svg.root(), "legend").size(), 1u);
  Svg plain(TreeSvg(t));
  EXPECT_TRUE(ElementsWithClass(plain.root(), "edge flagged").empty());
  EXPECT_TRUE(ElementsWithClass(plain.root(), "legend").empty());
}

TEST(Figures, TreeHasALineAndALabelPerEdgeAndNoCollidingNames) {
  const topo::Topology t = TwentySegments();
  Svg svg(TreeSvg(t));
  ASSERT_NE(svg.root(), nullptr);
  EXPECT_EQ(ElementsWithClass(svg.root(), "edge").size(), 19u);
  EXPECT_EQ(ElementsWithClass(svg.root(), "edge-label").size(), 19u);
  const auto labels = ElementsWithClass(svg.root(), "node-label");
  ASSERT_EQ(labels.size(), 20u);
  // Names on one row must not overlap: 11 px text is at most 0.62 em a character wide.
  for (size_t a = 0; a < labels.size(); ++a) {
    for (size_t b = a + 1; b < labels.size(); ++b) {
      if (labels[a]->DoubleAttribute("y") != labels[b]->DoubleAttribute("y")) continue;
      const double half = 0.5 * 11 * 0.62 * (std::strlen(labels[a]->GetText()) + std::strlen(labels[b]->GetText()));
      EXPECT_GE(std::abs(labels[a]->DoubleAttribute("x") - labels[b]->DoubleAttribute("x")), half)
          << labels[a]->GetText() << " / " << labels[b]->GetText();
    }
  }
  // The root is on top.
  const auto nodes = ElementsWithClass(svg.root(), "node");
  double top = INFINITY;
  for (const auto* n : nodes) top = std::min(top, n->DoubleAttribute("cy"));
  for (const auto* l : labels) {
    if (t.segments[t.root] == l->GetText()) {
      EXPECT_NEAR(l->DoubleAttribute("y"), top - 11, 1e-9);
    }
  }
}

TEST(Figures, FramesDrawEveryBoneAndMarker) {
  std::vector<StickFrame> frames;
  for (int k = 0; k < 3; ++k) {
    frames.push_back({"frame " + std::to_string(k),
                      {{0, 0}, {1, 1}, {2, 0.5 * k}},
                      {{0, 0}, {1, 2}, {2, 1}},
                      {{0, 1}, {1, 2}}});
  }
  Svg svg(FramesSvg(frames));
  ASSERT_NE(svg.root(), nullptr);
  EXPECT_EQ(ElementsWithClass(svg.root(), "frame").size(), 3u);
  EXPECT_EQ(ElementsWithClass(svg.root(), "bone").size(), 6u);
  EXPECT_EQ(ElementsWithClass(svg.root(), "marker").size(), 9u);
}

TEST(Figures, PngsHaveTheSvgSizeAndAreNotBlank) {
  testing_files::ScratchDir dir;
  const topo::Topology t = TwentySegments();
  std::vector<StickFrame> frames(3, StickFrame{"f", {{0, 0}, {3, 4}}, {{0, 0}, {3, 4}}, {{0, 1}}});
  WriteFigures(dir.path().string(), t, "joint weight", frames);
  for (const char* name : {"mi", "tree", "frames"}) {
    SCOPED_TRACE(name);
    Svg svg(testing_files::ReadAll((dir.path() / (std::string(name) + ".svg")).string()));
    cairo_surface_t* png = cairo_image_surface_create_from_png((dir.path() / (std::string(name) + ".png")).c_str());
    ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
    const int width = cairo_image_surface_get_width(png), height = cairo_image_surface_get_height(png);
    EXPECT_EQ(width, static_cast<int>(std::ceil(svg.root()->DoubleAttribute("width"))));
    EXPECT_EQ(height, static_cast<int>(std::ceil(svg.root()->DoubleAttribute("height"))));
    // Not blank: many pixels differ from the white background.
    const unsigned char* data = cairo_image_surface_get_data(png);
    const int stride = cairo_image_surface_get_stride(png);
    int inked = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const unsigned char* px = data + y * stride + 4 * x;
        inked += px[0] < 200 || px[1] < 200 || px[2] < 200;
      }
    }
    EXPECT_GT(inked, width * height / 200);
    cairo_surface_destroy(png);
  }
}

TEST(Figures, CheckFiguresDirectoryTakesNewDirectoriesAndRefusesFiles) {
  testing_files::ScratchDir dir;
  EXPECT_NO_THROW(app::CheckFiguresDirectory(dir.File("new/deeper")));
  EXPECT_NO_THROW(app::CheckFiguresDirectory(dir.path().string()));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // nothing created
  const std::string file = dir.Write("file", "x");
  EXPECT_THROW(app::CheckFiguresDirectory(file + "/figures"), mocap::IoError);
  EXPECT_THROW(app::CheckFiguresDirectory(file), mocap::IoError);
}

TEST(Figures, DotHasEveryNodeAndEdge) {
  testing_files::ScratchDir dir;
  const topo::Topology t = TwentySegments();
  WriteDot(dir.File("tree.dot"), t);
  const std::string dot = testing_files::ReadAll(dir.File("tree.dot"));
  EXPECT_EQ(dot.rfind("digraph", 0), 0u);
  size_t arrows = 0;
  for (size_t at = dot.find("->"); at != std::string::npos; at = dot.find("->", at + 2)) ++arrows;
  EXPECT_EQ(arrows, 19u);
  EXPECT_NE(dot.find("Segment_20_Left"), std::string::npos);
}

}  // namespace
}  // namespace app
