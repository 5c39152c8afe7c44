#include "src/io/linkage_svg.h"

#include "src/io/svg_test_util.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace synth {
namespace {

constexpr int kTasks = 4;

// A four-bar-shaped drawing: ground A–B, crank A–C, rocker B–D, coupler plate C–D–P, with the
// crank turned a little further at each task. Coordinates are in the tens, off the origin, so
// that the fitted view box is not trivially around zero.
LinkageDrawing FourBarDrawing() {
  LinkageDrawing drawing;
  drawing.title = "test linkage";
  drawing.units = "mm";
  drawing.joint_names = {"A", "B", "C", "D", "P"};
  drawing.links = {{0, 1}, {0, 2}, {1, 3}, {2, 3, 4}};
  drawing.ground_joints = {0, 1};
  drawing.curve_label = "coupler curve";
  const Eigen::Vector2d a(10.0, 20.0), b(50.0, 18.0);
  std::vector<Eigen::Vector2d> curve;
  for (int t = 0; t < kTasks; ++t) {
    const double angle = 0.4 + 0.3 * t;
    const Eigen::Vector2d c = a + 15.0 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d d =
        b + 25.0 * Eigen::Vector2d(std::cos(1.7 - 0.1 * t), std::sin(1.7 - 0.1 * t));
    const Eigen::Vector2d p = 0.5 * (c + d) + Eigen::Vector2d(0.0, 12.0);
    drawing.joints_per_task.push_back({a, b, c, d, p});
    drawing.task_points.push_back(p);
    curve.push_back(p);
  }
  drawing.curves.push_back(curve);
  return drawing;
}

using test_util::Named;
using test_util::Numbers;
using test_util::WithClass;

// The view box contains (x, −y) for every joint of every task.
void ExpectViewBoxContainsJoints(const tinyxml2::XMLElement* svg, const LinkageDrawing& drawing) {
  ASSERT_NE(svg->Attribute("viewBox"), nullptr);
  const std::vector<double> box = Numbers(svg->Attribute("viewBox"));
  ASSERT_EQ(box.size(), 4u);
  EXPECT_GT(box[2], 0.0);
  EXPECT_GT(box[3], 0.0);
  for (const auto& joints : drawing.joints_per_task) {
    for (const Eigen::Vector2d& p : joints) {
      EXPECT_GT(p.x(), box[0]);
      EXPECT_LT(p.x(), box[0] + box[2]);
      EXPECT_GT(-p.y(), box[1]);
      EXPECT_LT(-p.y(), box[1] + box[3]);
    }
  }
}

TEST(LinkageSvg, DrawsEveryLinkAtEveryTaskInsideTheViewBox) {
  const LinkageDrawing drawing = FourBarDrawing();
  std::string why;
  ASSERT_TRUE(drawing.Validate(&why)) << why;
  const std::string svg = RenderLinkageSvg(drawing);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->Name(), "svg");
  ExpectViewBoxContainsJoints(root, drawing);
  EXPECT_EQ(WithClass(root, "link").size(), drawing.links.size() * kTasks);
  EXPECT_EQ(WithClass(root, "task-pose").size(), static_cast<std::size_t>(kTasks));
  EXPECT_EQ(WithClass(root, "task-point").size(), static_cast<std::size_t>(kTasks));
  EXPECT_EQ(WithClass(root, "ground-symbol").size(), 2u);
  EXPECT_EQ(WithClass(root, "curve").size(), 1u);
  // Joint labels once, at the first task; the ternary plate is a polygon.
  EXPECT_EQ(WithClass(root, "joint-label").size(), drawing.joint_names.size());
  int polygons = 0;
  for (const tinyxml2::XMLElement* e : WithClass(root, "link")) {
    polygons += std::string(e->Name()) == "polygon" ? 1 : 0;
  }
  EXPECT_EQ(polygons, kTasks);
  EXPECT_TRUE(Named(root, "animate").empty());
}

