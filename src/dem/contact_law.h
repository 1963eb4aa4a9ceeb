#pragma once
// The contact laws, as small policy types the step is instantiated with, so that a scene pays
// only for the law it uses. Both share the tangential spring with its Coulomb slider
// (paper Eq. 2); they differ in how the stiffnesses depend on the overlap.
//
// Each law computes in its `real` type: double, or float through SinglePrecision<Law> (the inputs
// and outputs stay double: only the law's own arithmetic is single).
//
// Conventions: n is the unit normal pointing from the other body towards this ball, overlap > 0,
// v_rel the velocity of this ball's surface relative to the other body's at the contact point
// (so v_rel . n < 0 while approaching). The force returned acts on this ball.
#include <algorithm>
#include <cmath>

#include "dem/contact_params.h"
#include "dem/vec3.h"

namespace millopt::dem {

template <class R = double>
struct Stiffness {
  R kn;     // normal force per overlap: F_n,spring = kn * overlap  [N/m]
  R kt;     // tangential spring [N/m]
  R eta_n;  // normal dashpot [N s/m]
  R eta_t;  // tangential dashpot [N s/m]
};

// "voigt": paper Eq. 1-2 with constant K_n from Eq. 3-4, K_t from Eq. 8, eta from Eq. 9
// (eta = 2 zeta sqrt(m* K) with m* the reduced mass for ball-ball, the ball mass for ball-wall).
struct LinearVoigt {
  static constexpr ContactLaw kind = ContactLaw::linear_voigt;
  using real = double;
  template <class R>
  [[gnu::always_inline]] static Stiffness<R> stiffness(const ContactParams& p, R /*overlap*/, R m_eff, R r_eff) {
    const R kn = R(p.hertz_coefficient) * std::sqrt(r_eff);
    const R kt = kn * R(p.tangential_ratio);
    const R eta_n = R(2.0 * p.damping_ratio) * std::sqrt(m_eff * kn);
    return {kn, kt, eta_n, eta_n * R(p.linear_tangential_damping)};
  }
  template <class R>
  [[gnu::always_inline]] static R tangential_stiffness(const ContactParams& p, R /*overlap*/, R r_eff) {
    return R(p.hertz_coefficient) * std::sqrt(r_eff) * R(p.tangential_ratio);
  }
};

// "hertz-mindlin": F_n = K_n delta^(3/2) with K_n from Eq. 3-4, k_t = 8 G* sqrt(R* delta), dashpots
// 2 zeta sqrt(m* S) on the tangent stiffnesses S_n = 3/2 K_n sqrt(delta), S_t = k_t (the LIGGGHTS
// form with zeta = sqrt(5/6) |beta(e)| replaced by the exact inversion in restitution.h).
struct HertzMindlin {
  static constexpr ContactLaw kind = ContactLaw::hertz_mindlin;
  using real = double;
  template <class R>
  [[gnu::always_inline]] static Stiffness<R> stiffness(const ContactParams& p, R overlap, R m_eff, R r_eff) {
    const R a = std::sqrt(r_eff * overlap);  // contact radius
    const R kn = R(p.hertz_coefficient) * a;  // secant: K_n sqrt(delta), K_n = 4/3 E* sqrt(R*)
    const R kt = R(p.mindlin_coefficient) * a;
    const R root = std::sqrt(m_eff * a);  // 2 zeta sqrt(m* S) = factor x sqrt(m* a), S = 3/2 kn or kt
    return {kn, kt, R(p.hertz_normal_damping) * root, R(p.hertz_tangential_damping) * root};
  }
  template <class R>
  [[gnu::always_inline]] static R tangential_stiffness(const ContactParams& p, R overlap, R r_eff) {
    return R(p.mindlin_coefficient) * std::sqrt(r_eff * std::max(overlap, R(0)));
  }
};

// A law with its arithmetic in single precision (run.law_precision "single"): twice the lanes per
// vector instruction for the square roots and divisions that bound the law. The state, the
// separations and the overlap, and every sum over contacts stay double. A contact's force and
// spring then differ from double by up to about 1e-6 of their terms (float's unit rounding is
// 6e-8, compounded through the law; tests/dem/single_precision_test.cpp bounds it), far below a
// finite run's statistical error (bench/README.md, "Single precision in the law").
template <class Law>
struct SinglePrecision : Law {
  using real = float;
};

template <class R = double>
struct ContactForce {
  Bare3<R> force;       // total force on this ball [N]
  Bare3<R> tangential;  // its tangential part [N] (for the torque)
  R normal;             // normal magnitude after the no-tension clamp [N]
  bool clamped;         // the dashpot would have pulled: force set to zero
  R dissipated;         // energy the dashpots, the slider and the clamp remove in this step [J]
  R dissipated_normal;  // its normal part: the normal dashpot and the clamp [J]
};

// One contact: normal spring-dashpot without tension, tangential spring-dashpot on the
// accumulated displacement `spring` (u_t + r phi of Eq. 2), rotated into the current tangent
// plane, capped by the Coulomb slider. Updates `spring` in place. Written without branches
// (selects only) so that a loop over contacts vectorises. R: the arithmetic's type.
template <class Law, class R = double>
[[gnu::always_inline]] inline ContactForce<R> contact_force(const ContactParams& p, const Bare3<R>& n, R overlap,
                                                            const Bare3<R>& v_rel, R m_eff, R r_eff, R dt, Bare3<R>& spring) {
  const Stiffness<R> s = Law::stiffness(p, overlap, m_eff, r_eff);
  const R vn = dot(v_rel, n);
  const R fn_elastic = s.kn * overlap;
  R fn = fn_elastic - s.eta_n * vn;
  const bool clamped = fn < R(0);
  fn = clamped ? R(0) : fn;
  // Losses, for the energy balance. The forces act over the step with the full-step velocity,
  // which the pair loop does not have yet: it is estimated from the half-step one with this
  // contact's own force (the second half kick; relative tangential acceleration 7/2 F_t / m* for
  // spheres, translation plus rotation). Without that correction the losses would be overstated
  // by about zeta w dt (25 % at 8 steps per contact, measured).
  // Normal: the work of the force beyond its elastic part, (F_el - F_n) v_n dt; with the clamp
  // the elastic energy released while separating is lost too.
  const R half_dt_per_mass = R(0.5) * dt / m_eff;  // one division for both loss terms
  const R dissipated_normal = (fn_elastic - fn) * (vn + half_dt_per_mass * fn) * dt;
  R dissipated = dissipated_normal;

  const Bare3<R> vt = v_rel - vn * n;
  // Rotate the stored displacement into the current tangent plane, keeping its length.
  const R len2 = dot(spring, spring);
  spring = spring - dot(spring, n) * n;
  const R new2 = dot(spring, spring);
  spring = (new2 > R(0) ? std::sqrt(len2 / (new2 > R(0) ? new2 : R(1))) : R(1)) * spring;
  // Stored energy with the previous step's stiffness (overlap then: overlap + v_n dt), so that the
  // stored energies telescope over a contact even where the stiffness follows the overlap.
  const R stored_before = R(0.5) * Law::tangential_stiffness(p, overlap + vn * dt, r_eff) * len2;
  spring = spring + dt * vt;
  Bare3<R> ft = -s.kt * spring - s.eta_t * vt;
  const R ft2 = dot(ft, ft);
  const R cap = R(p.friction) * fn;
  // Sliding: the slider carries mu F_n and the spring is reset to match it.
  const bool sliding = ft2 > cap * cap;
  ft = (sliding ? cap / std::sqrt(sliding ? ft2 : R(1)) : R(1)) * ft;
  const R reset = s.kt > R(0) ? R(-1) / (s.kt > R(0) ? s.kt : R(1)) : R(0);
  spring.x = sliding ? reset * ft.x : spring.x;
  spring.y = sliding ? reset * ft.y : spring.y;
  spring.z = sliding ? reset * ft.z : spring.z;
  // Tangential: the work done on the contact less the change of the spring's stored energy.
  dissipated += -(dot(ft, vt) + R(3.5) * half_dt_per_mass * dot(ft, ft)) * dt - (R(0.5) * s.kt * dot(spring, spring) - stored_before);
  return {fn * n + ft, ft, fn, clamped, dissipated, dissipated_normal};
}

}  // namespace millopt::dem
