#pragma once
// Plots through gnuplot (Debian's gnuplot-nox), rendered to PNG. When gnuplot is not installed
// the caller gets false and falls back to tables with a note.
#include <string>
#include <vector>

namespace millopt::io {

struct Series {
  std::string title;
  std::vector<double> x, y, y_error;  // y_error empty: no error bars
  bool line = false;                  // true: a line, false: points
};

struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<Series> series;
};

bool gnuplot_available();
// Writes `png`; returns false (and writes nothing) when gnuplot is missing or fails.
bool plot_png(const PlotSpec& spec, const std::string& png);

}  // namespace millopt::io
