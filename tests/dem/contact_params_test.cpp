#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact_params.h"

namespace millopt::dem {
namespace {

TEST(ContactParams, HertzCoefficientFromPaperEquations3To7) {
  const ElasticMaterial m{3.5e8, 0.23};
  const ContactParams p = make_contact_params(m, m, 0.8, 1.0);
  // Eq. 5: delta = (1 - nu^2)/(E pi); Eq. 3: K = 4/(3 pi) / (2 delta) sqrt(R*)
  const double delta = (1 - 0.23 * 0.23) / (3.5e8 * M_PI);
  EXPECT_NEAR(p.hertz_coefficient, 4.0 / (3.0 * M_PI) / (2 * delta), 1e-6 * p.hertz_coefficient);
  // 15 mm balls: R* = 3.75 mm, K_n = 1.5087e7 (N/m for the linear reading).
  EXPECT_NEAR(p.hertz_coefficient * std::sqrt(0.00375), 1.5087e7, 0.0005e7);
  EXPECT_NEAR(p.tangential_ratio, 1.0 / 2.46, 1e-12);  // Eq. 8
  // Mindlin: 8 G*, G* = E / (4 (2 - nu)(1 + nu)) for identical materials.
  EXPECT_NEAR(p.mindlin_coefficient, 8 * 3.5e8 / (4 * (2 - 0.23) * 1.23), 1e-3);
}

TEST(ContactParams, RejectsNonPhysicalMaterials) {
  const ElasticMaterial good{3.5e8, 0.23};
  EXPECT_THROW(make_contact_params({0.0, 0.23}, good, 0.8, 1.0), std::invalid_argument);
  EXPECT_THROW(make_contact_params({-1.0, 0.23}, good, 0.8, 1.0), std::invalid_argument);
  EXPECT_THROW(make_contact_params({1e8, 0.6}, good, 0.8, 1.0), std::invalid_argument);
  EXPECT_THROW(make_contact_params(good, good, -0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(make_contact_params(good, good, 0.8, NAN), std::invalid_argument);
  EXPECT_THROW(damping_ratio_for_restitution(ContactLaw::linear_voigt, 0.0), std::invalid_argument);
  EXPECT_THROW(damping_ratio_for_restitution(ContactLaw::linear_voigt, 1.5), std::invalid_argument);
}

TEST(ContactParams, RestitutionInversionIsMonotone) {
  double previous = -1;
  for (double e : {0.95, 0.7, 0.4, 0.135, 0.05, 0.01}) {
    const double z = damping_ratio_for_restitution(ContactLaw::linear_voigt, e);
    EXPECT_GT(z, previous);
    previous = z;
  }
  EXPECT_NEAR(damping_ratio_for_restitution(ContactLaw::linear_voigt, std::exp(-2.0)), 1.0, 1e-9);
}

}  // namespace
}  // namespace millopt::dem
