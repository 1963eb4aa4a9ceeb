#include "report/surrogate_maps.h"

#include <cmath>
#include <map>

#include "optimizer/design_coding.h"
#include "optimizer/gaussian_process.h"
#include "optimizer/recommendation.h"
#include "optimizer/training_data.h"

namespace millopt::report {

namespace {

struct Axis {
  const char* name;
  double study::Design::*field;
  const study::Variable study::DesignSpace::*variable;
  const char* label;
  double scale;  // shown = value x scale
};
constexpr Axis axes[] = {{"fin_height", &study::Design::fin_height, &study::DesignSpace::fin_height, "fin height [mm]", 1e3},
                         {"speed_fraction", &study::Design::speed_fraction, &study::DesignSpace::speed_fraction, "N/Nc [-]", 1.0},
                         {"fill", &study::Design::fill, &study::DesignSpace::fill, "ball filling J [-]", 1.0}};

struct Model {
  optimizer::DesignCoding coding;
  std::optional<optimizer::GaussianProcess> gp;
};

std::optional<optimizer::GaussianProcess> fit(const optimizer::DesignCoding& coding, const study::Study& st,
                                              const std::vector<study::Record>& records, optimizer::Response response) {
  const auto d = optimizer::training_data(coding, st, records, response);
  if (d.observed < 3) return std::nullopt;
  optimizer::GpFitSettings s;
  s.seed = st.optimizer.seed;
  s.shared_without = coding.ball_levels().empty() ? -1 : coding.ball_dimension();
  return optimizer::GaussianProcess(d.X, d.y, d.noise, optimizer::GaussianProcess::fit(d.X, d.y, d.noise, s));
}

// The objective in the units the report shows (grinding time in hours).
double shown(const study::Study& st, double objective) {
  return st.objective == study::ObjectiveKind::grinding_time || st.objective == study::ObjectiveKind::pareto ? objective / 3600
                                                                                                             : objective;
}
std::string shown_label(const study::Study& st) {
  switch (st.objective) {
    case study::ObjectiveKind::grinding_time:
    case study::ObjectiveKind::pareto: return "grinding time [h]";
    case study::ObjectiveKind::specific_energy: return "specific energy [kWh/t]";
    case study::ObjectiveKind::throughput: return "throughput [kg/h]";
  }
  return "";
}

// The best design of each ball size by the posterior (the records of that size ranked).
std::map<double, const study::Record*> best_per_size(const study::Study& st, const std::vector<study::Record>& records) {
  std::map<int, const study::Record*> at;
  for (const auto& r : records) at[r.index] = &r;
  std::map<double, const study::Record*> best;
  for (const auto& d : optimizer::recommend(st, records, st.optimizer.seed).ranking) {
    const study::Record* r = at.at(d.index);
    if (!best.count(r->design.ball_diameter)) best[r->design.ball_diameter] = r;
  }
  return best;
}

}  // namespace

void add_surrogate_maps(ReportDocument& doc, Figures& fig, const study::Study& st, const std::vector<study::Record>& explored) {
  std::vector<const Axis*> free;
  for (const auto& a : axes)
    if ((st.space.*a.variable).is_free()) free.push_back(&a);
  doc.heading("What the surrogate learned: ball size and fin height");
  if (free.size() < 2) {
    doc.paragraph("Fewer than two of fin height, N/Nc and J are free in this study: no maps.");
    return;
  }
  const optimizer::DesignCoding coding(st.space);
  const auto objective = fit(coding, st, explored, optimizer::Response::objective);
  const auto impact = fit(coding, st, explored, optimizer::Response::impact_energy);
  if (!objective || !impact) {
    doc.paragraph("Fewer than three evaluations with a prediction: no maps yet.");
    return;
  }
  const Axis &ax = *free[0], &ay = *free[1];
  const Axis* held = free.size() > 2 ? free[2] : nullptr;
  doc.paragraph(std::string("Posterior of Gaussian processes fitted to the ") + std::to_string(explored.size()) +
                " exploration records, the kernel and noise of the optimiser's: mean and standard deviation over " +
                ax.label + " and " + ay.label + (held ? std::string(", ") + held->label + " at each size's best design" : "") +
                ". Points: the evaluated designs of that size (every value of the variable held).");
  const int n = 31;
  const double x0 = (st.space.*ax.variable).min, x1 = (st.space.*ax.variable).max;
  const double y0 = (st.space.*ay.variable).min, y1 = (st.space.*ay.variable).max;
  for (const auto& [size, best] : best_per_size(st, explored)) {
    const std::string mm = number(size * 1e3, 3) + " mm balls";
    io::Series maps[4];
    for (auto& m : maps) m.image = true;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        study::Design d = best->design;
        d.*ax.field = x0 + (x1 - x0) * i / (n - 1);
        d.*ay.field = y0 + (y1 - y0) * j / (n - 1);
        const Eigen::VectorXd u = coding.encode(d);
        const auto po = objective->predict(u), pe = impact->predict(u);
        const double values[4] = {shown(st, optimizer::objective_of_rate(st, po.mean)), 100 * std::sqrt(po.variance) / std::abs(po.mean),
                                  pe.mean, std::sqrt(pe.variance)};
        for (int k = 0; k < 4; ++k) {
          maps[k].x.push_back(d.*ax.field * ax.scale);
          maps[k].y.push_back(d.*ay.field * ay.scale);
          maps[k].colour.push_back(values[k]);
        }
      }
    io::Series evaluated = io::point_series("evaluated designs of this size");
    evaluated.line_colour = "black";
    for (const auto& r : explored)
      if (r.design.ball_diameter == size) {
        evaluated.x.push_back(r.design.*ax.field * ax.scale);
        evaluated.y.push_back(r.design.*ay.field * ay.scale);
      }
    const std::string where = held ? ", " + std::string(held->label).substr(0, std::string(held->label).find(" [")) + " " +
                                         number(best->design.*held->field * held->scale, 3)
                                   : "";
    const char* titles[4] = {"posterior mean", "posterior standard deviation (relative)", "E_W posterior mean",
                             "E_W posterior standard deviation"};
    const std::string units[4] = {shown_label(st), "standard deviation / mean [%]", "E_W [J/(kg s)]", "standard deviation of E_W [J/(kg s)]"};
    const char* files[4] = {"objective_mean", "objective_sd", "ew_mean", "ew_sd"};
    for (int k = 0; k < 4; ++k) {
      io::PlotSpec spec = io::plot_spec(mm + where + ": " + (k < 2 ? shown_label(st).substr(0, shown_label(st).find(" [")) + ", " : std::string()) +
                                            titles[k],
                                        ax.label, ay.label);
      spec.colour_label = units[k];
      spec.series = {maps[k], evaluated};
      doc.figure(fig.draw("map_" + std::string(files[k]) + "_" + number(size * 1e3, 3) + "mm", spec), spec.title);
    }
  }
}

