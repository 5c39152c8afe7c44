#include "src/io/linkage_svg.h"

#include "src/io/svg_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace synth {
namespace {

// Sizes as fractions of the drawing's scale S (the larger side of the box around the data).
constexpr double kFontSize = 0.03;
constexpr double kLinkWidth = 0.009;
constexpr double kJointRadius = 0.012;
constexpr double kMarkerRadius = 0.016;
constexpr double kFrameArrow = 0.08;
constexpr double kCurveWidth = 0.004;
constexpr double kDataPadding = 0.06;
// The plot frame is at least this wide and tall (fractions of S), so that a slender linkage
// still leaves room for the legend and the tick labels.
constexpr double kMinFrameWidth = 1.0;
constexpr double kMinFrameHeight = 0.6;
// Opacity of the configurations of tasks 2..N in the static picture.
constexpr double kFadedOpacity = 0.2;
// Pixel size of the larger side of the picture (width/height attributes).
constexpr double kPixels = 900.0;
// Text is laid out in units of S / kTextScale (see Canvas::Text).
constexpr double kTextScale = 1000.0;

constexpr std::array<const char*, 8> kLinkColors = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                                    "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
constexpr const char* kGroundColor = "#555555";
constexpr const char* kLegendLinkColor = "#444444";
constexpr const char* kMarkerColor = "#c2185b";
constexpr const char* kCurveColor = "#4a90c2";
constexpr const char* kOtherCurveColor = "#8a8a8a";
constexpr const char* kFrameXColor = "#d62728";
constexpr const char* kFrameYColor = "#2ca02c";

bool Finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// The "nice" step (1, 2 or 5 times a power of ten) nearest to range / target.
double TickStep(double range, int target) {
  if (!(range > 0.0)) range = 1.0;
  const double raw = range / target;
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / base;
  if (fraction < 1.5) return base;
  if (fraction < 3.5) return 2.0 * base;
  if (fraction < 7.5) return 5.0 * base;
  return 10.0 * base;
}

// Decimals that show multiples of `step` exactly (for steps 1, 2 or 5 times a power of ten).
int StepDecimals(double step) {
  return std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 12);
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) value = 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text(buffer);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

bool IsGroundLink(const std::vector<int>& link, const std::vector<int>& ground) {
  return std::all_of(link.begin(), link.end(), [&ground](int j) {
    return std::find(ground.begin(), ground.end(), j) != ground.end();
  });
}

// Legend rows: a sample of each kind of thing drawn and its name.
constexpr double kLegendFont = 0.8;    // font size, in units of the base font
constexpr double kLegendSample = 1.6;  // sample length, in units of the base font
// Width of text estimated at 0.55 em per character.
constexpr double kCharWidth = 0.55;

enum class LegendSample { kOpaqueBar, kFadedBar, kTaskPoint, kTaskFrame, kCurve, kOtherCurve };
struct LegendItem {
  LegendSample sample;
  std::string text;
};

std::vector<LegendItem> LegendItems(const LinkageDrawing& drawing, bool animated) {
  std::vector<LegendItem> items;
  const std::size_t tasks = drawing.joints_per_task.size();
  if (animated) {
    if (tasks > 0) items.push_back({LegendSample::kOpaqueBar, "linkage"});
  } else {
    if (tasks > 0) items.push_back({LegendSample::kOpaqueBar, "task 1"});
    if (tasks == 2) items.push_back({LegendSample::kFadedBar, "task 2"});
    if (tasks > 2) {
      items.push_back({LegendSample::kFadedBar, "tasks 2-" + std::to_string(tasks)});
    }
  }
  if (!drawing.task_points.empty()) items.push_back({LegendSample::kTaskPoint, "task points"});
  if (!drawing.task_frames.empty()) {
    items.push_back({LegendSample::kTaskFrame, "task frames (x red, y green)"});
  }
  if (!drawing.curves.empty()) {
    items.push_back(
        {LegendSample::kCurve, drawing.curve_label.empty() ? "curve" : drawing.curve_label});
  }
  if (!drawing.other_curves.empty()) {
    items.push_back({LegendSample::kOtherCurve, drawing.other_curve_label.empty()
                                                    ? "other circuit"
                                                    : drawing.other_curve_label});
  }
  return items;
}

double LegendItemWidth(const LegendItem& item, double font) {
  return (kLegendSample + 0.3 + kCharWidth * kLegendFont * static_cast<double>(item.text.size()) +
          1.2) *
         font;
}

double LegendWidth(const LinkageDrawing& drawing, bool animated, double font) {
  double width = 0.0;
  for (const LegendItem& item : LegendItems(drawing, animated)) {
    width += LegendItemWidth(item, font);
  }
  return width;
}

// Geometry and formatting shared by the static and the animated picture.
class Canvas {
 public:
  explicit Canvas(const LinkageDrawing& drawing) : drawing_(drawing) { Fit(drawing); }
  // Draws `drawing` in the view fitted to `fit_to` (the animation's frames in the view of the
  // whole drawing).
  Canvas(const LinkageDrawing& drawing, const LinkageDrawing& fit_to) : drawing_(drawing) {
    Fit(fit_to);
  }

  double S() const { return scale_; }
  double Font() const { return kFontSize * scale_; }
  // A coordinate in user units (world y negated).
  std::string X(double x) const { return Fixed(x, decimals_); }
  std::string Y(double y) const { return Fixed(-y, decimals_); }
  std::string Len(double length) const { return Fixed(length, decimals_ + 1); }
  std::string Point(const Eigen::Vector2d& p) const { return X(p.x()) + "," + Y(p.y()); }

  // Text coordinates: text is laid out in a frame scaled by kTextScale / S (its element carries
  // transform="scale(S / kTextScale)"), so that font sizes are tens of units. Some renderers
  // hint glyphs at the nominal font size and garble fonts a fraction of a unit high.
  std::string TextX(double x) const { return Fixed(x * kTextScale / scale_, 2); }
  std::string TextY(double y) const { return Fixed(-y * kTextScale / scale_, 2); }

  // A <text> element at world point (x, y), `size` high (user units). `attributes` and
  // `children` (such as <animate> elements) are inserted as given; `content` is escaped.
  std::string Text(double x, double y, double size, const std::string& attributes,
                   const std::string& content, const std::string& children = "",
                   const std::string& rotate = "") const {
    return "<text transform=\"scale(" + Fixed(scale_ / kTextScale, decimals_ + 3) + ")" + rotate +
           "\" x=\"" + TextX(x) + "\" y=\"" + TextY(y) + "\" font-size=\"" +
           Fixed(size * kTextScale / scale_, 2) + "\"" + (attributes.empty() ? "" : " ") +
           attributes + ">" + EscapeXml(content) + children + "</text>\n";
  }