TEST(LinkageSvg, AnimationHasOneValuePerTask) {
  const LinkageDrawing drawing = FourBarDrawing();
  const std::string svg = RenderLinkageAnimationSvg(drawing);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->Name(), "svg");
  ExpectViewBoxContainsJoints(root, drawing);
  // One moving copy of each link.
  EXPECT_EQ(WithClass(root, "link").size(), drawing.links.size());
  const std::vector<const tinyxml2::XMLElement*> animations = Named(root, "animate");
  // Per link: 4 (bar ends) or 1 (plate points); per joint cx, cy; per label x, y; the ring's
  // cx, cy; one opacity per task caption.
  EXPECT_EQ(animations.size(), 3u * 4u + 1u + 5u * 2u + 5u * 2u + 2u + kTasks);
  for (const tinyxml2::XMLElement* a : animations) {
    ASSERT_NE(a->Attribute("values"), nullptr);
    const std::string values = a->Attribute("values");
    EXPECT_EQ(std::count(values.begin(), values.end(), ';'), kTasks - 1) << values;
    EXPECT_STREQ(a->Attribute("dur"), "4s");
    EXPECT_STREQ(a->Attribute("repeatCount"), "indefinite");
    EXPECT_STREQ(a->Attribute("calcMode"), "discrete");
  }
  // The crank's moving end goes through C at every task.
  const tinyxml2::XMLElement* crank = WithClass(root, "link")[1];
  const tinyxml2::XMLElement* x2 = nullptr;
  for (const tinyxml2::XMLElement* a = crank->FirstChildElement("animate"); a != nullptr;
       a = a->NextSiblingElement("animate")) {
    if (std::string(a->Attribute("attributeName")) == "x2") x2 = a;
  }
  ASSERT_NE(x2, nullptr);
  std::string values = x2->Attribute("values");
  std::replace(values.begin(), values.end(), ';', ' ');
  const std::vector<double> xs = Numbers(values);
  ASSERT_EQ(xs.size(), static_cast<std::size_t>(kTasks));
  for (int t = 0; t < kTasks; ++t) EXPECT_NEAR(xs[t], drawing.joints_per_task[t][2].x(), 1e-3);
}

// FourBarDrawing with a continuous motion of `frames` frames: the crank turning a full turn.
LinkageDrawing MovingDrawing(int frames) {
  LinkageDrawing drawing = FourBarDrawing();
  const Eigen::Vector2d a(10.0, 20.0), b(50.0, 18.0);
  for (int f = 0; f < frames; ++f) {
    const double angle = 2.0 * std::acos(-1.0) * f / frames;
    const Eigen::Vector2d c = a + 15.0 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d d = b + Eigen::Vector2d(0.0, 25.0);
    drawing.motion_frames.push_back({a, b, c, d, 0.5 * (c + d)});
  }
  for (int t = 0; t < kTasks; ++t) drawing.motion_task_frames.push_back(10 * t);
  return drawing;
}

