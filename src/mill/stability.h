#pragma once
// Time scales of a scene's contacts, computed before the run: how large a step the explicit
// integration can take, how many steps resolve a contact, and the step "auto" picks.
//
//   stability limit  velocity Verlet on one damped contact: dt < 2 (sqrt(1 + zeta^2) - zeta) / w,
//                    w = sqrt(k / m*), k the linear K or the Hertz tangent stiffness at the
//                    largest expected overlap. A dense bed is less stable than one contact (several
//                    springs and dashpots act on a ball): measured on a settled bed of 500 Table 1
//                    balls with critical damping, stable at 0.76 and unstable at 0.85 of the
//                    single-contact limit; the bed limit used here is 0.7 of it.
//   contact time     at the largest expected impact speed, the shell speed plus free fall across
//                    the pot: linear law until the force returns to zero, Hertz law undamped.
//   spin limit       the tangential springs and dashpots of several contacts act on one ball's
//                    spin: a tangential force F moves the contact point by (1/m* + r^2/I) F =
//                    3.5 F / m* per contact, and n contacts sharing the spin make that 1 + 2.5 n.
//                    The mode of mass m* / (1 + 2.5 n) with the contacts' k_t and eta_t is damped
//                    beyond critical (zeta sqrt(1 + 2.5 n)), and its explicit limit is the tightest:
//                    n = 3 for a ball wedged against two walls and a neighbour (shell and end
//                    plate, or a fin), n = 2 for ball-ball. For one contact (n = 1, a ball on a
//                    floor) the limit is sharp in the DEM: stable at 0.97 and unstable at 1.03 of
//                    it, linear and Hertz laws (tests/mill/stability_test.cpp). n = 3 is on the
//                    safe side: a ball in a corner of three walls has a stiffest mode of 7.5 k_t/m,
//                    not 8.5. In a 60-ball lab pot of 10 mm Table 1 balls (limit 1.83 us) wedged
//                    balls pumped energy at 1.95 and 2.14 us (E_W 4x too large), none at 1.7 us;
//                    that wedging is chaotic and does not happen in every run.
//   Rayleigh time    pi r sqrt(rho / G) / (0.1631 nu + 0.8766), the shear-wave time of a ball.
//   "auto"           min(0.5 x bed limit, 0.8 x spin limit, contact time / 8, 0.2 x Rayleigh time).
#include <string>
#include <vector>

#include "mill/mill_scene.h"

namespace millopt::mill {

inline constexpr double dense_bed_stability_factor = 0.7;
inline constexpr double auto_stability_fraction = 0.5;
inline constexpr double auto_spin_fraction = 0.8;
inline constexpr int spin_sharing_wall_contacts = 3;
inline constexpr int spin_sharing_ball_contacts = 2;
inline constexpr double auto_steps_per_contact = 8.0;
inline constexpr double auto_rayleigh_fraction = 0.2;
inline constexpr double warn_steps_per_contact = 8.0;
// Overlap relative to the ball radius: expected (before the run) above `warn` gives a warning,
// above `refuse` a refusal; measured (during the run) above `warn` a warning, above `stop` stops it.
inline constexpr double warn_overlap_ratio = 0.05;
inline constexpr double refuse_overlap_ratio = 0.2;
inline constexpr double stop_overlap_ratio = 0.3;
// Distance a ball moves in one step relative to its radius: above these, contacts are resolved
// in too few steps (warning) or can be stepped over (stop).
inline constexpr double warn_step_travel = 0.05;
inline constexpr double stop_step_travel = 0.5;
// Energy balance residual relative to the pot's work (mill_run.h): warning, stop.
inline constexpr double warn_energy_error = 0.1;
inline constexpr double stop_energy_error = 0.5;

struct ContactTimescale {
  double stiffness = 0;           // k [N/m]
  double frequency = 0;           // w = sqrt(k/m*) [rad/s]
  double stability_limit = 0;     // single contact [s]
  double spin_limit = 0;          // the spin mode of several contacts on one ball [s]
  double contact_duration = 0;    // [s]
  double peak_overlap_ratio = 0;  // at the largest expected impact speed, overlap / radius
};

struct StabilityReport {
  double max_impact_speed = 0;   // [m/s]
  ContactTimescale ball_ball, ball_wall;
  double single_contact_limit = 0;  // the smaller of the two [s]
  double normal_limit = 0;          // dense-bed limit of the normal springs [s]
  double spin_limit = 0;            // the smaller of the two contacts' [s]
  double stability_limit = 0;       // the smaller of the dense-bed and the spin limit [s]
  double contact_duration = 0;      // the shorter of the two [s]
  double rayleigh_time = 0;         // [s]
  double auto_time_step = 0;        // [s]
  double time_step = 0;             // the scene's [s]
  double steps_per_contact = 0;
  double expected_overlap_ratio = 0;  // the larger of ball-ball and ball-wall
  bool beyond_limit() const { return time_step > stability_limit; }
  bool too_soft() const { return expected_overlap_ratio > refuse_overlap_ratio; }
  std::vector<std::string> warnings;
};

// Velocity Verlet on a spring-dashpot of frequency w and damping ratio zeta is stable for
// dt < 2 (sqrt(1 + zeta^2) - zeta) / w [s].
double damped_step_limit(double zeta, double frequency);
// The step limit of the spin mode of a ball held by `contacts` tangential springs k_t [N/m] with
// dashpots of damping ratio zeta on the reduced mass m_eff [kg] (see the spin limit above) [s].
double spin_mode_limit(double kt, double m_eff, double zeta, int contacts);

StabilityReport analyse_stability(const MillScene& scene);

// For a scene with run.time_step_auto: sets run.time_step to the "auto" step times
// run.time_step_factor. Leaves an explicit step alone.
void resolve_auto_time_step(MillScene& scene);

// The collision rule of "full_once" (impact_ledger.h), derived per scene (docs/physics.md, "E_W:
// which speed Eq. 10 counts"): the hold time is the longer of the ball-ball and ball-wall
// contact durations at a typical impact speed (the shell speed; the linear law's duration does
// not depend on it), the threshold the normal speed gravity gives in the hold time. Explicit
// run.collision_hold_time and run.collision_min_normal_speed (>= 0) replace them.
struct CollisionTimes {
  double typical_impact_speed = 0;  // [m/s]
  double contact_duration = 0;      // [s], the longer of the two at that speed
  double hold_time = 0;             // [s]
  double min_normal_speed = 0;      // [m/s]
};
CollisionTimes collision_times(const MillScene& scene);
// The same in steps of run.time_step.
CollisionRule collision_rule(const MillScene& scene);

}  // namespace millopt::mill