  // Joint j of task t, or nullptr when it is not there.
  const Eigen::Vector2d* Joint(std::size_t t, int j) const {
    if (t >= drawing_.joints_per_task.size() || j < 0) return nullptr;
    const std::vector<Eigen::Vector2d>& joints = drawing_.joints_per_task[t];
    if (static_cast<std::size_t>(j) >= joints.size() || !Finite(joints[j])) return nullptr;
    return &joints[j];
  }
  bool LinkDrawable(std::size_t t, const std::vector<int>& link) const {
    if (link.size() < 2) return false;
    return std::all_of(link.begin(), link.end(),
                       [this, t](int j) { return Joint(t, j) != nullptr; });
  }

  std::string Header() const {
    const double width = view_max_.x() - view_min_.x();
    const double height = view_max_.y() - view_min_.y();
    const double pixels_per_unit = kPixels / std::max(width, height);
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
           Fixed(width * pixels_per_unit, 1) + "\" height=\"" + Fixed(height * pixels_per_unit, 1) +
           "\" viewBox=\"" + X(view_min_.x()) + " " + Fixed(view_min_.y(), decimals_) + " " +
           Len(width) + " " + Len(height) + "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
    out += "<title>" + EscapeXml(drawing_.title) + "</title>\n";
    out += "<rect class=\"background\" x=\"" + X(view_min_.x()) + "\" y=\"" +
           Fixed(view_min_.y(), decimals_) + "\" width=\"" + Len(width) + "\" height=\"" +
           Len(height) + "\" fill=\"#ffffff\"/>\n";
    if (!drawing_.title.empty()) {
      out += Text(
          (view_min_.x() + view_max_.x()) / 2, -(view_min_.y() + 1.5 * Font()), 1.2 * Font(),
          "class=\"figure-title\" text-anchor=\"middle\" font-weight=\"bold\"", drawing_.title);
    }
    return out;
  }

  // Frame, grid, ticks and axis labels in world coordinates.
  std::string Axes() const {
    const double font = Font();
    const double step = TickSpacing();
    const int tick_decimals = StepDecimals(step);
    std::string out = "<g class=\"axes\">\n";
    out += "<rect x=\"" + X(frame_min_.x()) + "\" y=\"" + Y(frame_max_.y()) + "\" width=\"" +
           Len(frame_max_.x() - frame_min_.x()) + "\" height=\"" +
           Len(frame_max_.y() - frame_min_.y()) + "\" fill=\"none\" stroke=\"#000000\"" +
           " stroke-width=\"" + Len(0.0025 * scale_) + "\"/>\n";
    std::string grid;
    std::string labels;
    const double tick = 0.4 * font;
    for (double v = std::ceil(frame_min_.x() / step) * step; v <= frame_max_.x() + 1e-9 * step;
         v += step) {
      grid += "<line x1=\"" + X(v) + "\" y1=\"" + Y(frame_min_.y()) + "\" x2=\"" + X(v) +
              "\" y2=\"" + Y(frame_max_.y()) + "\"/>\n";
      labels += "<line x1=\"" + X(v) + "\" y1=\"" + Y(frame_min_.y()) + "\" x2=\"" + X(v) +
                "\" y2=\"" + Y(frame_min_.y() - tick) + "\" stroke=\"#000000\" stroke-width=\"" +
                Len(0.0025 * scale_) + "\"/>\n";
      labels += Text(v, frame_min_.y() - tick - 0.9 * font, 0.8 * font, "text-anchor=\"middle\"",
                     Fixed(v, tick_decimals));
    }
    for (double v = std::ceil(frame_min_.y() / step) * step; v <= frame_max_.y() + 1e-9 * step;
         v += step) {
      grid += "<line x1=\"" + X(frame_min_.x()) + "\" y1=\"" + Y(v) + "\" x2=\"" +
              X(frame_max_.x()) + "\" y2=\"" + Y(v) + "\"/>\n";
      labels += "<line x1=\"" + X(frame_min_.x() - tick) + "\" y1=\"" + Y(v) + "\" x2=\"" +
                X(frame_min_.x()) + "\" y2=\"" + Y(v) + "\" stroke=\"#000000\" stroke-width=\"" +
                Len(0.0025 * scale_) + "\"/>\n";
      labels += Text(frame_min_.x() - tick - 0.3 * font, v - 0.3 * font, 0.8 * font,
                     "text-anchor=\"end\"", Fixed(v, tick_decimals));
    }
    out += "<g class=\"grid\" stroke=\"#e6e6e6\" stroke-width=\"" + Len(0.002 * scale_) + "\">\n" +
           grid + "</g>\n";
    out += "<g class=\"ticks\" fill=\"#000000\">\n" + labels + "</g>\n";
    const std::string suffix = drawing_.units.empty() ? "" : " [" + drawing_.units + "]";
    const double mid_x = (frame_min_.x() + frame_max_.x()) / 2;
    const double mid_y = (frame_min_.y() + frame_max_.y()) / 2;
    out += Text(mid_x, frame_min_.y() - tick - 2.2 * font, 0.9 * font,
                "class=\"axis-label\" text-anchor=\"middle\"", "x" + suffix);
    const double label_x = frame_min_.x() - tick - y_label_width_ - 1.0 * font;
    out += Text(label_x, mid_y, 0.9 * font, "class=\"axis-label\" text-anchor=\"middle\"",
                "y" + suffix, "", " rotate(-90 " + TextX(label_x) + " " + TextY(mid_y) + ")");
    out += "</g>\n";
    return out;
  }

  // One tick spacing for both axes (square grid cells): about six ticks along the longer side
  // of the frame, and at least about three along the shorter one.
  double TickSpacing() const {
    const Eigen::Vector2d size = frame_max_ - frame_min_;
    return std::min(TickStep(size.maxCoeff(), 6), TickStep(size.minCoeff(), 3));
  }

  // Corners of the plot frame (world coordinates).
  const Eigen::Vector2d& FrameMin() const { return frame_min_; }
  const Eigen::Vector2d& FrameMax() const { return frame_max_; }

  // Baseline (world y) and left end (world x) of the legend row under the x axis label.
  Eigen::Vector2d LegendOrigin() const {
    return {frame_min_.x(), frame_min_.y() - 0.4 * Font() - 4.0 * Font()};
  }

  // Whether the view was fitted to the tasks and cuts parts of the linkage off.
  bool Clipped() const { return clipped_; }
  bool Inside(const Eigen::Vector2d& p) const {
    return p.x() >= frame_min_.x() && p.x() <= frame_max_.x() && p.y() >= frame_min_.y() &&
           p.y() <= frame_max_.y();
  }
  std::string ClipId() const { return drawing_.id + "-clip"; }