TEST(LinkageSvg, MotionAnimatesEveryFrameContinuouslyAndLightsEachTask) {
  const int frames = 72;
  const LinkageDrawing drawing = MovingDrawing(frames);
  std::string why;
  ASSERT_TRUE(drawing.Validate(&why)) << why;
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderLinkageAnimationSvg(drawing).c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* root = doc.RootElement();
  const std::vector<const tinyxml2::XMLElement*> links = WithClass(root, "link");
  ASSERT_EQ(links.size(), drawing.links.size());
  // The crank's moving end: one value per frame and the first again, linearly interpolated.
  const tinyxml2::XMLElement* x2 = nullptr;
  for (const tinyxml2::XMLElement* a = links[1]->FirstChildElement("animate"); a != nullptr;
       a = a->NextSiblingElement("animate")) {
    if (std::string(a->Attribute("attributeName")) == "x2") x2 = a;
  }
  ASSERT_NE(x2, nullptr);
  EXPECT_STREQ(x2->Attribute("calcMode"), "linear");
  const std::vector<double> xs = Numbers(x2->Attribute("values"));
  ASSERT_EQ(xs.size(), static_cast<std::size_t>(frames + 1));
  for (int f = 0; f < frames; ++f) EXPECT_NEAR(xs[f], drawing.motion_frames[f][2].x(), 1e-3);
  EXPECT_EQ(xs.front(), xs.back());
  // One highlight per task, shown (opacity 1) exactly at the 5 frames around its own frame.
  const std::vector<const tinyxml2::XMLElement*> passed = WithClass(root, "task-passed");
  ASSERT_EQ(passed.size(), static_cast<std::size_t>(kTasks));
  for (int t = 0; t < kTasks; ++t) {
    const std::vector<double> on =
        Numbers(passed[t]->FirstChildElement("animate")->Attribute("values"));
    ASSERT_EQ(on.size(), static_cast<std::size_t>(frames));
    EXPECT_EQ(std::count(on.begin(), on.end(), 1.0), 5) << "task " << t;
    EXPECT_EQ(on[10 * t], 1.0);
  }
  LinkageDrawing bad = drawing;
  bad.motion_task_frames.back() = frames;
  EXPECT_FALSE(bad.Validate(&why));
  EXPECT_NE(why.find("motion_task_frames"), std::string::npos) << why;
}

TEST(LinkageSvg, OtherCircuitIsDashedAndLabelledAndNotesAreListed) {
  LinkageDrawing drawing = FourBarDrawing();
  drawing.other_curves.push_back({{20.0, 40.0}, {30.0, 45.0}, {40.0, 40.0}});
  drawing.other_curve_label = "other circuit (never reached)";
  drawing.notes = {"crank_rocker", "transmission 40-120 deg"};
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderLinkageSvg(drawing).c_str()), tinyxml2::XML_SUCCESS);
  const std::vector<const tinyxml2::XMLElement*> curves = WithClass(doc.RootElement(), "curve");
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0]->Attribute("stroke-dasharray"), nullptr);
  EXPECT_NE(curves[1]->Attribute("stroke-dasharray"), nullptr);
  const std::vector<const tinyxml2::XMLElement*> labels =
      WithClass(doc.RootElement(), "curve-label");
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_STREQ(labels[0]->GetText(), "other circuit (never reached)");
  const std::vector<const tinyxml2::XMLElement*> notes = WithClass(doc.RootElement(), "note");
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_STREQ(notes[1]->GetText(), "transmission 40-120 deg");
}

TEST(LinkageSvg, AHugeLinkageIsScaledToItsTasksAndClipped) {
  LinkageDrawing drawing = FourBarDrawing();
  // The rocker pivot B moved 100 times the tasks' extent away.
  for (auto& joints : drawing.joints_per_task) joints[1] = {5000.0, 18.0};
  const std::string svg = RenderLinkageSvg(drawing);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS);
  const std::vector<double> box = Numbers(doc.RootElement()->Attribute("viewBox"));
  ASSERT_EQ(box.size(), 4u);
  double task_extent = 0.0;
  for (const Eigen::Vector2d& p : drawing.task_points) {
    for (const Eigen::Vector2d& q : drawing.task_points) {
      task_extent = std::max(task_extent, (p - q).cwiseAbs().maxCoeff());
    }
    EXPECT_GT(p.x(), box[0]);
    EXPECT_LT(p.x(), box[0] + box[2]);
  }
  // The view is at most max_zoom_out task extents wide plus margins, far short of B.
  EXPECT_LT(box[2], 2.0 * drawing.max_zoom_out * task_extent);
  EXPECT_LT(box[0] + box[2], 5000.0);
  EXPECT_EQ(Named(doc.RootElement(), "clipPath").size(), 1u);
  // B is marked at the frame's edge (other joints may be too, the view being task-sized).
  bool marked_b = false;
  for (const tinyxml2::XMLElement* mark : WithClass(doc.RootElement(), "off-canvas")) {
    marked_b = marked_b || std::string(mark->FirstChildElement("text")->GetText()) == "B";
  }
  EXPECT_TRUE(marked_b);
  // Without the huge pivot nothing is clipped.
  EXPECT_EQ(RenderLinkageSvg(FourBarDrawing()).find("clipPath"), std::string::npos);
}

