#include "study/sweep.h"

#include <cstdio>
#include <stdexcept>

namespace millopt::study {

const char* sweep_variable_name(SweepVariable v) {
  switch (v) {
    case SweepVariable::ball_diameter: return "ball_diameter";
    case SweepVariable::fin_height: return "fin_height";
    case SweepVariable::fill: return "fill";
    case SweepVariable::speed_fraction: return "speed_fraction";
    case SweepVariable::friction: return "friction";
    case SweepVariable::motion: return "motion";
  }
  return "?";
}

const char* sweep_variable_unit(SweepVariable v) {
  switch (v) {
    case SweepVariable::ball_diameter:
    case SweepVariable::fin_height: return "m";
    default: return "-";
  }
}

std::string SweepAxis::label(double value) const {
  if (variable == SweepVariable::motion) return value > 0.5 ? "rocking" : "tumbling";
  char s[32];
  std::snprintf(s, sizeof s, "%g", value);
  return s;
}

std::vector<std::vector<double>> Sweep::points() const {
  std::vector<std::vector<double>> out;
  if (axes.empty()) return out;
  std::vector<std::size_t> at(axes.size(), 0);  // an odometer, the first axis turning fastest
  for (;;) {
    std::vector<double> p;
    for (std::size_t a = 0; a < axes.size(); ++a) p.push_back(axes[a].values[at[a]]);
    out.push_back(std::move(p));
    std::size_t a = 0;
    while (a < axes.size() && ++at[a] == axes[a].values.size()) at[a++] = 0;
    if (a == axes.size()) return out;
  }
}

PointScene scene_of_point(const DesignSpace& space, const Design& fixed, const Sweep& sweep,
                          const std::vector<double>& point) {
  if (point.size() != sweep.axes.size()) throw std::invalid_argument("sweep point of the wrong size");
  Design d = fixed;
  double friction = -1;
  int motion = -1;
  for (std::size_t k = 0; k < point.size(); ++k) {
    const double v = point[k];
    switch (sweep.axes[k].variable) {
      case SweepVariable::ball_diameter: d.ball_diameter = v; break;
      case SweepVariable::fin_height: d.fin_height = v; break;
      case SweepVariable::fill: d.fill = v; break;
      case SweepVariable::speed_fraction: d.speed_fraction = v; break;
      case SweepVariable::friction: friction = v; break;
      case SweepVariable::motion: motion = v > 0.5 ? 1 : 0; break;
    }
  }
  PointScene p{d, space.scene_of(d)};
  if (friction >= 0) p.scene.balls.friction = p.scene.wall.friction = friction;
  if (motion == 0) p.scene.rocking.reset();
  // A slice the target error picked is in the convergence table's ball diameters, as an
  // optimisation's exploration applies it (scene_at): 8 diameters of 15 mm balls are not 8 of 30 mm.
  if (p.scene.run.periodic_slice_diameters > 0) set_slice_in_diameters(p.scene, p.scene.run.periodic_slice_diameters);
  return p;
}

}  // namespace millopt::study
