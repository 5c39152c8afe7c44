// The estimates plot of a monodromy run as a standalone SVG document.
//
// One panel per estimator (in synth: the likelihood ratio, then Lincoln–Petersen, Chapman and
// Schnabel as in the method paper), side by side. Each panel draws, against the loop number,
//   * the estimate of the total number of solutions as a line, with its 95% confidence
//     interval shaded; loops where the estimator has no value yet leave a gap;
//   * the number of solutions known so far as a second line (both may count solution classes
//     instead: EstimatesPlotOptions::counted names what the y axis counts);
// with axes, tick labels, the panel title and a legend. Upper interval ends that are +inf (or
// far above every estimate) are clipped to the top of the plot and a note under the panel
// says so; so does a note for loops drawn without an interval. The document has a real viewBox in
// user units and all text is XML-escaped.
#pragma once

#include <string>
#include <vector>

namespace synth {

struct EstimateSeriesPoint {
  int loop = 0;            // loop number (x axis)
  double known = 0.0;      // solutions known after this loop
  bool available = false;  // false: no estimate yet (the estimate line has a gap here)
  double value = 0.0;      // point estimate
  double low = 0.0;        // 95% interval; `high` may be +inf; both NaN: no interval to
  double high = 0.0;       // show (it would not be trusted), a note under the panel says so
};

struct EstimatesPlotOptions {
  // What the estimates and the known count count, as the y axis and the legend name it:
  // "solutions", or "solution classes" for a run with symmetries (whose estimates are of
  // classes, each an orbit of several solutions).
  std::string counted = "solutions";
};

// panel_titles[i] names panels[i] (missing titles are left blank). `title` heads the figure.
// Interval lower ends below a point's `known` are drawn at `known` (the count cannot be less).
std::string RenderEstimatesSvg(const std::vector<std::string>& panel_titles,
                               const std::vector<std::vector<EstimateSeriesPoint>>& panels,
                               const std::string& title, const EstimatesPlotOptions& options = {});

// `text` with &, <, >, " and ' replaced by entities and characters not allowed in XML 1.0
// dropped; for text content and attribute values.
std::string EscapeXml(const std::string& text);

}  // namespace synth
