#include "src/io/svg_plot.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <cmath>

#include <limits>
#include <sstream>

namespace synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A run where no estimate exists for the first loops, then estimates with shrinking intervals.
std::vector<EstimateSeriesPoint> Series(double first_high) {
  std::vector<EstimateSeriesPoint> points;
  for (int loop = 1; loop <= 12; ++loop) {
    EstimateSeriesPoint p;
    p.loop = loop;
    p.known = std::min(40, 5 * loop);
    p.available = loop >= 3;
    p.value = 45.0 + 10.0 / loop;
    p.low = p.known;
    p.high = loop == 3 ? first_high : p.value + 30.0 / loop;
    points.push_back(p);
  }
  return points;
}

std::vector<const tinyxml2::XMLElement*> Panels(const tinyxml2::XMLElement* svg) {
  std::vector<const tinyxml2::XMLElement*> panels;
  for (const tinyxml2::XMLElement* g = svg->FirstChildElement("g"); g != nullptr;
       g = g->NextSiblingElement("g")) {
    const char* cls = g->Attribute("class");
    if (cls != nullptr && std::string(cls) == "panel") panels.push_back(g);
  }
  return panels;
}

const tinyxml2::XMLElement* ChildWithClass(const tinyxml2::XMLElement* parent,
                                           const std::string& name, const std::string& cls) {
  for (const tinyxml2::XMLElement* e = parent->FirstChildElement(name.c_str()); e != nullptr;
       e = e->NextSiblingElement(name.c_str())) {
    const char* c = e->Attribute("class");
    if (c != nullptr && cls == c) return e;
  }
  return nullptr;
}

int CountChildren(const tinyxml2::XMLElement* parent, const char* name) {
  int count = 0;
  for (const tinyxml2::XMLElement* e = parent->FirstChildElement(name); e != nullptr;
       e = e->NextSiblingElement(name)) {
    ++count;
  }
  return count;
}

TEST(EstimatesSvg, IsValidXmlWithAViewBoxAndThreePanels) {
  const std::string svg = RenderEstimatesSvg({"Lincoln-Petersen", "Chapman", "Schnabel"},
                                             {Series(kInf), Series(80.0), Series(70.0)},
                                             "Estimates <run 1> & \"friends\"");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str(), svg.size()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->Name(), "svg");
  EXPECT_STREQ(root->Attribute("xmlns"), "http://www.w3.org/2000/svg");
  std::istringstream view_box(root->Attribute("viewBox"));
  double x = -1, y = -1, width = 0, height = 0;
  view_box >> x >> y >> width >> height;
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(y, 0.0);
  EXPECT_GT(width, 1000.0);
  EXPECT_GT(height, 300.0);

  const auto panels = Panels(root);
  ASSERT_EQ(panels.size(), 3u);
  const tinyxml2::XMLElement* title = ChildWithClass(root, "text", "figure-title");
  ASSERT_NE(title, nullptr);
  EXPECT_STREQ(title->GetText(), "Estimates <run 1> & \"friends\"");
  const char* names[] = {"Lincoln-Petersen", "Chapman", "Schnabel"};
  for (int i = 0; i < 3; ++i) {
    const tinyxml2::XMLElement* panel_title = ChildWithClass(panels[i], "text", "panel-title");
    ASSERT_NE(panel_title, nullptr);
    EXPECT_STREQ(panel_title->GetText(), names[i]);
    EXPECT_NE(ChildWithClass(panels[i], "g", "legend"), nullptr);
    EXPECT_NE(ChildWithClass(panels[i], "polyline", "known"), nullptr);
    const tinyxml2::XMLElement* ticks = ChildWithClass(panels[i], "g", "ticks");
    ASSERT_NE(ticks, nullptr);
    EXPECT_GE(CountChildren(ticks, "text"), 4);
    // One interval band and one estimate line: loops 3..12 form one run.
    EXPECT_EQ(CountChildren(ChildWithClass(panels[i], "g", "interval"), "polygon"), 1);
    EXPECT_EQ(CountChildren(ChildWithClass(panels[i], "g", "estimate"), "polyline"), 1);
  }
  // Only the first panel has an infinite upper end, so only it carries the clipping note.
  EXPECT_NE(ChildWithClass(panels[0], "text", "note"), nullptr);
  EXPECT_EQ(ChildWithClass(panels[1], "text", "note"), nullptr);
  EXPECT_EQ(ChildWithClass(panels[2], "text", "note"), nullptr);
}

