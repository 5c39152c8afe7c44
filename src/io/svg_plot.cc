#include "src/io/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

namespace synth {
namespace {

// Figure geometry in user units.
constexpr double kPanelWidth = 420.0;
constexpr double kPanelHeight = 340.0;
constexpr double kPanelGap = 10.0;
constexpr double kOuterMargin = 10.0;
constexpr double kTitleHeight = 36.0;
constexpr int kPanelsPerRow = 3;
// Plot area inside a panel.
constexpr double kPlotLeft = 62.0;
constexpr double kPlotRight = 16.0;
constexpr double kPlotTop = 34.0;
constexpr double kPlotBottom = 92.0;
// Finite upper interval ends above this multiple of the largest estimate or known count are
// clipped too, so that one wide interval does not flatten the whole panel.
constexpr double kUpperClipFactor = 2.0;

constexpr const char* kEstimateColor = "#1f77b4";
constexpr const char* kBandColor = "#1f77b4";
constexpr const char* kKnownColor = "#444444";

// A coordinate with two decimals, trailing zeros removed.
std::string Num(double value) {
  if (!std::isfinite(value)) value = 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  std::string text(buffer);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `range`.
double NiceStep(double range, int target, int* decimals) {
  if (!(range > 0.0)) range = 1.0;
  const double raw = range / target;
  const double exponent = std::floor(std::log10(raw));
  const double base = std::pow(10.0, exponent);
  const double fraction = raw / base;
  double nice = 10.0;
  if (fraction <= 1.0) {
    nice = 1.0;
  } else if (fraction <= 2.0) {
    nice = 2.0;
  } else if (fraction <= 5.0) {
    nice = 5.0;
  }
  const double step = nice * base;
  const int exp10 = static_cast<int>(exponent) + (nice == 10.0 ? 1 : 0);
  *decimals = std::max(0, -exp10);
  return step;
}

std::string TickLabel(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text(buffer);
  if (text == "-0") text = "0";
  return text;
}

struct Axis {
  double min = 0.0;
  double max = 1.0;
  double step = 1.0;
  int decimals = 0;
};

// Axis from data_min to at least data_max, ends on multiples of the step.
Axis MakeAxis(double data_min, double data_max, int target_ticks, bool integer_ticks) {
  Axis axis;
  if (!(data_max > data_min)) data_max = data_min + 1.0;
  axis.step = NiceStep(data_max - data_min, target_ticks, &axis.decimals);
  if (integer_ticks && axis.step < 1.0) {
    axis.step = 1.0;
    axis.decimals = 0;
  }
  axis.min = std::floor(data_min / axis.step) * axis.step;
  axis.max = std::ceil(data_max / axis.step) * axis.step;
  if (axis.max <= axis.min) axis.max = axis.min + axis.step;
  return axis;
}

bool HasEstimate(const EstimateSeriesPoint& point) {
  return point.available && std::isfinite(point.value);
}

class PanelRenderer {
 public:
  PanelRenderer(const std::vector<EstimateSeriesPoint>& points, const std::string& counted,
                std::string* out)
      : points_(points), counted_(counted), out_(out) {
    // N is at least the count known: a lower end below it is drawn at it.
    for (EstimateSeriesPoint& p : points_) {
      if (std::isfinite(p.low) && std::isfinite(p.known)) p.low = std::max(p.low, p.known);
    }
    std::stable_sort(
        points_.begin(), points_.end(),
        [](const EstimateSeriesPoint& a, const EstimateSeriesPoint& b) { return a.loop < b.loop; });
  }

  void Render(const std::string& title, int index, double origin_x, double origin_y) {
    ComputeAxes();
    std::string& out = *out_;
    out += "<g class=\"panel\" id=\"panel-" + std::to_string(index) + "\" transform=\"translate(" +
           Num(origin_x) + "," + Num(origin_y) + ")\">\n";
    out += "<title>" + EscapeXml(title) + "</title>\n";
    out += "<rect x=\"0\" y=\"0\" width=\"" + Num(kPanelWidth) + "\" height=\"" +
           Num(kPanelHeight) + "\" fill=\"#ffffff\" stroke=\"#cccccc\"/>\n";
    out += "<text class=\"panel-title\" x=\"" + Num(kPanelWidth / 2) +
           "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">" +
           EscapeXml(title) + "</text>\n";
    RenderGrid();
    if (points_.empty()) {
      out += "<text x=\"" + Num(PlotX0() + PlotWidth() / 2) + "\" y=\"" +
             Num(PlotY0() + PlotHeight() / 2) +
             "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#888888\">no data</text>\n";
    }
    RenderBands();
    RenderKnown();
    RenderEstimate();
    RenderAxes();
    RenderLegend();
    out += "</g>\n";
  }

 private:
  double PlotX0() const { return kPlotLeft; }
  double PlotY0() const { return kPlotTop; }
  double PlotWidth() const { return kPanelWidth - kPlotLeft - kPlotRight; }
  double PlotHeight() const { return kPanelHeight - kPlotTop - kPlotBottom; }
  double X(double loop) const {
    return PlotX0() + (loop - x_.min) / (x_.max - x_.min) * PlotWidth();
  }
  double Y(double value) const {
    value = std::clamp(value, y_.min, y_.max);
    return PlotY0() + PlotHeight() - (value - y_.min) / (y_.max - y_.min) * PlotHeight();
  }

  void ComputeAxes() {
    double loop_min = std::numeric_limits<double>::infinity();
    double loop_max = -loop_min;
    double largest = 0.0;  // largest known count or point estimate
    double smallest = 0.0;
    for (const EstimateSeriesPoint& p : points_) {
      loop_min = std::min(loop_min, static_cast<double>(p.loop));
      loop_max = std::max(loop_max, static_cast<double>(p.loop));
      if (std::isfinite(p.known)) {
        largest = std::max(largest, p.known);
        smallest = std::min(smallest, p.known);
      }
      if (HasEstimate(p)) {
        largest = std::max(largest, p.value);
        smallest = std::min(smallest, p.value);
        if (std::isfinite(p.low)) smallest = std::min(smallest, p.low);
      }
    }
    if (points_.empty()) {
      loop_min = 0.0;
      loop_max = 1.0;
    }
    const double cap = largest > 0.0 ? kUpperClipFactor * largest : 1.0;
    double top = largest;
    for (const EstimateSeriesPoint& p : points_) {
      if (!HasEstimate(p)) continue;
      if (std::isfinite(p.high) && p.high <= cap) {
        top = std::max(top, p.high);
      } else if (std::isnan(p.high)) {
        ++without_interval_;
      } else {
        ++clipped_;
      }
    }
    if (top <= smallest) top = smallest + 1.0;
    x_ = MakeAxis(loop_min, loop_max, 6, /*integer_ticks=*/true);
    y_ = MakeAxis(smallest, top, 5, /*integer_ticks=*/false);
  }

  void RenderGrid() {
    std::string& out = *out_;
    out += "<g class=\"grid\" stroke=\"#eeeeee\" stroke-width=\"1\">\n";
    for (int i = 0;; ++i) {
      const double v = y_.min + i * y_.step;
      if (v > y_.max + 1e-9 * y_.step) break;
      out += "<line x1=\"" + Num(PlotX0()) + "\" y1=\"" + Num(Y(v)) + "\" x2=\"" +
             Num(PlotX0() + PlotWidth()) + "\" y2=\"" + Num(Y(v)) + "\"/>\n";
    }
    out += "</g>\n";
  }

  // Runs of consecutive points that have an estimate; a run ends at a point without one.
  std::vector<std::pair<std::size_t, std::size_t>> EstimateRuns() const {
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    std::size_t i = 0;
    while (i < points_.size()) {
      if (!HasEstimate(points_[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j + 1 < points_.size() && HasEstimate(points_[j + 1])) ++j;
      runs.emplace_back(i, j);
      i = j + 1;
    }
    return runs;
  }

  double Upper(const EstimateSeriesPoint& p) const {
    return std::isnan(p.high) ? p.value : std::min(p.high, y_.max);
  }
  double Lower(const EstimateSeriesPoint& p) const {
    return std::isnan(p.low) ? p.value : std::max(p.low, y_.min);
  }

  void RenderBands() {
    std::string& out = *out_;
    out += "<g class=\"interval\" fill=\"" + std::string(kBandColor) +
           "\" fill-opacity=\"0.22\" stroke=\"none\">\n";
    for (const auto& [first, last] : EstimateRuns()) {
      if (first == last) {
        const EstimateSeriesPoint& p = points_[first];
        out += "<line x1=\"" + Num(X(p.loop)) + "\" y1=\"" + Num(Y(Upper(p))) + "\" x2=\"" +
               Num(X(p.loop)) + "\" y2=\"" + Num(Y(Lower(p))) + "\" stroke=\"" + kBandColor +
               "\" stroke-opacity=\"0.5\" stroke-width=\"4\"/>\n";
        continue;
      }
      std::string coordinates;
      for (std::size_t i = first; i <= last; ++i) {
        coordinates += Num(X(points_[i].loop)) + "," + Num(Y(Upper(points_[i]))) + " ";
      }
      for (std::size_t i = last + 1; i-- > first;) {
        coordinates += Num(X(points_[i].loop)) + "," + Num(Y(Lower(points_[i]))) + " ";
      }
      coordinates.pop_back();
      out += "<polygon points=\"" + coordinates + "\"/>\n";
    }
    out += "</g>\n";
  }

  void RenderKnown() {
    std::string coordinates;
    for (const EstimateSeriesPoint& p : points_) {
      if (!std::isfinite(p.known)) continue;
      if (!coordinates.empty()) coordinates += " ";
      coordinates += Num(X(p.loop)) + "," + Num(Y(p.known));
    }
    if (coordinates.empty()) return;
    *out_ += "<polyline class=\"known\" points=\"" + coordinates + "\" fill=\"none\" stroke=\"" +
             kKnownColor + "\" stroke-width=\"1.5\" stroke-dasharray=\"5,3\"/>\n";
  }

  void RenderEstimate() {
    std::string& out = *out_;
    out += "<g class=\"estimate\" stroke=\"" + std::string(kEstimateColor) +
           "\" fill=\"none\" stroke-width=\"2\">\n";
    for (const auto& [first, last] : EstimateRuns()) {
      if (first == last) {
        const EstimateSeriesPoint& p = points_[first];
        out += "<circle cx=\"" + Num(X(p.loop)) + "\" cy=\"" + Num(Y(p.value)) +
               "\" r=\"2.5\" fill=\"" + kEstimateColor + "\"/>\n";
        continue;
      }
      std::string coordinates;
      for (std::size_t i = first; i <= last; ++i) {
        if (i > first) coordinates += " ";
        coordinates += Num(X(points_[i].loop)) + "," + Num(Y(points_[i].value));
      }
      out += "<polyline points=\"" + coordinates + "\"/>\n";
    }
    out += "</g>\n";
  }

  void RenderAxes() {
    std::string& out = *out_;
    const double bottom = PlotY0() + PlotHeight();
    const double right = PlotX0() + PlotWidth();
    out += "<g class=\"axes\" stroke=\"#000000\" stroke-width=\"1\">\n";
    out += "<line x1=\"" + Num(PlotX0()) + "\" y1=\"" + Num(bottom) + "\" x2=\"" + Num(right) +
           "\" y2=\"" + Num(bottom) + "\"/>\n";
    out += "<line x1=\"" + Num(PlotX0()) + "\" y1=\"" + Num(PlotY0()) + "\" x2=\"" + Num(PlotX0()) +
           "\" y2=\"" + Num(bottom) + "\"/>\n";
    out += "</g>\n";
    out += "<g class=\"ticks\" font-size=\"11\" fill=\"#000000\">\n";
    for (int i = 0;; ++i) {
      const double v = x_.min + i * x_.step;
      if (v > x_.max + 1e-9 * x_.step) break;
      const double x = X(v);
      out += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(bottom) + "\" x2=\"" + Num(x) + "\" y2=\"" +
             Num(bottom + 5) + "\" stroke=\"#000000\"/>\n";
      out += "<text x=\"" + Num(x) + "\" y=\"" + Num(bottom + 17) + "\" text-anchor=\"middle\">" +
             TickLabel(v, x_.decimals) + "</text>\n";
    }
    for (int i = 0;; ++i) {
      const double v = y_.min + i * y_.step;
      if (v > y_.max + 1e-9 * y_.step) break;
      const double y = Y(v);
      out += "<line x1=\"" + Num(PlotX0() - 5) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(PlotX0()) +
             "\" y2=\"" + Num(y) + "\" stroke=\"#000000\"/>\n";
      out += "<text x=\"" + Num(PlotX0() - 8) + "\" y=\"" + Num(y + 4) + "\" text-anchor=\"end\">" +
             TickLabel(v, y_.decimals) + "</text>\n";
    }
    out += "</g>\n";
    out += "<text class=\"axis-label\" x=\"" + Num(PlotX0() + PlotWidth() / 2) + "\" y=\"" +
           Num(bottom + 33) + "\" text-anchor=\"middle\" font-size=\"12\">loop</text>\n";
    const double label_y = PlotY0() + PlotHeight() / 2;
    out += "<text class=\"axis-label\" x=\"14\" y=\"" + Num(label_y) +
           "\" text-anchor=\"middle\" font-size=\"12\" transform=\"rotate(-90 14 " + Num(label_y) +
           ")\">" + EscapeXml(counted_) + "</text>\n";
  }

  void RenderLegend() {
    std::string& out = *out_;
    const double y = PlotY0() + PlotHeight() + 50;
    const double x = PlotX0();
    out += "<g class=\"legend\" font-size=\"11\">\n";
    out += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(x + 22) + "\" y2=\"" +
           Num(y) + "\" stroke=\"" + kEstimateColor + "\" stroke-width=\"2\"/>\n";
    out += "<text x=\"" + Num(x + 27) + "\" y=\"" + Num(y + 4) + "\">estimate</text>\n";
    out += "<rect x=\"" + Num(x + 95) + "\" y=\"" + Num(y - 5) +
           "\" width=\"22\" height=\"10\" "
           "fill=\"" +
           kBandColor + "\" fill-opacity=\"0.22\"/>\n";
    out += "<text x=\"" + Num(x + 122) + "\" y=\"" + Num(y + 4) + "\">95% interval</text>\n";
    out += "<line x1=\"" + Num(x + 205) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(x + 227) +
           "\" y2=\"" + Num(y) + "\" stroke=\"" + kKnownColor +
           "\" stroke-width=\"1.5\" stroke-dasharray=\"5,3\"/>\n";
    out += "<text x=\"" + Num(x + 232) + "\" y=\"" + Num(y + 4) + "\">known " +
           EscapeXml(counted_) + "</text>\n";
    out += "</g>\n";
    if (clipped_ > 0) {
      out += "<text class=\"note\" x=\"" + Num(x) + "\" y=\"" + Num(y + 24) +
             "\" font-size=\"10\" fill=\"#555555\">Note: " + std::to_string(clipped_) +
             (clipped_ == 1 ? " upper interval end" : " upper interval ends") +
             " at +inf or off scale clipped to the plot top.</text>\n";
    }
    if (without_interval_ > 0) {
      out += "<text class=\"note\" x=\"" + Num(x) + "\" y=\"" + Num(y + (clipped_ > 0 ? 38 : 24)) +
             "\" font-size=\"10\" fill=\"#555555\">Note: no interval at " +
             std::to_string(without_interval_) + (without_interval_ == 1 ? " loop" : " loops") +
             " (too few recaptures for one to be trusted).</text>\n";
    }
  }

  std::vector<EstimateSeriesPoint> points_;
  std::string counted_;
  std::string* out_;
  Axis x_;
  Axis y_;
  int clipped_ = 0;
  int without_interval_ = 0;  // points whose interval is NaN: not shown
};

}  // namespace

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') break;
        out += c;
    }
  }
  return out;
}

std::string RenderEstimatesSvg(const std::vector<std::string>& panel_titles,
                               const std::vector<std::vector<EstimateSeriesPoint>>& panels,
                               const std::string& title, const EstimatesPlotOptions& options) {
  const int count = static_cast<int>(panels.size());
  const int columns = std::clamp(count, 1, kPanelsPerRow);
  const int rows = std::max(1, (count + kPanelsPerRow - 1) / kPanelsPerRow);
  const double width = 2 * kOuterMargin + columns * kPanelWidth + (columns - 1) * kPanelGap;
  const double height =
      2 * kOuterMargin + kTitleHeight + rows * kPanelHeight + (rows - 1) * kPanelGap;

  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + Num(width) +
         "\" height=\"" + Num(height) + "\" viewBox=\"0 0 " + Num(width) + " " + Num(height) +
         "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  out += "<title>" + EscapeXml(title) + "</title>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + Num(width) + "\" height=\"" + Num(height) +
         "\" fill=\"#ffffff\"/>\n";
  out += "<text class=\"figure-title\" x=\"" + Num(width / 2) + "\" y=\"" + Num(kOuterMargin + 20) +
         "\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\">" + EscapeXml(title) +
         "</text>\n";
  for (int i = 0; i < count; ++i) {
    const int column = i % kPanelsPerRow;
    const int row = i / kPanelsPerRow;
    const double x = kOuterMargin + column * (kPanelWidth + kPanelGap);
    const double y = kOuterMargin + kTitleHeight + row * (kPanelHeight + kPanelGap);
    const std::string panel_title =
        static_cast<std::size_t>(i) < panel_titles.size() ? panel_titles[i] : std::string();
    PanelRenderer(panels[i], options.counted, &out).Render(panel_title, i, x, y);
  }
  out += "</svg>\n";
  return out;
}

}  // namespace synth