void add_ball_size_tradeoff(ReportDocument& doc, Figures& fig, const study::Study& st, const std::vector<study::Record>& explored) {
  const auto best = best_per_size(st, explored);
  if (best.size() < 2) return;
  doc.heading("E_W and grinding time against ball size, each at its best design");
  io::PlotSpec ew = io::plot_spec("E_W at each ball size's best design (by posterior mean)", "ball diameter [mm]",
                                  "E_W [J/(kg s)], error bars: standard error");
  io::PlotSpec time = io::plot_spec("Grinding time at each ball size's best design (by posterior mean)", "ball diameter [mm]",
                                    "grinding time to the target D50 [h], error bars: standard error");
  ew.pad = time.pad = true;
  io::Series e = io::point_series("measured at the design"), t = io::point_series("predicted from the measured E_W");
  e.connect = t.connect = true;
  std::vector<std::vector<std::string>> rows;
  for (const auto& [size, r] : best) {
    e.x.push_back(size * 1e3);
    e.y.push_back(r->measured->specific_impact_energy.mean);
    e.y_error.push_back(r->measured->specific_impact_energy.stderr_);
    t.x.push_back(size * 1e3);
    t.y.push_back(r->predicted->grinding_time / 3600);
    t.y_error.push_back(r->predicted->grinding_time_stderr / 3600);
    rows.push_back({number(size * 1e3, 3), number(r->design.fin_height * 1e3, 3), number(r->design.fill, 3),
                    number(r->design.speed_fraction, 3), shown(*r, ew_of(*r)),
                    shown(*r, grinding_hours(*r)), shown(*r, power_of(*r)),
                    record_name(r->index)});
  }
  ew.series = {e};
  time.series = {t};
  doc.figure(fig.draw("ew_vs_ball_size", ew), ew.title);
  doc.figure(fig.draw("time_vs_ball_size", time), time.title);
  doc.table({"ball [mm]", "fin [mm]", "J", "N/Nc", "E_W [J/(kg s)]", "grinding time [h]", "power [W]", "record"}, rows);
}

}  // namespace millopt::report
