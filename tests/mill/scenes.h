#pragma once
// Small mill scenes for the tests, built directly (no JSON).
#include "mill/mill_scene.h"
#include "mill/stability.h"

namespace millopt::mill::testing {

// A 12 cm lab pot with 10 mm balls of Table 1 density and friction, softer than Table 1.
inline MillScene lab_scene(int balls, double fraction_of_critical, bool fins) {
  MillScene s;
  s.pot.diameter = 0.12;
  s.pot.length = 0.05;
  if (fins) s.pot.fins = {3, 0.010, 0.006};
  s.speed_rpm = fraction_of_critical * critical_speed_rpm(s.pot.diameter);
  s.balls.diameter = 0.010;
  s.balls.count = balls;
  s.powder_mass = 0.1;
  // Softer than Table 1 (1e7 Pa) so that steps of about 9 us are within the spin limit.
  s.balls.material.youngs_modulus = 1e7;
  s.wall.material.youngs_modulus = 1e7;
  s.run.settle_time = 0.2;
  s.run.warmup_revolutions = 0.5;
  s.run.sample_revolutions = 2;
  s.run.time_step = 1e-5;
  s.run.time_step = analyse_stability(s).auto_time_step;  // "auto"
  return s;
}

// A 12 cm lab pot of length `length` with three 8 x 6 mm fins and `balls` Table 1 balls of 10 mm
// (the paper's materials), 0.8 Nc, 50 g of powder; run settings left to the caller.
inline MillScene table1_fin_pot(double length, int balls) {
  MillScene s;
  s.pot = {0.12, length, {3, 0.008, 0.006}};
  s.speed_rpm = 0.8 * critical_speed_rpm(0.12);
  s.balls.diameter = 0.010;
  s.balls.count = balls;
  s.powder_mass = 0.05;
  return s;
}

}  // namespace millopt::mill::testing