 private:
  // The box of everything drawn, cut down to the tasks' neighbourhood when it is much larger
  // (LinkageDrawing::max_zoom_out).
  void DataBox(const LinkageDrawing& fit, Eigen::Vector2d* low, Eigen::Vector2d* high) {
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::Vector2d task_low = Eigen::Vector2d::Constant(inf), task_high = -task_low;
    auto add = [](const Eigen::Vector2d& p, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
      if (!Finite(p)) return;
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
    };
    for (const Eigen::Vector2d& p : fit.task_points) add(p, &task_low, &task_high);
    for (const TaskFrame& frame : fit.task_frames) add(frame.position, &task_low, &task_high);
    *low = task_low;
    *high = task_high;
    for (const auto* list :
         {&fit.joints_per_task, &fit.curves, &fit.other_curves, &fit.motion_frames}) {
      for (const auto& points : *list) {
        for (const Eigen::Vector2d& p : points) add(p, low, high);
      }
    }
    const double task_extent =
        task_low.x() <= task_high.x() ? (task_high - task_low).maxCoeff() : 0;
    const double extent = low->x() <= high->x() ? (*high - *low).maxCoeff() : 0.0;
    const double zoom = fit.max_zoom_out;
    if (!(zoom >= 1.0) || !(task_extent > 0.0) || !(extent > zoom * task_extent)) return;
    // Keep a window `zoom` task extents wide, reaching from the tasks towards the linkage.
    const Eigen::Vector2d room = Eigen::Vector2d::Constant((zoom - 1.0) * task_extent);
    const Eigen::Vector2d center = 0.5 * (task_low + task_high);
    const Eigen::Vector2d data_center = 0.5 * (*low + *high);
    for (int axis = 0; axis < 2; ++axis) {
      const double toward = data_center[axis] >= center[axis] ? 0.75 : 0.25;
      (*low)[axis] = std::max((*low)[axis], task_low[axis] - (1.0 - toward) * room[axis]);
      (*high)[axis] = std::min((*high)[axis], task_high[axis] + toward * room[axis]);
    }
    clipped_ = true;
  }

  void Fit(const LinkageDrawing& fit) {
    Eigen::Vector2d low, high;
    DataBox(fit, &low, &high);
    auto add = [&low, &high](const Eigen::Vector2d& p) {
      if (!Finite(p)) return;
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    };
    if (!(low.x() <= high.x())) {  // nothing to draw
      low = Eigen::Vector2d(-0.5, -0.5);
      high = Eigen::Vector2d(0.5, 0.5);
    }
    scale_ = (high - low).maxCoeff();
    if (!(scale_ > 1e-12 * (1.0 + low.cwiseAbs().maxCoeff()))) {
      scale_ = std::max(1.0, 0.1 * low.cwiseAbs().maxCoeff());
    }
    // Frame arrows reach out from their positions.
    for (const TaskFrame& frame : fit.task_frames) {
      if (!Finite(frame.position) || !std::isfinite(frame.angle)) continue;
      const double length = kFrameArrow * scale_;
      add(frame.position + length * Eigen::Vector2d(std::cos(frame.angle), std::sin(frame.angle)));
      add(frame.position + length * Eigen::Vector2d(-std::sin(frame.angle), std::cos(frame.angle)));
    }
    decimals_ = std::clamp(4 - static_cast<int>(std::floor(std::log10(scale_))), 0, 12);

    const double pad = kDataPadding * scale_;
    frame_min_ = low - Eigen::Vector2d::Constant(pad);
    frame_max_ = high + Eigen::Vector2d::Constant(pad);
    const Eigen::Vector2d min_size(kMinFrameWidth * scale_, kMinFrameHeight * scale_);
    const Eigen::Vector2d grow = (min_size - (frame_max_ - frame_min_)).cwiseMax(0.0) / 2;
    frame_min_ -= grow;
    frame_max_ += grow;

    // Widest y tick label, estimated at 0.55 em per character.
    const double font = Font();
    const double step = TickSpacing();
    std::size_t chars = 1;
    for (double v = std::ceil(frame_min_.y() / step) * step; v <= frame_max_.y() + 1e-9 * step;
         v += step) {
      chars = std::max(chars, Fixed(v, StepDecimals(step)).size());
    }
    y_label_width_ = kCharWidth * 0.8 * font * static_cast<double>(chars);

    const double top = (fit.title.empty() ? 1.0 : 2.6) * font;
    const double left = 0.4 * font + y_label_width_ + 2.0 * font;
    const double bottom = (5.4 + 1.1 * static_cast<double>(fit.notes.size())) * font;
    const double legend = std::max(LegendWidth(fit, false, font), LegendWidth(fit, true, font));
    const double right = std::max(1.0 * font, legend - (frame_max_.x() - frame_min_.x()));
    // View box in user units: x as in the world, y negated.
    view_min_ = Eigen::Vector2d(frame_min_.x() - left, -frame_max_.y() - top);
    view_max_ = Eigen::Vector2d(frame_max_.x() + right, -frame_min_.y() + bottom);
  }

  const LinkageDrawing& drawing_;
  double scale_ = 1.0;
  bool clipped_ = false;
  int decimals_ = 2;
  double y_label_width_ = 0.0;
  Eigen::Vector2d frame_min_, frame_max_;  // world coordinates
  Eigen::Vector2d view_min_, view_max_;    // user coordinates
};

std::string LinkColor(std::size_t index) { return kLinkColors[index % kLinkColors.size()]; }

// Where the label of joint j goes at task t: away from the middle of the linkage.
Eigen::Vector2d LabelPosition(const Canvas& canvas, const LinkageDrawing& drawing, std::size_t t,
                              int j) {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  int count = 0;
  for (int k = 0; k < static_cast<int>(drawing.joint_names.size()); ++k) {
    if (const Eigen::Vector2d* p = canvas.Joint(t, k)) {
      center += *p;
      ++count;
    }
  }
  if (count > 0) center /= count;
  const Eigen::Vector2d& joint = *canvas.Joint(t, j);
  Eigen::Vector2d away = joint - center;
  away = away.norm() > 1e-9 * canvas.S() ? Eigen::Vector2d(away.normalized())
                                         : Eigen::Vector2d(0.6, 0.8);
  // The ground symbol hangs below a ground joint: keep its label above.
  const bool ground = std::find(drawing.ground_joints.begin(), drawing.ground_joints.end(), j) !=
                      drawing.ground_joints.end();
  if (ground && away.y() < 0.5) away = Eigen::Vector2d(away.x() < 0 ? -0.8 : 0.8, 0.6);
  // Text is placed by its baseline: lower it by a third of the font to center it.
  return joint + (kJointRadius * canvas.S() + 0.75 * canvas.Font()) * away -
         Eigen::Vector2d(0.0, 0.35 * canvas.Font());
}