TEST(LinkageSvg, EscapesTheTitleAndJointNames) {
  LinkageDrawing drawing = FourBarDrawing();
  drawing.title = "run <&> \"one\"";
  drawing.joint_names[4] = "P<1>";
  for (const std::string& svg : {RenderLinkageSvg(drawing), RenderLinkageAnimationSvg(drawing)}) {
    EXPECT_EQ(svg.find("<&>"), std::string::npos);
    EXPECT_NE(svg.find("run &lt;&amp;&gt; &quot;one&quot;"), std::string::npos);
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
    const tinyxml2::XMLElement* title = doc.RootElement()->FirstChildElement("title");
    ASSERT_NE(title, nullptr);
    EXPECT_STREQ(title->GetText(), "run <&> \"one\"");
    bool found_label = false;
    for (const tinyxml2::XMLElement* e : WithClass(doc.RootElement(), "joint-label")) {
      found_label = found_label || std::string(e->GetText()) == "P<1>";
    }
    EXPECT_TRUE(found_label);
  }
}

TEST(LinkageSvg, DrawsTaskFramesAsArrows) {
  LinkageDrawing drawing = FourBarDrawing();
  drawing.task_points.clear();
  for (int t = 0; t < kTasks; ++t) {
    drawing.task_frames.push_back({drawing.joints_per_task[t][4], 0.2 * t});
  }
  ASSERT_TRUE(drawing.Validate(nullptr));
  const std::string svg = RenderLinkageSvg(drawing);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const std::vector<const tinyxml2::XMLElement*> frames =
      WithClass(doc.RootElement(), "task-frame");
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kTasks));
  // Two arrows (shaft + head) and a dot each.
  EXPECT_EQ(Named(frames[0], "line").size(), 2u);
  EXPECT_EQ(Named(frames[0], "polygon").size(), 2u);
}

TEST(LinkageSvg, ValidateNamesTheBadField) {
  std::string why;
  LinkageDrawing drawing = FourBarDrawing();
  drawing.links.push_back({2, 7});
  EXPECT_FALSE(drawing.Validate(&why));
  EXPECT_NE(why.find("links[4]"), std::string::npos) << why;

  drawing = FourBarDrawing();
  drawing.joints_per_task[2].pop_back();
  EXPECT_FALSE(drawing.Validate(&why));
  EXPECT_NE(why.find("joints_per_task[2]"), std::string::npos) << why;

  drawing = FourBarDrawing();
  drawing.task_points.pop_back();
  EXPECT_FALSE(drawing.Validate(&why));
  EXPECT_NE(why.find("task_points"), std::string::npos) << why;

  drawing = FourBarDrawing();
  drawing.ground_joints.push_back(-1);
  EXPECT_FALSE(drawing.Validate(&why));
  EXPECT_NE(why.find("ground_joints[2]"), std::string::npos) << why;
}

TEST(LinkageSvg, InvalidOrEmptyDrawingsStillGiveValidSvg) {
  LinkageDrawing bad = FourBarDrawing();
  bad.links.push_back({0, 42});
  bad.joints_per_task[1].resize(2);
  LinkageDrawing empty;
  for (const LinkageDrawing* drawing : {&bad, &empty}) {
    for (const std::string& svg :
         {RenderLinkageSvg(*drawing), RenderLinkageAnimationSvg(*drawing)}) {
      tinyxml2::XMLDocument doc;
      ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
      EXPECT_STREQ(doc.RootElement()->Name(), "svg");
      EXPECT_EQ(Numbers(doc.RootElement()->Attribute("viewBox")).size(), 4u);
    }
  }
}

}  // namespace
}  // namespace synth
