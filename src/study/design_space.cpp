#include "study/design_space.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mill/filling.h"

namespace millopt::study {

namespace {
struct Slot {
  const char* name;
  const Variable DesignSpace::*variable;
  double Design::*field;
};
// Vector order of the free variables; ball_diameter first when it is continuous.
constexpr Slot slots[] = {{"ball_diameter", &DesignSpace::ball_diameter, &Design::ball_diameter},
                          {"fin_height", &DesignSpace::fin_height, &Design::fin_height},
                          {"fill", &DesignSpace::fill, &Design::fill},
                          {"speed_fraction", &DesignSpace::speed_fraction, &Design::speed_fraction}};
}  // namespace

double DesignSpace::pot_diameter() const {
  return std::cbrt(4.0 * volume / (std::numbers::pi * length_to_diameter));
}

int DesignSpace::surrogate_dimensions() const {
  int d = 0;
  for (const auto& s : slots)
    if ((this->*s.variable).is_free()) ++d;
  if (ball_diameter.values.size() > 1) ++d;
  return d;
}

std::vector<std::string> DesignSpace::free_names() const {
  std::vector<std::string> n;
  for (const auto& s : slots)
    if ((this->*s.variable).is_free()) n.push_back(s.name);
  return n;
}

std::vector<double> DesignSpace::lower() const {
  std::vector<double> v;
  for (const auto& s : slots)
    if ((this->*s.variable).is_free()) v.push_back((this->*s.variable).min);
  return v;
}

std::vector<double> DesignSpace::upper() const {
  std::vector<double> v;
  for (const auto& s : slots)
    if ((this->*s.variable).is_free()) v.push_back((this->*s.variable).max);
  return v;
}

std::vector<double> DesignSpace::start() const {
  std::vector<double> v;
  for (const auto& s : slots)
    if ((this->*s.variable).is_free()) v.push_back(0.5 * ((this->*s.variable).min + (this->*s.variable).max));
  return v;
}

std::vector<double> DesignSpace::ball_diameter_choices() const {
  if (!ball_diameter.values.empty()) return ball_diameter.values;
  if (ball_diameter.fixed) return {*ball_diameter.fixed};
  return {NAN};
}

Design DesignSpace::design_of(const std::vector<double>& x, double ball_diameter_choice) const {
  Design d;
  std::size_t k = 0;
  for (const auto& s : slots) {
    const Variable& v = this->*s.variable;
    if (v.is_free()) {
      if (k >= x.size()) throw std::invalid_argument("design vector too short");
      d.*s.field = x[k++];
    } else if (v.fixed) {
      d.*s.field = *v.fixed;
    }
  }
  if (k != x.size()) throw std::invalid_argument("design vector too long");
  if (!ball_diameter.is_free()) d.ball_diameter = ball_diameter_choice;
  return d;
}

mill::MillScene DesignSpace::scene_of(const Design& d) const {
  mill::MillScene s = base;
  s.pot.diameter = pot_diameter();
  s.pot.length = pot_length();
  s.pot.fins.height = d.fin_height;
  s.balls.diameter = d.ball_diameter;
  s.balls.count = mill::ball_count_for_fill(s.pot, d.ball_diameter, d.fill, s.balls.bed_porosity);
  s.speed_rpm = d.speed_fraction * mill::critical_speed_rpm(s.pot.diameter);
  if (powder_mass_per_volume > 0) s.powder_mass = powder_mass_per_volume * volume;
  return s;
}

void set_slice_in_diameters(mill::MillScene& scene, double slice_diameters) {
  const double slice = slice_diameters * scene.balls.diameter;
  scene.run.periodic_slice = slice < scene.pot.length && !scene.rocking ? slice : 0.0;
}

}  // namespace millopt::study