// Attributes of link `index`; plates of faded configurations get a lighter fill, so that
// many overlapping plates do not darken the picture.
std::string LinkAttributes(const Canvas& canvas, const LinkageDrawing& drawing, std::size_t index,
                           bool faded) {
  const std::vector<int>& link = drawing.links[index];
  const std::string width = canvas.Len(kLinkWidth * canvas.S());
  if (IsGroundLink(link, drawing.ground_joints)) {
    return "class=\"link ground\" fill=\"none\" stroke=\"" + std::string(kGroundColor) +
           "\" stroke-width=\"" + canvas.Len(0.5 * kLinkWidth * canvas.S()) +
           "\" stroke-dasharray=\"" + canvas.Len(0.02 * canvas.S()) + "," +
           canvas.Len(0.012 * canvas.S()) + "\"";
  }
  const std::string color = LinkColor(index);
  if (link.size() == 2) {
    return "class=\"link\" stroke=\"" + color + "\" stroke-width=\"" + width +
           "\" stroke-linecap=\"round\"";
  }
  return "class=\"link\" fill=\"" + color + "\" fill-opacity=\"" +
         std::string(faded ? "0.12" : "0.3") + "\" stroke=\"" + color + "\" stroke-width=\"" +
         width + "\" stroke-linejoin=\"round\"";
}

std::string PolygonPoints(const Canvas& canvas, std::size_t t, const std::vector<int>& link) {
  std::string points;
  for (int j : link) {
    if (!points.empty()) points += " ";
    points += canvas.Point(*canvas.Joint(t, j));
  }
  return points;
}

// One link at task t: a <line> for two joints (and for a ground link), a <polygon> otherwise.
std::string StaticLink(const Canvas& canvas, const LinkageDrawing& drawing, std::size_t t,
                       std::size_t index, bool faded) {
  const std::vector<int>& link = drawing.links[index];
  const std::string attributes = LinkAttributes(canvas, drawing, index, faded);
  if (link.size() == 2) {
    const Eigen::Vector2d& a = *canvas.Joint(t, link[0]);
    const Eigen::Vector2d& b = *canvas.Joint(t, link[1]);
    return "<line x1=\"" + canvas.X(a.x()) + "\" y1=\"" + canvas.Y(a.y()) + "\" x2=\"" +
           canvas.X(b.x()) + "\" y2=\"" + canvas.Y(b.y()) + "\" " + attributes + "/>\n";
  }
  return "<polygon points=\"" + PolygonPoints(canvas, t, link) + "\" " + attributes + "/>\n";
}

std::string JointCircle(const Canvas& canvas, const Eigen::Vector2d& p) {
  return "<circle class=\"joint\" cx=\"" + canvas.X(p.x()) + "\" cy=\"" + canvas.Y(p.y()) +
         "\" r=\"" + canvas.Len(kJointRadius * canvas.S()) +
         "\" fill=\"#ffffff\" stroke=\"#000000\"" + " stroke-width=\"" +
         canvas.Len(0.004 * canvas.S()) + "\"/>\n";
}

// The ground symbol under joint p: a triangle standing on a hatched base.
std::string GroundSymbol(const Canvas& canvas, const Eigen::Vector2d& p) {
  const double r = kJointRadius * canvas.S();
  const double half = 2.0 * r;
  const double base_y = p.y() - 3.0 * r;
  const std::string stroke =
      "stroke=\"#000000\" stroke-width=\"" + canvas.Len(0.004 * canvas.S()) + "\"";
  std::string out = "<g class=\"ground-symbol\">\n";
  out += "<polygon points=\"" + canvas.Point(p) + " " + canvas.Point({p.x() - 1.3 * r, base_y}) +
         " " + canvas.Point({p.x() + 1.3 * r, base_y}) + "\" fill=\"#dddddd\" " + stroke + "/>\n";
  out += "<line x1=\"" + canvas.X(p.x() - half) + "\" y1=\"" + canvas.Y(base_y) + "\" x2=\"" +
         canvas.X(p.x() + half) + "\" y2=\"" + canvas.Y(base_y) + "\" " + stroke + "/>\n";
  const int hatches = 5;
  for (int k = 0; k < hatches; ++k) {
    const double x = p.x() - half + (k + 0.5) * (2 * half) / hatches;
    out += "<line x1=\"" + canvas.X(x) + "\" y1=\"" + canvas.Y(base_y) + "\" x2=\"" +
           canvas.X(x - 0.8 * r) + "\" y2=\"" + canvas.Y(base_y - 0.8 * r) + "\" " + stroke +
           "/>\n";
  }
  out += "</g>\n";
  return out;
}

std::string PolylinePoints(const Canvas& canvas, const std::vector<Eigen::Vector2d>& curve) {
  std::string points;
  for (const Eigen::Vector2d& p : curve) {
    if (!Finite(p)) continue;
    if (!points.empty()) points += " ";
    points += canvas.Point(p);
  }
  return points;
}

// The curves, then the other circuit's dashed, each of those labelled at its rightmost point
// inside the view.
std::string Curves(const Canvas& canvas, const LinkageDrawing& drawing) {
  std::string out;
  const std::string width = canvas.Len(kCurveWidth * canvas.S());
  for (const auto& curve : drawing.curves) {
    const std::string points = PolylinePoints(canvas, curve);
    if (points.empty()) continue;
    out += "<polyline class=\"curve\" points=\"" + points + "\" fill=\"none\" stroke=\"" +
           kCurveColor + "\" stroke-width=\"" + width + "\" stroke-linejoin=\"round\"/>\n";
  }
  const std::string dash = canvas.Len(0.02 * canvas.S()) + "," + canvas.Len(0.012 * canvas.S());
  for (const auto& curve : drawing.other_curves) {
    const std::string points = PolylinePoints(canvas, curve);
    if (points.empty()) continue;
    out += "<polyline class=\"curve other-circuit\" points=\"" + points +
           "\" fill=\"none\" stroke=\"" + kOtherCurveColor + "\" stroke-width=\"" + width +
           "\" stroke-dasharray=\"" + dash + "\" stroke-linejoin=\"round\"/>\n";
    const Eigen::Vector2d* right = nullptr;
    for (const Eigen::Vector2d& p : curve) {
      if (Finite(p) && canvas.Inside(p) && (right == nullptr || p.x() > right->x())) right = &p;
    }
    if (right != nullptr) {
      out += canvas.Text(right->x() + 0.3 * canvas.Font(), right->y(), 0.7 * canvas.Font(),
                         "class=\"curve-label\" fill=\"" + std::string(kOtherCurveColor) + "\"",
                         drawing.other_curve_label);
    }
  }
  return out;
}

