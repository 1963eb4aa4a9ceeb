#pragma once
// The design vector of an optimisation: ball diameter, fin height, ball filling J and N/Nc for a
// mill of given volume. A fixed variable is removed from the vector NLopt sees; a ball diameter
// chosen from market sizes is enumerated outside NLopt (which is continuous only).
#include <optional>
#include <string>
#include <vector>

#include "mill/mill_scene.h"

namespace millopt::study {

struct Variable {
  std::optional<double> fixed;  // a number in the study: not optimised
  double min = 0, max = 0;      // otherwise the bounds
  std::vector<double> values;   // discrete choices (ball_diameter only): enumerated
  bool is_free() const { return !fixed && values.empty(); }
};

struct Design {
  double ball_diameter = 0;   // [m]
  double fin_height = 0;      // [m]
  double fill = 0;            // J [-]
  double speed_fraction = 0;  // N/Nc [-]
};

struct DesignSpace {
  double volume = 0;              // pot volume [m^3]
  double length_to_diameter = 0;  // L/D
  Variable ball_diameter, fin_height, fill, speed_fraction;
  // Everything else of the scene (materials, fins count and width, rocking, run, powder):
  // diameter, length, fin height, ball diameter and count and speed are set per design.
  mill::MillScene base;
  double powder_mass_per_volume = 0;  // [kg/m^3 of pot]; 0: use base.powder_mass

  // The pot's inner diameter and length for the volume and L/D: V = pi/4 D^2 L.
  double pot_diameter() const;
  double pot_length() const { return length_to_diameter * pot_diameter(); }

  // The surrogate's dimensions: the free variables, and the ball diameter when it is a range or
  // lists more than one size (optimizer/design_coding.h).
  int surrogate_dimensions() const;
  // Names of the variables NLopt sees, in vector order.
  std::vector<std::string> free_names() const;
  std::vector<double> lower() const;
  std::vector<double> upper() const;
  std::vector<double> start() const;  // the middle of each range
  // The ball diameters to enumerate: the listed values, the fixed one, or one NaN placeholder
  // meaning "continuous, inside the vector".
  std::vector<double> ball_diameter_choices() const;

  // Vector (free variables only) plus the enumerated ball diameter -> full design.
  Design design_of(const std::vector<double>& x, double ball_diameter_choice) const;
  // The scene one evaluation simulates.
  mill::MillScene scene_of(const Design& d) const;
};

// A periodic slice given in ball diameters (a convergence table's pick, or a fidelity's
// slice_diameters) set in metres for the scene's own balls; none where it would reach the pot's
// length or the pot rocks.
void set_slice_in_diameters(mill::MillScene& scene, double slice_diameters);

}  // namespace millopt::study
