#include "report/charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "grinding/kinetics.h"
#include "optimizer/recommendation.h"

namespace millopt::report {

std::string number(double v, int significant) {
  char s[40];
  std::snprintf(s, sizeof s, "%.*g", significant, v);
  return s;
}

int error_digits(int batches) { return batches > 0 && batches < 10 ? 1 : 2; }

int last_digit(double error, int digits) {
  // After rounding: 0.096 to one digit is 0.1, not 0.10.
  int e = static_cast<int>(std::floor(std::log10(error)));
  if (std::round(error / std::pow(10.0, e - digits + 1)) >= std::pow(10.0, digits)) ++e;
  int last = e - digits + 1;
  if (digits == 1 && std::round(error / std::pow(10.0, last)) == 1) --last;  // 0.14 -> 0.14, 0.096 -> 0.10
  return last;
}

std::string interval_text(double lower, double upper, int digits) {
  if (!(upper > lower) || !std::isfinite(upper - lower)) return number(lower, 3) + "-" + number(upper, 3);
  const int last = last_digit((upper - lower) / 3.92, digits);  // a 95 % interval spans 3.92 sd
  const int decimals = std::max(0, -last);
  const double unit = std::pow(10.0, last);
  char s[96];
  std::snprintf(s, sizeof s, "%.*f-%.*f", decimals, std::round(lower / unit) * unit, decimals, std::round(upper / unit) * unit);
  return s;
}

std::string value_pm(double mean, double error, int digits) {
  if (!(error > 0) || !std::isfinite(error)) return number(mean, 4) + " (one batch: no error estimate)";
  const int last = last_digit(error, digits);
  const double unit = std::pow(10.0, last);
  const double m = std::round(mean / unit) * unit, err = std::round(error / unit) * unit;
  char s[96];
  const double magnitude = std::abs(m) > 0 ? std::abs(m) : err;
  if (magnitude >= 1e6 || magnitude < 1e-3) {  // a shared power of ten: (1.230 +- 0.045)e-07
    const int p = static_cast<int>(std::floor(std::log10(magnitude)));
    const int decimals = std::max(0, p - last);
    std::snprintf(s, sizeof s, "(%.*f ± %.*f)e%+03d", decimals, m / std::pow(10.0, p), decimals, err / std::pow(10.0, p), p);
  } else {
    const int decimals = std::max(0, -last);
    std::snprintf(s, sizeof s, "%.*f ± %.*f", decimals, m, decimals, err);
  }
  return s;
}

Shown ew_of(const study::Record& r) {
  if (!r.measured) return {};
  return {r.measured->specific_impact_energy.mean, r.measured->specific_impact_energy.stderr_};
}

Shown power_of(const study::Record& r) {
  if (!r.measured) return {};
  return {r.measured->power.mean, r.measured->power.stderr_};
}

Shown grinding_hours(const study::Record& r) {
  if (!r.predicted) return {};
  return {r.predicted->grinding_time / 3600, r.predicted->grinding_time_stderr / 3600};
}

Shown specific_energy_of(const study::Record& r) {
  if (!r.predicted || !r.measured) return {};
  const double t = r.predicted->grinding_time_stderr / r.predicted->grinding_time;
  const double p = r.measured->power.mean > 0 ? r.measured->power.stderr_ / r.measured->power.mean : 0;
  return {r.predicted->specific_energy, r.predicted->specific_energy * std::hypot(t, p)};
}

Shown throughput_of(const study::Record& r) {
  if (!r.predicted) return {};
  // Journals before throughput was recorded: powder mass over the grinding time.
  const double v = std::isfinite(r.predicted->throughput) || !r.measured
                       ? r.predicted->throughput
                       : r.measured->powder_mass / r.predicted->grinding_time * 3600;
  return {v, v * r.predicted->grinding_time_stderr / r.predicted->grinding_time};
}

std::string shown(const study::Record& r, const Shown& s) {
  if (!std::isfinite(s.value)) return "";
  return value_pm(s.value, s.error, error_digits(r.measured ? r.measured->batches : 0));
}

std::string record_name(int index) {
  std::string s = "#";  // appended, not "#" + ...: GCC 12 warns of an overlap in that (-Wrestrict, a false positive)
  s += std::to_string(index);
  return s;
}

std::string design_label(const study::Record& r) {
  const auto& d = r.design;
  // The friction where a sweep varies it: else two points of a friction sweep read alike.
  const bool friction = std::any_of(r.point.begin(), r.point.end(), [](const auto& c) { return c.variable == "friction"; });
  return number(d.ball_diameter * 1e3, 3) + " mm balls, fin " + number(d.fin_height * 1e3, 3) + " mm, J " + number(d.fill, 3) +
         ", " + number(d.speed_fraction, 3) + " Nc" + (r.rocking ? ", rocking" : "") +
         (friction ? ", friction " + number(r.friction, 3) : "");
}

Shown objective_shown(const study::Study& st, const study::Record& r) {
  switch (st.objective) {
    case study::ObjectiveKind::specific_energy: return specific_energy_of(r);
    case study::ObjectiveKind::throughput: return throughput_of(r);
    default: return grinding_hours(r);
  }
}

std::string objective_label(const study::Study& st) {
  switch (st.objective) {
    case study::ObjectiveKind::specific_energy: return "specific energy [kWh/t]";
    case study::ObjectiveKind::throughput: return "throughput [kg/h]";
    default: return "grinding time [h]";
  }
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

io::PlotSpec pareto_plot(const std::vector<study::Record>& records, const std::vector<int>& front) {
  io::PlotSpec spec = io::plot_spec("Specific energy against grinding time: the trade-off, non-dominated designs ringed",
                                    "grinding time to the target D50 [h], error bars: standard error",
                                    "specific energy = power x time / powder mass [kWh/t]");
  spec.pad = true;
  spec.colour_label = "drive power [W]";
  io::Series feasible = io::point_series("evaluated designs (colour: power)"), other = io::point_series("infeasible (over a limit)");
  other.line_colour = "#999999";
  io::Series ring = io::point_series("non-dominated (Pareto front)"), edge = io::line_series("");
  ring.point_type = 6;
  ring.point_size = 2.6;
  ring.line_colour = edge.line_colour = "black";
  edge.steps = true;
  std::map<int, const study::Record*> at;
  for (const auto& r : records) {
    if (r.status != study::Status::ok || !r.predicted || !r.measured) continue;
    at[r.index] = &r;
    const Shown t = grinding_hours(r), e = specific_energy_of(r);
    io::Series& s = optimizer::competes(r) ? feasible : other;
    s.x.push_back(t.value);
    s.y.push_back(e.value);
    s.x_error.push_back(t.error);
    s.y_error.push_back(e.error);
    if (&s == &feasible) s.colour.push_back(r.measured->power.mean);
  }
  for (int i : front) {
    const study::Record& r = *at.at(i);
    ring.x.push_back(grinding_hours(r).value);
    ring.y.push_back(specific_energy_of(r).value);
    spec.labels.push_back({ring.x.back(), ring.y.back(), record_name(i)});  // short: neighbours on the front stay apart
  }
  edge.x = ring.x;
  edge.y = ring.y;
  for (auto* s : {&feasible, &other, &edge, &ring})
    if (!s->x.empty()) spec.series.push_back(*s);
  return spec;
}

io::PlotSpec history_plot(const study::Study& st, const std::vector<study::Record>& records) {
  const bool maximised = st.objective == study::ObjectiveKind::throughput;
  io::PlotSpec spec = io::plot_spec("Objective of each evaluation, by ball size", "evaluation (journal index)",
                                    objective_label(st) + (maximised ? ", maximised" : ", minimised") +
                                        ", error bars: standard error");
  spec.pad = true;
  std::map<double, io::Series> by_size;
  io::Series confirm = io::point_series("confirmation runs (second fidelity)");
  confirm.point_type = 6;
  confirm.point_size = 2.2;
  confirm.line_colour = "black";
  io::Series so_far = io::line_series("best feasible so far");
  so_far.steps = true;
  so_far.line_colour = "black";
  std::vector<const study::Record*> sorted;
  for (const auto& r : records) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const auto* a, const auto* b) { return a->index < b->index; });
  double best = NAN;
  for (const auto* r : sorted) {
    if (r->status != study::Status::ok || !r->predicted) continue;
    const Shown v = objective_shown(st, *r);
    io::Series* s = &confirm;
    if (r->proposal.source != "confirm") {
      auto [it, added] = by_size.try_emplace(r->design.ball_diameter, io::point_series(number(r->design.ball_diameter * 1e3, 3) + " mm balls"));
      s = &it->second;
    }
    s->x.push_back(r->index);
    s->y.push_back(v.value);
    s->y_error.push_back(std::isfinite(v.error) ? v.error : 0.0);
    if (optimizer::competes(*r) && (!std::isfinite(best) || (maximised ? v.value > best : v.value < best))) best = v.value;
    if (std::isfinite(best)) {
      so_far.x.push_back(r->index);
      so_far.y.push_back(best);
    }
  }
  for (auto& [size, s] : by_size) spec.series.push_back(std::move(s));
  if (!confirm.x.empty()) spec.series.push_back(std::move(confirm));
  if (!so_far.x.empty()) spec.series.push_back(std::move(so_far));
  return spec;
}