// Arrows at the frame's edge towards the joints of task 1 that lie outside a clipped view.
std::string OffCanvasMarks(const Canvas& canvas, const LinkageDrawing& drawing) {
  if (!canvas.Clipped()) return "";
  std::string out;
  const Eigen::Vector2d lo = canvas.FrameMin(), hi = canvas.FrameMax();
  const Eigen::Vector2d center = 0.5 * (lo + hi);
  const double size = 0.6 * canvas.Font();
  for (int j = 0; j < static_cast<int>(drawing.joint_names.size()); ++j) {
    const Eigen::Vector2d* p = canvas.Joint(0, j);
    if (p == nullptr || canvas.Inside(*p)) continue;
    const Eigen::Vector2d direction = (*p - center).normalized();
    // Where the ray from the center towards the joint leaves the frame, pulled in a little.
    double reach = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 2; ++axis) {
      if (std::abs(direction[axis]) > 1e-12) {
        const double edge = direction[axis] > 0 ? hi[axis] : lo[axis];
        reach = std::min(reach, (edge - center[axis]) / direction[axis]);
      }
    }
    const Eigen::Vector2d tip = center + (reach - 0.3 * size) * direction;
    const Eigen::Vector2d normal(-direction.y(), direction.x());
    const Eigen::Vector2d back = tip - 1.6 * size * direction;
    out += "<g class=\"off-canvas\">\n<polygon points=\"" + canvas.Point(tip) + " " +
           canvas.Point(back + 0.6 * size * normal) + " " +
           canvas.Point(back - 0.6 * size * normal) + "\" fill=\"#444444\"/>\n";
    const Eigen::Vector2d at = back - 1.2 * size * direction - Eigen::Vector2d(0, 0.3 * size);
    out += canvas.Text(at.x(), at.y(), 0.7 * canvas.Font(),
                       "text-anchor=\"middle\" fill=\"#444444\"", drawing.joint_names[j]) +
           "</g>\n";
  }
  return out;
}

// Opens the group clipped to the plot frame (an empty string when nothing is clipped).
std::string BeginClip(const Canvas& canvas) {
  if (!canvas.Clipped()) return "";
  const Eigen::Vector2d lo = canvas.FrameMin(), hi = canvas.FrameMax();
  return "<clipPath id=\"" + EscapeXml(canvas.ClipId()) + "\"><rect x=\"" + canvas.X(lo.x()) +
         "\" y=\"" + canvas.Y(hi.y()) + "\" width=\"" + canvas.Len(hi.x() - lo.x()) +
         "\" height=\"" + canvas.Len(hi.y() - lo.y()) + "\"/></clipPath>\n<g clip-path=\"url(#" +
         EscapeXml(canvas.ClipId()) + ")\">\n";
}
std::string EndClip(const Canvas& canvas) { return canvas.Clipped() ? "</g>\n" : ""; }

std::string Arrow(const Canvas& canvas, const Eigen::Vector2d& from, double angle,
                  const char* color) {
  const double length = kFrameArrow * canvas.S();
  const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d normal(-direction.y(), direction.x());
  const Eigen::Vector2d tip = from + length * direction;
  const Eigen::Vector2d back = tip - 0.3 * length * direction;
  const Eigen::Vector2d shaft_end = tip - 0.2 * length * direction;
  std::string out = "<line x1=\"" + canvas.X(from.x()) + "\" y1=\"" + canvas.Y(from.y()) +
                    "\" x2=\"" + canvas.X(shaft_end.x()) + "\" y2=\"" + canvas.Y(shaft_end.y()) +
                    "\" stroke=\"" + color + "\" stroke-width=\"" + canvas.Len(0.005 * canvas.S()) +
                    "\"/>\n";
  out += "<polygon points=\"" + canvas.Point(tip) + " " +
         canvas.Point(back + 0.12 * length * normal) + " " +
         canvas.Point(back - 0.12 * length * normal) + "\" fill=\"" + color + "\"/>\n";
  return out;
}

// Task markers, numbered from 1: circles at task points, x/y arrows at task frames.
std::string Markers(const Canvas& canvas, const LinkageDrawing& drawing) {
  std::string out = "<g class=\"task-markers\">\n";
  const double r = kMarkerRadius * canvas.S();
  auto label = [&](const Eigen::Vector2d& p, std::size_t t) {
    return canvas.Text(p.x() + 1.1 * r, p.y() + 1.1 * r, 0.75 * canvas.Font(),
                       "class=\"task-label\" fill=\"" + std::string(kMarkerColor) + "\"",
                       std::to_string(t + 1));
  };
  for (std::size_t t = 0; t < drawing.task_points.size(); ++t) {
    const Eigen::Vector2d& p = drawing.task_points[t];
    if (!Finite(p)) continue;
    out += "<g class=\"task-point\">\n";
    out += "<circle cx=\"" + canvas.X(p.x()) + "\" cy=\"" + canvas.Y(p.y()) + "\" r=\"" +
           canvas.Len(r) + "\" fill=\"none\" stroke=\"" + kMarkerColor + "\" stroke-width=\"" +
           canvas.Len(0.004 * canvas.S()) + "\"/>\n";
    out += "<line x1=\"" + canvas.X(p.x() - 0.6 * r) + "\" y1=\"" + canvas.Y(p.y()) + "\" x2=\"" +
           canvas.X(p.x() + 0.6 * r) + "\" y2=\"" + canvas.Y(p.y()) + "\" stroke=\"" +
           kMarkerColor + "\" stroke-width=\"" + canvas.Len(0.003 * canvas.S()) + "\"/>\n";
    out += "<line x1=\"" + canvas.X(p.x()) + "\" y1=\"" + canvas.Y(p.y() - 0.6 * r) + "\" x2=\"" +
           canvas.X(p.x()) + "\" y2=\"" + canvas.Y(p.y() + 0.6 * r) + "\" stroke=\"" +
           kMarkerColor + "\" stroke-width=\"" + canvas.Len(0.003 * canvas.S()) + "\"/>\n";
    out += label(p, t);
    out += "</g>\n";
  }
  for (std::size_t t = 0; t < drawing.task_frames.size(); ++t) {
    const TaskFrame& frame = drawing.task_frames[t];
    if (!Finite(frame.position) || !std::isfinite(frame.angle)) continue;
    out += "<g class=\"task-frame\">\n";
    out += Arrow(canvas, frame.position, frame.angle, kFrameXColor);
    out += Arrow(canvas, frame.position, frame.angle + std::numbers::pi / 2, kFrameYColor);
    out += "<circle cx=\"" + canvas.X(frame.position.x()) + "\" cy=\"" +
           canvas.Y(frame.position.y()) + "\" r=\"" + canvas.Len(0.4 * r) + "\" fill=\"" +
           kMarkerColor + "\"/>\n";
    if (drawing.task_points.size() <= t) {
      // Opposite the arrows, so that the number stays clear of them and of the joint labels.
      const double away = frame.angle + 1.25 * std::numbers::pi;
      const Eigen::Vector2d at =
          frame.position + 2.0 * r * Eigen::Vector2d(std::cos(away), std::sin(away));
      out += canvas.Text(
          at.x(), at.y() - 0.3 * canvas.Font(), 0.75 * canvas.Font(),
          "class=\"task-label\" text-anchor=\"middle\" fill=\"" + std::string(kMarkerColor) + "\"",
          std::to_string(t + 1));
    }
    out += "</g>\n";
  }
  out += "</g>\n";
  return out;
}