TEST(EstimatesSvg, LeavesGapsWhereNoEstimateIsAvailable) {
  std::vector<EstimateSeriesPoint> points = Series(60.0);
  points[6].available = false;   // loop 7: splits loops 3..12 into 3..6 and 8..12
  points[10].available = false;  // loop 11: leaves loop 12 alone
  const std::string svg = RenderEstimatesSvg({"only"}, {points}, "gaps");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str(), svg.size()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto panels = Panels(doc.RootElement());
  ASSERT_EQ(panels.size(), 1u);
  const tinyxml2::XMLElement* estimate = ChildWithClass(panels[0], "g", "estimate");
  EXPECT_EQ(CountChildren(estimate, "polyline"), 2);
  EXPECT_EQ(CountChildren(estimate, "circle"), 1);  // loop 12 drawn as a point
  const tinyxml2::XMLElement* interval = ChildWithClass(panels[0], "g", "interval");
  EXPECT_EQ(CountChildren(interval, "polygon"), 2);
  EXPECT_EQ(CountChildren(interval, "line"), 1);
}

TEST(EstimatesSvg, DrawsEmptyPanelsAndEscapesControlCharacters) {
  const std::string svg = RenderEstimatesSvg({"a\x01"
                                              "b",
                                              "c"},
                                             {{}, {}, {}}, "t");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str(), svg.size()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  EXPECT_EQ(Panels(doc.RootElement()).size(), 3u);
  EXPECT_EQ(EscapeXml("a<b>&'\"\x02"), "a&lt;b&gt;&amp;&apos;&quot;");
}

TEST(EstimatesSvg, ClipsInfiniteUpperEndsToThePlotTop) {
  std::vector<EstimateSeriesPoint> points = Series(kInf);
  const std::string svg = RenderEstimatesSvg({"p"}, {points}, "t");
  // No coordinate is written as inf or nan.
  EXPECT_EQ(svg.find("inf\""), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_NE(svg.find("clipped to the plot top"), std::string::npos);
}

TEST(EstimatesSvg, CountsTheLoopsDrawnWithoutAnInterval) {
  std::vector<EstimateSeriesPoint> points = Series(80.0);
  // Loops 3 and 4 have an estimate but no trusted interval: NaN ends.
  for (int k : {2, 3}) {
    points[static_cast<std::size_t>(k)].low = std::nan("");
    points[static_cast<std::size_t>(k)].high = std::nan("");
  }
  const std::string svg = RenderEstimatesSvg({"p"}, {points}, "t");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_NE(svg.find("no interval at 2 loops"), std::string::npos);
  // Without such points there is no note.
  EXPECT_EQ(RenderEstimatesSvg({"p"}, {Series(80.0)}, "t").find("no interval"), std::string::npos);
}

TEST(EstimatesSvg, DrawsNoLowerEndBelowTheKnownCount) {
  std::vector<EstimateSeriesPoint> points = Series(80.0);
  points[5].low = -1493;  // a normal interval's lower end far below the 30 known
  const std::string svg = RenderEstimatesSvg({"p"}, {points}, "t");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* panel = Panels(doc.RootElement()).at(0);
  const tinyxml2::XMLElement* ticks = ChildWithClass(panel, "g", "ticks");
  ASSERT_NE(ticks, nullptr);
  int labels = 0;
  for (const tinyxml2::XMLElement* t = ticks->FirstChildElement("text"); t != nullptr;
       t = t->NextSiblingElement("text")) {
    ++labels;
    // The y axis reaches down to the smallest value drawn: the known count, not -1493.
    EXPECT_NE(t->GetText()[0], '-') << t->GetText();
  }
  EXPECT_GT(labels, 4);
}

TEST(EstimatesSvg, TheAxisSaysWhatIsCounted) {
  const std::string solutions = RenderEstimatesSvg({"p"}, {Series(80.0)}, "t");
  EXPECT_NE(solutions.find(">solutions</text>"), std::string::npos);
  EXPECT_NE(solutions.find(">known solutions</text>"), std::string::npos);
  const std::string classes =
      RenderEstimatesSvg({"p"}, {Series(80.0)}, "t", {.counted = "solution classes"});
  EXPECT_NE(classes.find(">solution classes</text>"), std::string::npos);
  EXPECT_NE(classes.find(">known solution classes</text>"), std::string::npos);
  EXPECT_EQ(classes.find(">solutions</text>"), std::string::npos);
}

}  // namespace
}  // namespace synth
