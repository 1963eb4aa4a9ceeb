#pragma once
// Contact parameters for one pair of surfaces (ball-ball or ball-wall), derived once at set-up
// from the materials. The contact laws (contact_law.h) read these; they never see materials.
#include <string>

namespace millopt::dem {

struct ElasticMaterial {
  double youngs_modulus = 3.5e8;  // E [Pa] (paper Table 1)
  double poisson_ratio = 0.23;    // nu [-] (paper Table 1)
};

enum class ContactLaw {
  linear_voigt,   // "voigt": paper Eq. 1-2, linear spring with K_n from Eq. 3-4 taken as N/m
  hertz_mindlin,  // "hertz-mindlin": F_n ~ delta^(3/2), Mindlin tangential stiffness
};
const char* contact_law_name(ContactLaw law);

// The arithmetic of the contact law ("double" or "single", run.law_precision); see
// SinglePrecision in contact_law.h.
enum class LawPrecision { double_precision, single_precision };
const char* law_precision_name(LawPrecision precision);
inline LawPrecision other_precision(LawPrecision p) {
  return p == LawPrecision::single_precision ? LawPrecision::double_precision : LawPrecision::single_precision;
}

struct ContactParams {
  // K_n = hertz_coefficient * sqrt(R*) (paper Eq. 3-7: 4/3 E*, with 1/(pi (delta_i + delta_j)) = E*).
  // Linear law: K_n in N/m. Hertz law: F_n = K_n delta^(3/2), K_n in N/m^1.5.
  double hertz_coefficient = 0.0;   // [Pa]
  double mindlin_coefficient = 0.0; // 8 G* [Pa]; Hertz law: k_t = 8 G* sqrt(R* delta)
  double tangential_ratio = 0.0;    // K_t / K_n for the linear law, 1/(2(1+nu)) (paper Eq. 8)
  double damping_ratio = 1.0;       // zeta: eta = 2 zeta sqrt(m* k) (paper Eq. 9 is zeta = 1)
  double friction = 0.8;            // Coulomb slider mu (paper Eq. 2)
  // Derived once, so that a contact takes one square root for both dashpots:
  // linear: eta_n = 2 zeta sqrt(m* K_n), eta_t = eta_n sqrt(K_t / K_n);
  // Hertz:  eta_n = 2 zeta sqrt(3/2 K_n) sqrt(m* a), eta_t = 2 zeta sqrt(8 G*) sqrt(m* a), a = sqrt(R* delta).
  double linear_tangential_damping = 0.0;  // sqrt(tangential_ratio) [-]
  double hertz_normal_damping = 0.0;       // 2 zeta sqrt(3/2 hertz_coefficient) [Pa^0.5]
  double hertz_tangential_damping = 0.0;   // 2 zeta sqrt(mindlin_coefficient) [Pa^0.5]
};

// Builds the pair parameters from two elastic materials. `tangential_poisson` is the nu used in
// paper Eq. 8 (the ball's: the paper gives one nu for balls and wall). Throws
// std::invalid_argument for a non-positive modulus, nu outside (-1, 0.5], a negative friction or
// a damping ratio that is negative or not finite.
ContactParams make_contact_params(const ElasticMaterial& a, const ElasticMaterial& b, double friction,
                                  double damping_ratio);

// Damping ratio that gives the requested coefficient of normal restitution e in (0, 1] for the law,
// with the contact ending when the normal force returns to zero (see restitution.h).
double damping_ratio_for_restitution(ContactLaw law, double restitution);

}  // namespace millopt::dem
