#pragma once
// Plots through gnuplot (Debian's gnuplot-nox), rendered to PNG. When gnuplot is not installed
// the caller gets false and falls back to tables with a note.
#include <string>
#include <vector>

namespace millopt::io {

struct Series {
  std::string title;
  std::vector<double> x, y, y_error;  // y_error empty: no error bars
  std::vector<double> x_error;        // non-empty: horizontal error bars too
  std::vector<double> y_high;         // non-empty: a band filled between y (low) and y_high
  bool line = false;                  // true: a line, false: points
  std::vector<double> colour;         // non-empty: points coloured by this value (palette)
  double point_size = 1.3;
  double radius = 0;                  // > 0: filled circles of this radius in x units (balls)
  bool connect = false;               // points (and error bars) joined by lines
  bool steps = false;                 // a line drawn as a staircase (right, then up or down)
  int point_type = 7;                 // gnuplot's: 7 a filled circle, 6 an open one
  std::string line_colour;            // e.g. "black"; empty: gnuplot's sequence
  bool image = false;                 // a heat map: `colour` on the regular grid of x and y (first series)
};

// Text beside a point (a design's parameters next to its marker).
struct Label {
  double x = 0, y = 0;
  std::string text;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::string colour_label;  // the palette's label, for coloured series
  bool log_x = false, log_y = false;
  bool equal_axes = false;   // one unit is as long on both axes (cross-sections)
  bool pad = false;          // a margin around the data (points at the range ends stay visible)
  // A shaded stretch of the x axis behind the data (x_shade[0] < x_shade[1]), named in the key.
  std::vector<double> x_shade;
  std::string x_shade_title;
  std::vector<Label> labels;
  std::vector<Series> series;
};

inline Series point_series(std::string title) {
  Series s;
  s.title = std::move(title);
  return s;
}
inline Series line_series(std::string title, std::vector<double> x = {}, std::vector<double> y = {}) {
  Series s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.line = true;
  return s;
}
inline PlotSpec plot_spec(std::string title, std::string x_label, std::string y_label) {
  PlotSpec p;
  p.title = std::move(title);
  p.x_label = std::move(x_label);
  p.y_label = std::move(y_label);
  return p;
}

bool gnuplot_available();
// Writes `png`; returns false (and writes nothing) when gnuplot is missing or fails.
bool plot_png(const PlotSpec& spec, const std::string& png);

}  // namespace millopt::io