// Ground symbols at the ground joints of the first task.
std::string GroundSymbols(const Canvas& canvas, const LinkageDrawing& drawing) {
  std::string out;
  for (int j : drawing.ground_joints) {
    if (const Eigen::Vector2d* p = canvas.Joint(0, j)) out += GroundSymbol(canvas, *p);
  }
  return out;
}

std::string JointLabel(const Canvas& canvas, const LinkageDrawing& drawing, std::size_t t, int j,
                       const std::string& animation) {
  const Eigen::Vector2d at = LabelPosition(canvas, drawing, t, j);
  return canvas.Text(at.x(), at.y(), 0.85 * canvas.Font(),
                     "class=\"joint-label\" text-anchor=\"middle\" font-weight=\"bold\" "
                     "fill=\"#222222\"",
                     drawing.joint_names[j], animation);
}

// A legend row: a sample of each kind of thing drawn, then its name.
std::string Legend(const Canvas& canvas, const LinkageDrawing& drawing, bool animated) {
  const double font = canvas.Font();
  const Eigen::Vector2d origin = canvas.LegendOrigin();
  const double y = origin.y() + 0.3 * kLegendFont * font;  // the middle of a lower-case letter
  double x = origin.x();
  const std::string r = canvas.Len(kMarkerRadius * canvas.S());
  const std::string thin = canvas.Len(0.004 * canvas.S());
  auto line = [&](const std::string& color, double width, double opacity) {
    return "<line x1=\"" + canvas.X(x) + "\" y1=\"" + canvas.Y(y) + "\" x2=\"" +
           canvas.X(x + kLegendSample * font) + "\" y2=\"" + canvas.Y(y) + "\" stroke=\"" + color +
           "\" stroke-width=\"" + canvas.Len(width * canvas.S()) + "\" opacity=\"" +
           Fixed(opacity, 2) + "\"/>\n";
  };
  std::string out = "<g class=\"legend\">\n";
  for (const LegendItem& item : LegendItems(drawing, animated)) {
    switch (item.sample) {
      case LegendSample::kOpaqueBar:
        out += line(kLegendLinkColor, kLinkWidth, 1.0);
        break;
      case LegendSample::kFadedBar:
        out += line(kLegendLinkColor, kLinkWidth, kFadedOpacity);
        break;
      case LegendSample::kTaskPoint:
        out += "<circle cx=\"" + canvas.X(x + kLegendSample * font / 2) + "\" cy=\"" + canvas.Y(y) +
               "\" r=\"" + r + "\" fill=\"none\" stroke=\"" + kMarkerColor + "\" stroke-width=\"" +
               thin + "\"/>\n";
        break;
      case LegendSample::kTaskFrame:
        out += line(kFrameXColor, 0.005, 1.0);
        break;
      case LegendSample::kCurve:
        out += line(kCurveColor, kCurveWidth, 1.0);
        break;
      case LegendSample::kOtherCurve:
        out += line(kOtherCurveColor, kCurveWidth, 1.0);
        out.insert(out.size() - 3, " stroke-dasharray=\"" + canvas.Len(0.6 * font) + "," +
                                       canvas.Len(0.35 * font) + "\"");
        break;
    }
    out += canvas.Text(x + (kLegendSample + 0.3) * font, origin.y(), kLegendFont * font, "",
                       item.text);
    x += LegendItemWidth(item, font);
  }
  for (std::size_t k = 0; k < drawing.notes.size(); ++k) {
    out += canvas.Text(origin.x(), origin.y() - 1.1 * font * static_cast<double>(k + 1),
                       kLegendFont * font, "class=\"note\" fill=\"#333333\"", drawing.notes[k]);
  }
  out += "</g>\n";
  return out;
}

// The links, joints and labels of task t.
std::string Configuration(const Canvas& canvas, const LinkageDrawing& drawing, std::size_t t,
                          bool labels) {
  std::string out;
  for (std::size_t i = 0; i < drawing.links.size(); ++i) {
    if (canvas.LinkDrawable(t, drawing.links[i])) out += StaticLink(canvas, drawing, t, i, !labels);
  }
  for (int j = 0; j < static_cast<int>(drawing.joint_names.size()); ++j) {
    if (const Eigen::Vector2d* p = canvas.Joint(t, j)) out += JointCircle(canvas, *p);
  }
  if (labels) {
    for (int j = 0; j < static_cast<int>(drawing.joint_names.size()); ++j) {
      if (canvas.Joint(t, j) != nullptr) out += JointLabel(canvas, drawing, t, j, "");
    }
  }
  return out;
}

// Values of one animated attribute: value(t) for each task, joined by ';'.
template <typename ValueOf>
std::string Animate(const char* attribute, std::size_t tasks, const std::string& duration,
                    ValueOf value_of, const char* calc_mode = "discrete") {
  std::string values;
  for (std::size_t t = 0; t < tasks; ++t) {
    if (t > 0) values += ";";
    values += value_of(t);
  }
  return "<animate attributeName=\"" + std::string(attribute) + "\" values=\"" + values +
         "\" dur=\"" + duration + "\" calcMode=\"" + calc_mode + "\" repeatCount=\"indefinite\"/>";
}

