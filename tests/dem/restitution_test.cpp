// Normal restitution of the damped laws against closed-form and requested values, ball-ball and
// ball-wall, at three time steps.
#include <gtest/gtest.h>

#include "dem/restitution.h"
#include "scenes.h"

namespace millopt::dem {
namespace {
using testing::impact;
using testing::table1_material;

TEST(Restitution, CriticalDampingClosedForm) {
  // paper Eq. 9 (zeta = 1): delta(t) = v t e^{-w t}, the force vanishes at w t = 2, e = e^-2.
  EXPECT_NEAR(linear_restitution(1.0), std::exp(-2.0), 1e-15);
  EXPECT_DOUBLE_EQ(linear_restitution(0.0), 1.0);
  // Continuity across the branches of the closed form.
  EXPECT_NEAR(linear_restitution(1.0 - 1e-7), linear_restitution(1.0), 1e-6);
  EXPECT_NEAR(linear_restitution(1.0 + 1e-7), linear_restitution(1.0), 1e-6);
  // Light damping approaches the overlap-zero result exp(-pi zeta) from above.
  EXPECT_NEAR(linear_restitution(0.01), std::exp(-M_PI * 0.01), 3e-3);
  EXPECT_GT(linear_restitution(0.01), std::exp(-M_PI * 0.01));
}

struct Case {
  double zeta;
  bool wall;
};

class LinearRestitution : public ::testing::TestWithParam<Case> {};

TEST_P(LinearRestitution, MatchesClosedFormAtThreeTimeSteps) {
  const Case c = GetParam();
  const ContactParams params = make_contact_params(table1_material(), table1_material(), 0.8, c.zeta);
  const double expected = linear_restitution(c.zeta);
  const double m = 4.0 / 3.0 * M_PI * std::pow(testing::ball_radius, 3) * testing::table1_density;
  const double m_eff = c.wall ? m : m / 2;
  const double r_eff = c.wall ? testing::ball_radius : testing::ball_radius / 2;
  const double period = 2 * M_PI * std::sqrt(m_eff / (params.hertz_coefficient * std::sqrt(r_eff)));
  // The contact starts at a random phase within a step, a first-order error of random sign; the
  // mean over eight onset phases converges as 1/steps (measured: |error| ~ 0.56 zeta / steps).
  double previous_error = INFINITY;
  for (double steps_per_period : {40.0, 160.0, 640.0}) {
    double mean = 0;
    for (int k = 0; k < 8; ++k) {
      const auto r = impact<LinearVoigt>(params, 1.0, period / steps_per_period, c.wall, (k + 0.5) / 8);
      mean += r.restitution / 8;
      EXPECT_EQ(r.collisions, 1);
    }
    const double error = std::abs(mean - expected);
    EXPECT_LT(error, 0.8 / steps_per_period) << "zeta " << c.zeta << " steps/period " << steps_per_period;
    EXPECT_LT(error, previous_error / 2.5) << "first-order convergence, zeta " << c.zeta;
    previous_error = error;
  }
}

INSTANTIATE_TEST_SUITE_P(Zeta, LinearRestitution,
                         ::testing::Values(Case{0.05, false}, Case{0.3, false}, Case{1.0, false}, Case{2.0, false},
                                           Case{0.05, true}, Case{0.3, true}, Case{1.0, true}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return std::string(param_info.param.wall ? "wall_" : "pair_") + "zeta" +
                                  std::to_string(static_cast<int>(param_info.param.zeta * 100));
                         });

template <template <class> class Precision>
void check_requested_restitution() {
  using Voigt = Precision<LinearVoigt>;
  using Hertz = Precision<HertzMindlin>;
  for (double e : {0.2, 0.5, 0.9}) {
    for (bool wall : {false, true}) {
      const double zl = damping_ratio_for_restitution(ContactLaw::linear_voigt, e);
      const ContactParams pl = make_contact_params(table1_material(), table1_material(), 0.8, zl);
      EXPECT_NEAR(impact<Voigt>(pl, 1.0, 2e-7, wall).restitution, e, 0.01) << "voigt e=" << e;
      const double zh = damping_ratio_for_restitution(ContactLaw::hertz_mindlin, e);
      const ContactParams ph = make_contact_params(table1_material(), table1_material(), 0.8, zh);
      // Hertz damping scales so that e does not depend on the impact speed.
      for (double v : {0.2, 3.0})
        EXPECT_NEAR(impact<Hertz>(ph, v, 2e-7, wall).restitution, e, 0.01) << "hertz e=" << e << " v=" << v;
    }
  }
}

template <class Law>
using DoublePrecision = Law;

TEST(Restitution, RequestedRestitutionIsReproduced) { check_requested_restitution<DoublePrecision>(); }
TEST(Restitution, RequestedRestitutionIsReproducedSinglePrecision) { check_requested_restitution<SinglePrecision>(); }

}  // namespace
}  // namespace millopt::dem
