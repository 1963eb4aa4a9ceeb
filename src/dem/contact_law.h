#pragma once
// The contact laws, as small policy types the step is instantiated with, so that a scene pays
// only for the law it uses. Both share the tangential spring with its Coulomb slider
// (paper Eq. 2); they differ in how the stiffnesses depend on the overlap.
//
// Conventions: n is the unit normal pointing from the other body towards this ball, overlap > 0,
// v_rel the velocity of this ball's surface relative to the other body's at the contact point
// (so v_rel . n < 0 while approaching). The force returned acts on this ball.
#include <algorithm>
#include <cmath>

#include "dem/contact_params.h"
#include "dem/vec3.h"

namespace millopt::dem {

struct Stiffness {
  double kn;     // normal force per overlap: F_n,spring = kn * overlap  [N/m]
  double kt;     // tangential spring [N/m]
  double eta_n;  // normal dashpot [N s/m]
  double eta_t;  // tangential dashpot [N s/m]
};

// "voigt": paper Eq. 1-2 with constant K_n from Eq. 3-4, K_t from Eq. 8, eta from Eq. 9
// (eta = 2 zeta sqrt(m* K) with m* the reduced mass for ball-ball, the ball mass for ball-wall).
struct LinearVoigt {
  static constexpr ContactLaw kind = ContactLaw::linear_voigt;
  [[gnu::always_inline]] static Stiffness stiffness(const ContactParams& p, double /*overlap*/, double m_eff,
                                                    double r_eff) {
    const double kn = p.hertz_coefficient * std::sqrt(r_eff);
    const double kt = kn * p.tangential_ratio;
    const double eta_n = 2.0 * p.damping_ratio * std::sqrt(m_eff * kn);
    return {kn, kt, eta_n, eta_n * p.linear_tangential_damping};
  }
  static double tangential_stiffness(const ContactParams& p, double /*overlap*/, double r_eff) {
    return p.hertz_coefficient * std::sqrt(r_eff) * p.tangential_ratio;
  }
};

// "hertz-mindlin": F_n = K_n delta^(3/2) with K_n from Eq. 3-4, k_t = 8 G* sqrt(R* delta), dashpots
// 2 zeta sqrt(m* S) on the tangent stiffnesses S_n = 3/2 K_n sqrt(delta), S_t = k_t (the LIGGGHTS
// form with zeta = sqrt(5/6) |beta(e)| replaced by the exact inversion in restitution.h).
struct HertzMindlin {
  static constexpr ContactLaw kind = ContactLaw::hertz_mindlin;
  [[gnu::always_inline]] static Stiffness stiffness(const ContactParams& p, double overlap, double m_eff,
                                                    double r_eff) {
    const double a = std::sqrt(r_eff * overlap);  // contact radius
    const double kn = p.hertz_coefficient * a;  // secant: K_n sqrt(delta), K_n = 4/3 E* sqrt(R*)
    const double kt = p.mindlin_coefficient * a;
    const double root = std::sqrt(m_eff * a);  // 2 zeta sqrt(m* S) = factor x sqrt(m* a), S = 3/2 kn or kt
    return {kn, kt, p.hertz_normal_damping * root, p.hertz_tangential_damping * root};
  }
  static double tangential_stiffness(const ContactParams& p, double overlap, double r_eff) {
    return p.mindlin_coefficient * std::sqrt(r_eff * std::max(overlap, 0.0));
  }
};

struct ContactForce {
  Plain3 force;        // total force on this ball [N]
  Plain3 tangential;   // its tangential part [N] (for the torque)
  double normal;       // normal magnitude after the no-tension clamp [N]
  bool clamped;        // the dashpot would have pulled: force set to zero
  double dissipated;   // energy the dashpots, the slider and the clamp remove in this step [J]
};

// One contact: normal spring-dashpot without tension, tangential spring-dashpot on the
// accumulated displacement `spring` (u_t + r phi of Eq. 2), rotated into the current tangent
// plane, capped by the Coulomb slider. Updates `spring` in place. Written without branches
// (selects only) so that a loop over contacts vectorises.
template <class Law>
[[gnu::always_inline]] inline ContactForce contact_force(const ContactParams& p, const Plain3& n, double overlap, const Plain3& v_rel,
                                                         double m_eff, double r_eff, double dt, Plain3& spring) {
  const Stiffness s = Law::stiffness(p, overlap, m_eff, r_eff);
  const double vn = dot(v_rel, n);
  const double fn_elastic = s.kn * overlap;
  double fn = fn_elastic - s.eta_n * vn;
  const bool clamped = fn < 0.0;
  fn = clamped ? 0.0 : fn;
  // Losses, for the energy balance. The forces act over the step with the full-step velocity,
  // which the pair loop does not have yet: it is estimated from the half-step one with this
  // contact's own force (the second half kick; relative tangential acceleration 7/2 F_t / m* for
  // spheres, translation plus rotation). Without that correction the losses would be overstated
  // by about zeta w dt (25 % at 8 steps per contact, measured).
  // Normal: the work of the force beyond its elastic part, (F_el - F_n) v_n dt; with the clamp
  // the elastic energy released while separating is lost too.
  const double half_dt_per_mass = 0.5 * dt / m_eff;  // one division for both loss terms
  double dissipated = (fn_elastic - fn) * (vn + half_dt_per_mass * fn) * dt;

  const Plain3 vt = v_rel - vn * n;
  // Rotate the stored displacement into the current tangent plane, keeping its length.
  const double len2 = dot(spring, spring);
  spring = spring - dot(spring, n) * n;
  const double new2 = dot(spring, spring);
  spring = (new2 > 0.0 ? std::sqrt(len2 / (new2 > 0.0 ? new2 : 1.0)) : 1.0) * spring;
  // Stored energy with the previous step's stiffness (overlap then: overlap + v_n dt), so that the
  // stored energies telescope over a contact even where the stiffness follows the overlap.
  const double stored_before = 0.5 * Law::tangential_stiffness(p, overlap + vn * dt, r_eff) * len2;
  spring = spring + dt * vt;
  Plain3 ft = -s.kt * spring - s.eta_t * vt;
  const double ft2 = dot(ft, ft);
  const double cap = p.friction * fn;
  // Sliding: the slider carries mu F_n and the spring is reset to match it.
  const bool sliding = ft2 > cap * cap;
  ft = (sliding ? cap / std::sqrt(sliding ? ft2 : 1.0) : 1.0) * ft;
  const double reset = s.kt > 0.0 ? -1.0 / (s.kt > 0.0 ? s.kt : 1.0) : 0.0;
  spring.x = sliding ? reset * ft.x : spring.x;
  spring.y = sliding ? reset * ft.y : spring.y;
  spring.z = sliding ? reset * ft.z : spring.z;
  // Tangential: the work done on the contact less the change of the spring's stored energy.
  dissipated += -(dot(ft, vt) + 3.5 * half_dt_per_mass * dot(ft, ft)) * dt - (0.5 * s.kt * dot(spring, spring) - stored_before);
  return {fn * n + ft, ft, fn, clamped, dissipated};
}

}  // namespace millopt::dem
