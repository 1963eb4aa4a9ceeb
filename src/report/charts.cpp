#include "report/charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <utility>

#include "grinding/kinetics.h"

namespace millopt::report {

std::string number(double v, int significant) {
  char s[40];
  std::snprintf(s, sizeof s, "%.*g", significant, v);
  return s;
}

std::string value_pm(double mean, double error) {
  if (!(error > 0)) return number(mean, 4) + " (one batch: no error estimate)";
  // Decimals so that the error shows two significant digits.
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(error))));
  if (std::abs(mean) >= 1e5 || (std::abs(mean) < 1e-3 && mean != 0)) return number(mean, 4) + " ± " + number(error, 2);
  char s[80];
  std::snprintf(s, sizeof s, "%.*f ± %.*f", decimals, mean, decimals, error);
  return s;
}

Figures::Figures(std::string dir) : dir_(std::move(dir)), enabled_(io::gnuplot_available()) {
  if (enabled_) std::filesystem::create_directories(dir_ + "/figures");
}

std::string Figures::draw(const std::string& name, const io::PlotSpec& spec) {
  if (!enabled_) return {};
  const std::string file = "figures/" + name + ".png";
  return io::plot_png(spec, dir_ + "/" + file) ? file : std::string();
}

io::PlotSpec quantity_plot(const Records& records, const std::function<double(const nlohmann::json&)>& x,
                           const std::function<std::string(const nlohmann::json&)>& group, const std::string& key,
                           const std::string& error_key, double scale, bool connect) {
  io::PlotSpec spec;
  spec.pad = true;
  for (const auto& r : records) {
    if (!r.contains(key) || !r[key].is_number()) continue;  // failed, or no grinding prediction
    const std::string g = group(r);
    auto s = std::find_if(spec.series.begin(), spec.series.end(), [&](const io::Series& t) { return t.title == g; });
    if (s == spec.series.end()) {
      spec.series.push_back(io::point_series(g));
      s = spec.series.end() - 1;
      s->connect = connect;
    }
    s->x.push_back(x(r));
    s->y.push_back(r[key].get<double>() * scale);
    if (!error_key.empty()) s->y_error.push_back(r[error_key].get<double>() * scale);
  }
  return spec;
}

io::PlotSpec grinding_curves(const Records& best, const std::vector<std::string>& names, double initial_d50,
                             double limit_ratio, double target_d50) {
  io::PlotSpec spec = io::plot_spec("Predicted grinding curves (paper Eq. 12)", "grinding time [h]", "median size D50 [um]");
  double t_end = 0;
  for (const auto& r : best) t_end = std::max(t_end, 1.5 * r["grinding_time"].get<double>());
  for (std::size_t k = 0; k < best.size(); ++k) {
    const grinding::GrindingCurveModel m{initial_d50, limit_ratio * initial_d50, best[k]["kp"].get<double>()};
    io::Series s = io::line_series(names[k]);
    for (int i = 0; i <= 200; ++i) {
      const double t = t_end * i / 200;
      s.x.push_back(t / 3600);
      s.y.push_back(m.d50_at(t) * 1e6);
    }
    spec.series.push_back(std::move(s));
  }
  spec.series.push_back(io::line_series("target D50", {0, t_end / 3600}, {target_d50 * 1e6, target_d50 * 1e6}));
  return spec;
}

io::PlotSpec spectra(const Records& records, const std::vector<std::string>& names) {
  io::PlotSpec spec = io::plot_spec("Collision-energy spectra", "impact energy 1/2 m v^2, bin lower edge [J]",
                                    "collisions per second in the bin [1/s]");
  spec.log_x = spec.log_y = true;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto& c = records[k]["collision_spectrum"];
    io::Series s = io::line_series(names[k], c["lower_edge_J"].get<std::vector<double>>(), c["rate_per_s"].get<std::vector<double>>());
    spec.series.push_back(std::move(s));
  }
  return spec;
}

io::PlotSpec cross_section(const io::ChargeSnapshot& charge, double pot_diameter, double ball_diameter, const FinOutline& fins,
                           const std::string& title) {
  io::PlotSpec spec = io::plot_spec(title, "x, horizontal [mm]", "y, up [mm]");
  spec.colour_label = "ball speed [m/s]";
  spec.equal_axes = true;
  io::Series shell = io::line_series("pot shell");
  shell.line_colour = "black";
  for (int i = 0; i <= 180; ++i) {
    const double a = 2 * std::numbers::pi * i / 180;
    shell.x.push_back(0.5e3 * pot_diameter * std::cos(a));
    shell.y.push_back(0.5e3 * pot_diameter * std::sin(a));
  }
  io::Series balls = io::point_series("balls (all, projected along the axis)");
  balls.radius = 0.5e3 * ball_diameter;
  for (const auto& b : charge.balls) {
    balls.x.push_back(b.x * 1e3);
    balls.y.push_back(b.y * 1e3);
    balls.colour.push_back(b.speed);
  }
  spec.series = {shell, balls};
  // Each fin as a closed outline: radial from R - h to R, tangential +-w/2. A blank line between
  // fins would need gnuplot's data blocks; one series per fin keeps the format simple.
  const double R = 0.5e3 * pot_diameter, h = 1e3 * fins.height, hw = 0.5e3 * fins.width;
  for (int k = 0; k < (fins.height > 0 ? fins.count : 0); ++k) {
    const double a = charge.pot_angle + 2 * std::numbers::pi * k / fins.count, c = std::cos(a), s = std::sin(a);
    io::Series fin = io::line_series(k == 0 ? "fins" : "");
    fin.line_colour = "black";
    for (const auto& [u, v] : {std::pair{R - h, -hw}, {R, -hw}, {R, hw}, {R - h, hw}, {R - h, -hw}}) {
      fin.x.push_back(c * u - s * v);
      fin.y.push_back(s * u + c * v);
    }
    spec.series.push_back(std::move(fin));
  }
  return spec;
}

io::PlotSpec error_against_wall_time(const std::vector<mill::Rung>& rungs) {
  io::PlotSpec spec = io::plot_spec("Error of E_W and power against wall time (one scene)", "wall time [s]",
                                    "relative error (max of |deviation| and standard error) [-]");
  spec.log_x = spec.log_y = true;
  // One pair of series (E_W, power) per axis of the ladder, in the ladder's order.
  const std::pair<const char*, const char*> axes[] = {{"sampling", "sampling axis"}, {"time_step", "time-step axis"},
                                                      {"slice", "slice axis"}, {"law_precision", "law-precision axis"}};
  for (const auto& [axis, label] : axes) {
    io::Series ew = io::point_series(std::string("E_W, ") + label), pw = io::point_series(std::string("power, ") + label);
    for (const auto& g : rungs) {
      if (g.axis != axis || g.reference || g.sample_revolutions < 2) continue;
      ew.x.push_back(g.wall_time);
      ew.y.push_back(std::max(g.energy_relative_error, 1e-4));
      pw.x.push_back(g.wall_time);
      pw.y.push_back(std::max(g.power_relative_error, 1e-4));
    }
    for (auto* series : {&ew, &pw})
      if (!series->x.empty()) spec.series.push_back(*series);
  }
  return spec;
}

}  // namespace millopt::report