io::PlotSpec kp_plot(const grinding::KpRelation& rel, const std::vector<KpPoint>& designs,
                     const std::vector<KpPoint>& experiments, bool illustrative) {
  io::PlotSpec spec = io::plot_spec(std::string("Grinding rate against specific impact energy: the calibration and this study's designs") +
                                        (illustrative ? " (ILLUSTRATIVE calibration)" : ""),
                                    "specific impact energy E_W [J/(kg s)], error bars: standard error",
                                    "grinding rate Kp [s^-0.5]");
  double lo = rel.fitted_min, hi = rel.fitted_max;
  for (const auto* list : {&designs, &experiments})
    for (const auto& p : *list) {
      lo = std::min(lo, p.ew - p.ew_error);
      hi = std::max(hi, p.ew + p.ew_error);
    }
  lo = std::max(0.0, lo - 0.05 * (hi - lo));
  hi += 0.05 * (hi - lo);
  // The bands are KpRelation::predict's at an E_W without error: symmetric in ln Kp for the power law.
  io::Series band = io::line_series(std::string("95 % confidence band of the mean relation (") + grinding::kp_form_name(rel.form) + ")");
  band.line = false;
  band.line_colour = "#0072b2";
  io::Series new_mill = io::line_series("95 % prediction band of a new mill (the scatter of mills included)");
  new_mill.line = false;
  new_mill.line_colour = "#56b4e9";
  io::Series fit = io::line_series(std::string("calibration: ") + grinding::kp_form_name(rel.form) + " fit");
  fit.line_colour = "#0072b2";
  for (int k = 0; k <= 100; ++k) {
    const double e = lo + (hi - lo) * k / 100;
    if (!(e > 0)) continue;  // the power law has no Kp at 0
    const grinding::KpPrediction p = rel.predict(e, 0.0);
    fit.x.push_back(e);
    fit.y.push_back(p.kp);
    for (auto [series, ends] : {std::pair{&band, p.mean_interval}, std::pair{&new_mill, p.new_mill_interval}}) {
      series->x.push_back(e);
      series->y.push_back(ends[0]);
      series->y_high.push_back(ends[1]);
    }
  }
  spec.x_shade = {rel.fitted_min, rel.fitted_max};
  spec.x_shade_title = "calibrated E_W range";
  spec.series = {band, fit};
  if (rel.scatter > 0) spec.series.insert(spec.series.begin(), new_mill);  // drawn first, under the mean's
  std::vector<std::string> groups;  // in first-seen order: experiments first
  for (const auto* list : {&experiments, &designs})
    for (const auto& p : *list)
      if (std::find(groups.begin(), groups.end(), p.group) == groups.end()) groups.push_back(p.group);
  for (const auto& g : groups) {
    io::Series s = io::point_series(g);
    for (const auto* list : {&experiments, &designs})
      for (const auto& p : *list)
        if (p.group == g) {
          s.x.push_back(p.ew);
          s.y.push_back(p.kp);
          s.x_error.push_back(p.ew_error);
          s.y_error.push_back(p.kp_error);
        }
    spec.series.push_back(std::move(s));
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
