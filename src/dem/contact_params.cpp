#include "dem/contact_params.h"

#include <cmath>
#include <stdexcept>

#include "dem/restitution.h"

namespace millopt::dem {

const char* contact_law_name(ContactLaw law) {
  switch (law) {
    case ContactLaw::linear_voigt: return "voigt";
    case ContactLaw::hertz_mindlin: return "hertz-mindlin";
  }
  return "?";
}

const char* law_precision_name(LawPrecision precision) {
  return precision == LawPrecision::single_precision ? "single" : "double";
}

namespace {
void check_material(const ElasticMaterial& m) {
  if (!(m.youngs_modulus > 0.0) || !std::isfinite(m.youngs_modulus))
    throw std::invalid_argument("Young's modulus must be positive and finite, in Pa");
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio <= 0.5))
    throw std::invalid_argument("Poisson's ratio must lie in (-1, 0.5]");
}
// paper Eq. 5-7: delta = (1 - nu^2) / (E pi)
double compliance(const ElasticMaterial& m) {
  return (1.0 - m.poisson_ratio * m.poisson_ratio) / (m.youngs_modulus * M_PI);
}
// 1 / G* of Mindlin's tangential stiffness: sum of 2 (2 - nu)(1 + nu) / E.
double shear_compliance(const ElasticMaterial& m) {
  return 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus;
}
}  // namespace

ContactParams make_contact_params(const ElasticMaterial& a, const ElasticMaterial& b, double friction,
                                  double damping_ratio) {
  check_material(a);
  check_material(b);
  if (!(friction >= 0.0) || !std::isfinite(friction))
    throw std::invalid_argument("friction coefficient must be non-negative and finite");
  if (!(damping_ratio >= 0.0) || !std::isfinite(damping_ratio))
    throw std::invalid_argument("damping ratio must be non-negative and finite");
  ContactParams p;
  // paper Eq. 3-4: K_n = 4/(3 pi) * 1/(delta_i + delta_j) * sqrt(R*)
  p.hertz_coefficient = 4.0 / (3.0 * M_PI) / (compliance(a) + compliance(b));
  p.mindlin_coefficient = 8.0 / (shear_compliance(a) + shear_compliance(b));
  p.tangential_ratio = 1.0 / (2.0 * (1.0 + a.poisson_ratio));  // paper Eq. 8
  p.damping_ratio = damping_ratio;
  p.friction = friction;
  p.linear_tangential_damping = std::sqrt(p.tangential_ratio);
  p.hertz_normal_damping = 2.0 * damping_ratio * std::sqrt(1.5 * p.hertz_coefficient);
  p.hertz_tangential_damping = 2.0 * damping_ratio * std::sqrt(p.mindlin_coefficient);
  return p;
}

double damping_ratio_for_restitution(ContactLaw law, double restitution) {
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw std::invalid_argument("coefficient of restitution must lie in (0, 1]");
  if (restitution == 1.0) return 0.0;
  auto e_of = [law](double zeta) {
    return law == ContactLaw::linear_voigt ? linear_restitution(zeta) : hertz_restitution(zeta);
  };
  // e(zeta) decreases monotonically; bracket then bisect.
  double lo = 0.0, hi = 1.0;
  while (e_of(hi) > restitution) {
    hi *= 2.0;
    if (hi > 1e6) throw std::invalid_argument("coefficient of restitution too small to reach");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (e_of(mid) > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace millopt::dem
