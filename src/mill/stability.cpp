#include "mill/stability.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/contact_law.h"
#include "dem/contact_params.h"
#include "dem/restitution.h"

namespace millopt::mill {

namespace {

ContactTimescale timescale(const dem::ContactParams& p, dem::ContactLaw law, double m_eff, double r_eff, double v,
                           double radius, int spin_sharing) {
  ContactTimescale t;
  const double K = p.hertz_coefficient * std::sqrt(r_eff);
  const double zeta = p.damping_ratio;
  if (law == dem::ContactLaw::linear_voigt) {
    t.stiffness = K;
    t.frequency = std::sqrt(K / m_eff);
    t.contact_duration = dem::linear_contact_duration(zeta) / t.frequency;
    t.peak_overlap_ratio = v / t.frequency / radius;  // undamped bound
  } else {
    const double delta = std::pow(5.0 * m_eff * v * v / (4.0 * K), 0.4);  // Hertz peak overlap
    t.stiffness = 1.5 * K * std::sqrt(delta);                              // tangent stiffness there
    t.frequency = std::sqrt(t.stiffness / m_eff);
    t.contact_duration = 2.9432 * delta / v;
    t.peak_overlap_ratio = delta / radius;
  }
  t.stability_limit = damped_step_limit(zeta, t.frequency);
  // Tangential stiffness (at the peak overlap for Hertz-Mindlin) on the shared spin mode.
  const double delta = t.peak_overlap_ratio * radius;
  const double kt = law == dem::ContactLaw::linear_voigt ? dem::LinearVoigt::tangential_stiffness(p, delta, r_eff)
                                                          : dem::HertzMindlin::tangential_stiffness(p, delta, r_eff);
  t.spin_limit = spin_mode_limit(kt, m_eff, zeta, spin_sharing);
  return t;
}

}  // namespace

double damped_step_limit(double zeta, double frequency) {
  return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / frequency;
}

double spin_mode_limit(double kt, double m_eff, double zeta, int contacts) {
  const double c = 1.0 + 2.5 * contacts;
  return damped_step_limit(zeta * std::sqrt(c), std::sqrt(c * kt / m_eff));
}

StabilityReport analyse_stability(const MillScene& s) {
  StabilityReport r;
  const double radius = 0.5 * s.balls.diameter;
  const double m = std::numbers::pi / 6.0 * std::pow(s.balls.diameter, 3) * s.balls.density;
  const double shell = rpm_to_rad_per_s(s.speed_rpm) * s.pot.radius();
  r.max_impact_speed = shell + std::sqrt(2.0 * standard_gravity * s.pot.diameter);
  const auto bb = dem::make_contact_params(s.balls.material, s.balls.material, s.balls.friction, s.damping_ratio);
  const auto bw = dem::make_contact_params(s.balls.material, s.wall.material, s.wall.friction, s.damping_ratio);
  r.ball_ball = timescale(bb, s.law, 0.5 * m, 0.5 * radius, r.max_impact_speed, radius, spin_sharing_ball_contacts);
  r.ball_wall = timescale(bw, s.law, m, radius, r.max_impact_speed, radius, spin_sharing_wall_contacts);
  r.single_contact_limit = std::min(r.ball_ball.stability_limit, r.ball_wall.stability_limit);
  r.normal_limit = dense_bed_stability_factor * r.single_contact_limit;
  r.spin_limit = std::min(r.ball_ball.spin_limit, r.ball_wall.spin_limit);
  r.stability_limit = std::min(r.normal_limit, r.spin_limit);
  r.contact_duration = std::min(r.ball_ball.contact_duration, r.ball_wall.contact_duration);
  const double nu = s.balls.material.poisson_ratio;
  const double G = s.balls.material.youngs_modulus / (2.0 * (1.0 + nu));
  r.rayleigh_time = std::numbers::pi * radius * std::sqrt(s.balls.density / G) / (0.1631 * nu + 0.8766);
  r.auto_time_step = std::min({auto_stability_fraction * r.normal_limit, auto_spin_fraction * r.spin_limit,
                               r.contact_duration / auto_steps_per_contact, auto_rayleigh_fraction * r.rayleigh_time});
  r.time_step = s.run.time_step;
  r.steps_per_contact = r.contact_duration / r.time_step;
  if (r.steps_per_contact < warn_steps_per_contact)
    r.warnings.push_back("a contact lasts only " + std::to_string(r.steps_per_contact).substr(0, 4) +
                         " steps (t_c = " + std::to_string(r.contact_duration * 1e6).substr(0, 5) +
                         " us at the largest expected impact speed): contact forces are coarsely resolved; "
                         "\"auto\" would take " + std::to_string(r.auto_time_step * 1e6).substr(0, 5) + " us");
  const double overlap = std::max(r.ball_ball.peak_overlap_ratio, r.ball_wall.peak_overlap_ratio);
  r.expected_overlap_ratio = overlap;
  if (overlap > warn_overlap_ratio)
    r.warnings.push_back("the largest expected overlap is " + std::to_string(overlap * 100).substr(0, 5) +
                         " % of the ball radius: the balls are too soft for the impact speed");
  return r;
}

void resolve_auto_time_step(MillScene& s) {
  if (s.run.time_step_auto) s.run.time_step = analyse_stability(s).auto_time_step * s.run.time_step_factor;
}

CollisionTimes collision_times(const MillScene& s) {
  CollisionTimes c;
  const double radius = 0.5 * s.balls.diameter;
  const double m = std::numbers::pi / 6.0 * std::pow(s.balls.diameter, 3) * s.balls.density;
  const double shell = rpm_to_rad_per_s(s.speed_rpm) * s.pot.radius();
  // A pot at rest (a test, a settling study): the free fall across it instead.
  c.typical_impact_speed = shell > 0 ? shell : std::sqrt(2.0 * standard_gravity * s.pot.diameter);
  const auto bb = dem::make_contact_params(s.balls.material, s.balls.material, s.balls.friction, s.damping_ratio);
  const auto bw = dem::make_contact_params(s.balls.material, s.wall.material, s.wall.friction, s.damping_ratio);
  const double v = c.typical_impact_speed;
  c.contact_duration = std::max(timescale(bb, s.law, 0.5 * m, 0.5 * radius, v, radius, spin_sharing_ball_contacts).contact_duration,
                                timescale(bw, s.law, m, radius, v, radius, spin_sharing_wall_contacts).contact_duration);
  c.hold_time = s.run.collision_hold_time >= 0 ? s.run.collision_hold_time : c.contact_duration;
  c.min_normal_speed = s.run.collision_min_normal_speed >= 0 ? s.run.collision_min_normal_speed : standard_gravity * c.hold_time;
  return c;
}

CollisionRule collision_rule(const MillScene& s) {
  const CollisionTimes c = collision_times(s);
  return {std::lround(c.hold_time / s.run.time_step), c.min_normal_speed};
}

}  // namespace millopt::mill
