#include "io/plot.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace millopt::io {

bool gnuplot_available() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

bool plot_png(const PlotSpec& spec, const std::string& png) {
  if (!gnuplot_available()) return false;
  std::ostringstream g;
  g.precision(10);
  const auto quoted = [](const std::string& s) {
    std::string q;
    for (char c : s) q += c == '"' ? '\'' : c;
    return "\"" + q + "\"";
  };
  const std::string tmp = png + ".tmp.png";
  g << "set terminal pngcairo size 900,600 noenhanced font ',11'\nset output " << quoted(tmp) << "\n"
    << "set title " << quoted(spec.title) << "\nset xlabel " << quoted(spec.x_label) << "\nset ylabel "
    << quoted(spec.y_label) << "\nset grid\n"
    // The key below the x label, with room between them (gnuplot 5.4 sets them touching).
    << "set key below height 1.5\n"
    // Series colours: Okabe and Ito's colour-blind-safe set without its yellow, which gnuplot's
    // default sequence includes and which is unreadable on white.
    << "set linetype 1 lc rgb '#0072b2'\nset linetype 2 lc rgb '#d55e00'\nset linetype 3 lc rgb '#009e73'\n"
    << "set linetype 4 lc rgb '#cc79a7'\nset linetype 5 lc rgb '#e69f00'\nset linetype 6 lc rgb '#56b4e9'\n"
    << "set linetype 7 lc rgb '#000000'\nset linetype cycle 7\n";
  if (spec.log_x) g << "set logscale x\n";
  if (spec.log_y) g << "set logscale y\n";
  if (spec.equal_axes) g << "set size ratio -1\n";
  if (spec.pad) g << "set offsets graph 0.05, graph 0.05, graph 0.08, graph 0.08\n";
  if (!spec.colour_label.empty()) g << "set palette rgb 33,13,10\nset cblabel " << quoted(spec.colour_label) << "\n";
  if (spec.x_shade.size() == 2)
    g << "set object 1 rect from " << spec.x_shade[0] << ", graph 0 to " << spec.x_shade[1]
      << ", graph 1 fc rgb '#e4e4e4' fs solid 1.0 noborder behind\n";
  for (const Label& l : spec.labels)
    g << "set label " << quoted(l.text) << " at " << l.x << ", " << l.y << " offset 0.6, 0.6 font ',9'\n";
  g << "plot ";
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const Series& s = spec.series[k];
    const std::string size = " ps " + std::to_string(s.point_size), pt = " pt " + std::to_string(s.point_type);
    const std::string rgb = s.line_colour.empty() ? "" : " lc rgb '" + s.line_colour + "'";
    // The data columns, in the order the rows are written below: x y [dx] [dy] [y_high] [colour].
    int column = 2;
    std::string using_ = "1:2";
    for (const auto* extra : {&s.x_error, &s.y_error, &s.y_high, &s.colour})
      if (!extra->empty()) using_.append(":").append(std::to_string(++column));
    std::string with;
    if (s.image) with = "image";
    else if (!s.y_high.empty()) with = "filledcurves fs transparent solid 0.25 noborder" + rgb;
    else if (s.line) with = std::string(s.steps ? "steps" : "lines") + " lw 2" + rgb;
    else if (s.radius > 0 && !s.colour.empty()) {
      using_ = "1:2:(" + std::to_string(s.radius) + "):3";
      with = "circles fill solid noborder lc palette";
    } else {
      const bool dx = !s.x_error.empty(), dy = !s.y_error.empty();
      with = dx && dy ? "xyerrorbars" : dx ? "xerrorbars" : dy ? (s.connect ? "yerrorlines lw 1.5" : "yerrorbars")
                                                             : (s.connect ? "linespoints lw 1.5" : "points");
      with += pt + size + (!s.colour.empty() ? " lc palette" : rgb);
    }
    g << (k ? ", " : "") << "'-' using " << using_ << " with " << with
      << (s.title.empty() ? std::string(" notitle") : " title " + quoted(s.title));
  }
  if (spec.x_shade.size() == 2 && !spec.x_shade_title.empty())
    g << ", keyentry with boxes fc rgb '#e4e4e4' fs solid 1.0 title " << quoted(spec.x_shade_title);
  g << "\n";
  for (const Series& s : spec.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      g << s.x[i] << ' ' << s.y[i];
      for (const auto* extra : {&s.x_error, &s.y_error, &s.y_high, &s.colour})
        if (!extra->empty()) g << ' ' << (*extra)[i];
      g << '\n';
    }
    g << "e\n";
  }
  FILE* pipe = popen("gnuplot 2>/dev/null", "w");
  if (!pipe) return false;
  const std::string script = g.str();
  std::fwrite(script.data(), 1, script.size(), pipe);
  const bool ok = pclose(pipe) == 0 && std::filesystem::exists(tmp);
  if (ok) std::filesystem::rename(tmp, png);
  else std::filesystem::remove(tmp);
  return ok;
}

}  // namespace millopt::io
