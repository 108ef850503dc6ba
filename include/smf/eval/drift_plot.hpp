#pragma once
// Figure 9's plot: per-frame L2-V of several methods over one long motion, and the drift.csv it
// comes from (frame,model,l2_v_cm; model quoted) read back, so that runs can be drawn together.
//   double cap = write_drift_plot_png(series, png, title[, y_max])
//   std::vector<PlotSeries> s = read_drift_csv(path)
//   first_quarter_median(y)
#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/formats/png_plot.hpp"

namespace smf {

// The median of a curve's finite values over its first quarter (NaN when none).
inline double first_quarter_median(const std::vector<double>& y) {
  std::vector<double> head;
  for (size_t t = 0; t < std::max<size_t>(1, y.size() / 4) && t < y.size(); ++t)
    if (std::isfinite(y[t])) head.push_back(y[t]);
  if (head.empty()) return NAN;
  std::nth_element(head.begin(), head.begin() + ptrdiff_t(head.size() / 2), head.end());
  return head[head.size() / 2];
}

// Without y_max the axis stops at 4x the smallest first-quarter median when a curve goes above
// it, so that a diverging model does not flatten the others (its line leaves through the top;
// non-finite values are drawn there too). Returns the cap used, NaN if none.
inline double write_drift_plot_png(std::vector<PlotSeries> series, const std::string& png, const std::string& title, double y_max = NAN) {
  double cap = INFINITY, highest = 0;
  for (PlotSeries& s : series) {
    const double m = first_quarter_median(s.y);
    if (std::isfinite(m)) cap = std::min(cap, 4 * m);
    for (double& y : s.y) {
      highest = std::max(highest, std::isfinite(y) ? y : INFINITY);
      if (!std::isfinite(y)) y = 1e300;
    }
  }
  if (std::isfinite(y_max)) cap = y_max;
  else if (!(std::isfinite(cap) && cap > 0 && highest > cap)) cap = NAN;
  PlotOptions po;
  po.title = title, po.x_label = "frame", po.y_label = "L2-V (cm)", po.y_max = cap;
  write_line_plot_png(png, series, po);
  return cap;
}

// One series per model, in file order; errors name the file and line.
inline std::vector<PlotSeries> read_drift_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open drift CSV");
  std::string line;
  if (!std::getline(in, line) || line.rfind("frame,model,l2_v_cm", 0) != 0)
    throw std::runtime_error(path + ": expected the header 'frame,model,l2_v_cm' (a drift.csv written by evaluate)");
  std::vector<PlotSeries> out;
  for (int n = 2; std::getline(in, line); ++n) {
    const size_t c1 = line.find(','), q0 = c1 + 1, q1 = line.find('"', q0 + 1);
    if (c1 == std::string::npos || q0 >= line.size() || line[q0] != '"' || q1 == std::string::npos || q1 + 1 >= line.size() || line[q1 + 1] != ',')
      throw std::runtime_error(path + ": line " + std::to_string(n) + " is not 'frame,\"model\",value'");
    const std::string model = line.substr(q0 + 1, q1 - q0 - 1);
    double frame, value;
    try {
      frame = std::stod(line.substr(0, c1)), value = std::stod(line.substr(q1 + 2));
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": line " + std::to_string(n) + " holds a value that is not a number");
    }
    if (out.empty() || out.back().name != model) out.push_back(PlotSeries{model, {}, {}});
    out.back().x.push_back(frame), out.back().y.push_back(value);
  }
  if (out.empty()) throw std::runtime_error(path + ": no rows");
  return out;
}

}  // namespace smf
