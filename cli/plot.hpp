// PNG line charts for `identify --plot` and `recommend --plot`, drawn with cairo (Debian
// libcairo2-dev): axes with ticks, lines, vertical markers, a shaded band, a legend.
#pragma once

#include <string>
#include <vector>

namespace inshape::cli {

struct PlotSeries {
  std::vector<double> x, y;
  std::string label;
  double r = 0, g = 0, b = 0;  // colour
  double width = 1.5;
};

struct PlotPanel {
  std::string title, x_label, y_label;
  bool log_y = false;
  std::vector<PlotSeries> series;
  std::vector<double> markers;     // vertical dashed lines at these x
  double band_lo = 0, band_hi = 0; // shaded x range when hi > lo
  double hline = -1;               // horizontal dashed line (e.g. vtol) when >= 0
  double y_max = 0;                // > 0: fixed top of the y axis (linear axes)
};

// Panels stacked vertically, 900 px wide, written through write_output() (output.hpp) as "--plot":
// std::invalid_argument naming `path` when it cannot be opened (exit 2), std::runtime_error when a
// write fails (exit 1, e.g. /dev/full).
void write_png(const std::string& path, const std::vector<PlotPanel>& panels);

}  // namespace inshape::cli