// The first task drawn, with <animate> children stepping through the tasks. Only links and
// joints that exist at every task move; the others are left out.
std::string AnimatedConfiguration(const Canvas& canvas, const LinkageDrawing& drawing,
                                  const std::string& duration, const char* calc_mode = "discrete") {
  const std::size_t tasks = drawing.joints_per_task.size();
  auto everywhere = [&](const std::vector<int>& link) {
    for (std::size_t t = 0; t < tasks; ++t) {
      if (!canvas.LinkDrawable(t, link)) return false;
    }
    return true;
  };
  std::string out = "<g class=\"task-pose animated\">\n";
  for (std::size_t i = 0; i < drawing.links.size(); ++i) {
    const std::vector<int>& link = drawing.links[i];
    if (!everywhere(link)) continue;
    if (link.size() == 2) {
      std::string element = StaticLink(canvas, drawing, 0, i, false);
      element.resize(element.size() - 3);  // drop "/>\n"
      element += ">\n";
      const std::array<const char*, 4> attributes = {"x1", "y1", "x2", "y2"};
      for (std::size_t a = 0; a < attributes.size(); ++a) {
        const int j = link[a / 2];
        const bool is_x = a % 2 == 0;
        element += Animate(
                       attributes[a], tasks, duration,
                       [&](std::size_t t) {
                         const Eigen::Vector2d& p = *canvas.Joint(t, j);
                         return is_x ? canvas.X(p.x()) : canvas.Y(p.y());
                       },
                       calc_mode) +
                   "\n";
      }
      out += element + "</line>\n";
    } else {
      out += "<polygon points=\"" + PolygonPoints(canvas, 0, link) + "\" " +
             LinkAttributes(canvas, drawing, i, false) + ">\n" +
             Animate(
                 "points", tasks, duration,
                 [&](std::size_t t) { return PolygonPoints(canvas, t, link); }, calc_mode) +
             "\n</polygon>\n";
    }
  }
  const int joints = static_cast<int>(drawing.joint_names.size());
  std::vector<int> moving;
  for (int j = 0; j < joints; ++j) {
    bool present = true;
    for (std::size_t t = 0; t < tasks; ++t) present = present && canvas.Joint(t, j) != nullptr;
    if (present) moving.push_back(j);
  }
  for (int j : moving) {
    std::string element = JointCircle(canvas, *canvas.Joint(0, j));
    element.resize(element.size() - 3);
    out += element + ">\n" +
           Animate(
               "cx", tasks, duration,
               [&](std::size_t t) { return canvas.X(canvas.Joint(t, j)->x()); }, calc_mode) +
           "\n" +
           Animate(
               "cy", tasks, duration,
               [&](std::size_t t) { return canvas.Y(canvas.Joint(t, j)->y()); }, calc_mode) +
           "\n</circle>\n";
  }
  for (int j : moving) {
    const std::string animation =
        Animate(
            "x", tasks, duration,
            [&](std::size_t t) { return canvas.TextX(LabelPosition(canvas, drawing, t, j).x()); },
            calc_mode) +
        Animate(
            "y", tasks, duration,
            [&](std::size_t t) { return canvas.TextY(LabelPosition(canvas, drawing, t, j).y()); },
            calc_mode);
    out += JointLabel(canvas, drawing, 0, j, animation);
  }
  out += "</g>\n";
  return out;
}

// A ring around the marker of the current task, and a "task k of N" caption.
std::string CurrentTask(const Canvas& canvas, const LinkageDrawing& drawing,
                        const std::string& duration) {
  const std::size_t tasks = drawing.joints_per_task.size();
  std::vector<Eigen::Vector2d> markers;
  for (std::size_t t = 0; t < tasks; ++t) {
    if (t < drawing.task_points.size() && Finite(drawing.task_points[t])) {
      markers.push_back(drawing.task_points[t]);
    } else if (t < drawing.task_frames.size() && Finite(drawing.task_frames[t].position)) {
      markers.push_back(drawing.task_frames[t].position);
    } else {
      break;
    }
  }
  std::string out;
  if (tasks > 0 && markers.size() == tasks) {
    out += "<circle class=\"current-task\" cx=\"" + canvas.X(markers[0].x()) + "\" cy=\"" +
           canvas.Y(markers[0].y()) + "\" r=\"" + canvas.Len(1.8 * kMarkerRadius * canvas.S()) +
           "\" fill=\"none\" stroke=\"" + kMarkerColor + "\" stroke-width=\"" +
           canvas.Len(0.006 * canvas.S()) + "\">\n" +
           Animate("cx", tasks, duration, [&](std::size_t t) { return canvas.X(markers[t].x()); }) +
           "\n" +
           Animate("cy", tasks, duration, [&](std::size_t t) { return canvas.Y(markers[t].y()); }) +
           "\n</circle>\n";
  }
  // One caption per task in the top left corner of the frame, shown while its task is shown.
  const double caption_x = canvas.FrameMin().x() + 0.5 * canvas.Font();
  const double caption_y = canvas.FrameMax().y() - 1.2 * canvas.Font();
  for (std::size_t k = 0; k < tasks; ++k) {
    out += canvas.Text(caption_x, caption_y, 0.8 * canvas.Font(),
                       "class=\"task-caption\" opacity=\"" + std::string(k == 0 ? "1" : "0") + "\"",
                       "task " + std::to_string(k + 1) + " of " + std::to_string(tasks),
                       Animate("opacity", tasks, duration,
                               [k](std::size_t t) { return std::string(t == k ? "1" : "0"); }));
  }
  return out;
}

// Per task, a ring around its marker shown while the frames within two of its frame are (the
// values line up with the frames of the linear animation: value k lasts from frame k to k + 1).
std::string PassedTasks(const Canvas& canvas, const LinkageDrawing& drawing,
                        const std::string& duration) {
  const int frames = static_cast<int>(drawing.motion_frames.size());
  std::string out;
  for (std::size_t t = 0; t < drawing.motion_task_frames.size(); ++t) {
    Eigen::Vector2d marker;
    if (t < drawing.task_points.size()) {
      marker = drawing.task_points[t];
    } else if (t < drawing.task_frames.size()) {
      marker = drawing.task_frames[t].position;
    } else {
      continue;
    }
    const int at = drawing.motion_task_frames[t];
    if (at < 0) continue;  // never passed
    auto near = [at, frames](std::size_t k) {
      const int gap = std::abs(static_cast<int>(k) - at);
      return std::min(gap, frames - gap) <= 2;
    };
    out += "<circle class=\"task-passed\" data-task=\"" + std::to_string(t + 1) + "\" cx=\"" +
           canvas.X(marker.x()) + "\" cy=\"" + canvas.Y(marker.y()) + "\" r=\"" +
           canvas.Len(1.8 * kMarkerRadius * canvas.S()) + "\" fill=\"" + kMarkerColor +
           "\" fill-opacity=\"0.35\" stroke=\"" + kMarkerColor + "\" stroke-width=\"" +
           canvas.Len(0.006 * canvas.S()) + "\" opacity=\"" + (near(0) ? "1" : "0") + "\">\n" +
           Animate("opacity", static_cast<std::size_t>(frames), duration,
                   [&](std::size_t k) { return std::string(near(k) ? "1" : "0"); }) +
           "\n</circle>\n";
  }
  return out;
}

// The animation through motion_frames (see the header).
std::string RenderMotionSvg(const LinkageDrawing& drawing) {
  const Canvas canvas(drawing);
  LinkageDrawing moving = drawing;
  moving.joints_per_task = drawing.motion_frames;
  moving.joints_per_task.push_back(drawing.motion_frames.front());  // loop back smoothly
  const Canvas motion_canvas(moving, drawing);
  const double seconds = drawing.seconds_per_cycle > 0.0 && std::isfinite(drawing.seconds_per_cycle)
                             ? drawing.seconds_per_cycle
                             : 6.0;
  const std::string duration = Fixed(seconds, 3) + "s";
  std::string out = canvas.Header();
  out += canvas.Axes();
  out += BeginClip(canvas);
  out += Curves(canvas, drawing);
  out += GroundSymbols(canvas, drawing);
  out += Markers(canvas, drawing);
  out += PassedTasks(canvas, drawing, duration);
  out += AnimatedConfiguration(motion_canvas, moving, duration, "linear");
  out += EndClip(canvas);
  out += OffCanvasMarks(canvas, drawing);
  out += Legend(canvas, drawing, /*animated=*/true);
  out += "</svg>\n";
  return out;
}

}  // namespace

bool LinkageDrawing::Validate(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  const int joints = static_cast<int>(joint_names.size());
  for (std::size_t t = 0; t < joints_per_task.size(); ++t) {
    if (joints_per_task[t].size() != joint_names.size()) {
      return fail("joints_per_task[" + std::to_string(t) +
                  "]: " + std::to_string(joints_per_task[t].size()) + " joints, expected " +
                  std::to_string(joints));
    }
    for (std::size_t j = 0; j < joints_per_task[t].size(); ++j) {
      if (!Finite(joints_per_task[t][j])) {
        return fail("joints_per_task[" + std::to_string(t) + "][" + std::to_string(j) +
                    "]: not a finite point");
      }
    }
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].size() < 2) {
      return fail("links[" + std::to_string(i) + "]: a link needs at least two joints");
    }
    for (int j : links[i]) {
      if (j < 0 || j >= joints) {
        return fail("links[" + std::to_string(i) + "]: joint index " + std::to_string(j) +
                    " is not in 0.." + std::to_string(joints - 1));
      }
    }
  }
  for (std::size_t i = 0; i < ground_joints.size(); ++i) {
    if (ground_joints[i] < 0 || ground_joints[i] >= joints) {
      return fail("ground_joints[" + std::to_string(i) + "]: joint index " +
                  std::to_string(ground_joints[i]) + " is not in 0.." + std::to_string(joints - 1));
    }
  }
  const std::size_t tasks = joints_per_task.size();
  if (!task_points.empty() && task_points.size() != tasks) {
    return fail("task_points: " + std::to_string(task_points.size()) + " points for " +
                std::to_string(tasks) + " tasks");
  }
  if (!task_frames.empty() && task_frames.size() != tasks) {
    return fail("task_frames: " + std::to_string(task_frames.size()) + " frames for " +
                std::to_string(tasks) + " tasks");
  }
  for (std::size_t t = 0; t < task_points.size(); ++t) {
    if (!Finite(task_points[t])) {
      return fail("task_points[" + std::to_string(t) + "]: not a finite point");
    }
  }
  for (std::size_t t = 0; t < task_frames.size(); ++t) {
    if (!Finite(task_frames[t].position) || !std::isfinite(task_frames[t].angle)) {
      return fail("task_frames[" + std::to_string(t) + "]: not a finite frame");
    }
  }
  if (!(seconds_per_task > 0.0) || !std::isfinite(seconds_per_task)) {
    return fail("seconds_per_task: must be a positive number of seconds");
  }
  return ValidateMotion(why);
}

bool LinkageDrawing::ValidateMotion(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  for (std::size_t f = 0; f < motion_frames.size(); ++f) {
    if (motion_frames[f].size() != joint_names.size()) {
      return fail("motion_frames[" + std::to_string(f) +
                  "]: " + std::to_string(motion_frames[f].size()) + " joints, expected " +
                  std::to_string(joint_names.size()));
    }
    for (const Eigen::Vector2d& p : motion_frames[f]) {
      if (!Finite(p)) return fail("motion_frames[" + std::to_string(f) + "]: not a finite point");
    }
  }
  if (!motion_task_frames.empty() && motion_task_frames.size() != joints_per_task.size()) {
    return fail("motion_task_frames: " + std::to_string(motion_task_frames.size()) +
                " frames for " + std::to_string(joints_per_task.size()) + " tasks");
  }
  for (int f : motion_task_frames) {
    if (f < -1 || f >= static_cast<int>(motion_frames.size())) {
      return fail("motion_task_frames: frame " + std::to_string(f) + " is not in motion_frames");
    }
  }
  if (!(seconds_per_cycle > 0.0) || !std::isfinite(seconds_per_cycle)) {
    return fail("seconds_per_cycle: must be a positive number of seconds");
  }
  return true;
}

std::string RenderLinkageSvg(const LinkageDrawing& drawing) {
  const Canvas canvas(drawing);
  std::string out = canvas.Header();
  out += canvas.Axes();
  out += BeginClip(canvas);
  out += Curves(canvas, drawing);
  out += GroundSymbols(canvas, drawing);
  // Tasks 2..N faded under task 1.
  for (std::size_t t = 1; t < drawing.joints_per_task.size(); ++t) {
    out += "<g class=\"task-pose\" data-task=\"" + std::to_string(t + 1) + "\" opacity=\"" +
           Fixed(kFadedOpacity, 2) + "\">\n" + Configuration(canvas, drawing, t, false) + "</g>\n";
  }
  out += Markers(canvas, drawing);
  if (!drawing.joints_per_task.empty()) {
    out += "<g class=\"task-pose\" data-task=\"1\">\n" + Configuration(canvas, drawing, 0, true) +
           "</g>\n";
  }
  out += EndClip(canvas);
  out += OffCanvasMarks(canvas, drawing);
  out += Legend(canvas, drawing, /*animated=*/false);
  out += "</svg>\n";
  return out;
}

std::string RenderLinkageAnimationSvg(const LinkageDrawing& drawing) {
  if (!drawing.motion_frames.empty() &&
      drawing.motion_frames.front().size() == drawing.joint_names.size()) {
    return RenderMotionSvg(drawing);
  }
  const Canvas canvas(drawing);
  const std::size_t tasks = drawing.joints_per_task.size();
  const double seconds = drawing.seconds_per_task > 0.0 && std::isfinite(drawing.seconds_per_task)
                             ? drawing.seconds_per_task
                             : 1.0;
  const std::string duration =
      Fixed(seconds * static_cast<double>(std::max<std::size_t>(tasks, 1)), 3) + "s";
  std::string out = canvas.Header();
  out += canvas.Axes();
  out += Curves(canvas, drawing);
  out += GroundSymbols(canvas, drawing);
  out += Markers(canvas, drawing);
  out += BeginClip(canvas);
  if (tasks > 0) {
    out += CurrentTask(canvas, drawing, duration);
    out += AnimatedConfiguration(canvas, drawing, duration);
  }
  out += EndClip(canvas);
  out += OffCanvasMarks(canvas, drawing);
  out += Legend(canvas, drawing, /*animated=*/true);
  out += "</svg>\n";
  return out;
}

}  // namespace synth
