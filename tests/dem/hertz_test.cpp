// Undamped Hertz impacts against Hertz theory: peak overlap and contact duration.
#include <gtest/gtest.h>

#include "scenes.h"

namespace millopt::dem {
namespace {
using testing::impact;

// Hertz: m* v^2 / 2 = 2/5 K delta_max^(5/2), t_c = 2.9432 delta_max / v (Johnson, Contact Mechanics, 11.2)
template <class Law>
void check_peak_overlap_and_duration() {
  const ContactParams params = make_contact_params(testing::table1_material(), testing::table1_material(), 0.0, 0.0);
  const double m = 4.0 / 3.0 * M_PI * std::pow(testing::ball_radius, 3) * testing::table1_density;
  for (bool wall : {false, true}) {
    const double m_eff = wall ? m : m / 2, r_eff = wall ? testing::ball_radius : testing::ball_radius / 2;
    const double K = params.hertz_coefficient * std::sqrt(r_eff);
    for (double v : {0.1, 1.0, 5.0}) {
      const double delta_max = std::pow(5.0 * m_eff * v * v / (4.0 * K), 0.4);
      const double t_c = 2.9432 * delta_max / v;
      for (double steps : {50.0, 400.0}) {
        const auto r = impact<Law>(params, v, t_c / steps, wall);
        EXPECT_NEAR(r.max_overlap / delta_max, 1.0, 2.0 / steps) << "v " << v << " wall " << wall;
        EXPECT_NEAR(r.contact_time / t_c, 1.0, 2.0 / steps) << "v " << v << " wall " << wall;
        EXPECT_NEAR(r.restitution, 1.0, 1e-3) << "elastic impact";
      }
    }
  }
}

TEST(Hertz, PeakOverlapAndDurationMatchTheory) { check_peak_overlap_and_duration<HertzMindlin>(); }
TEST(Hertz, PeakOverlapAndDurationMatchTheorySinglePrecision) {
  check_peak_overlap_and_duration<SinglePrecision<HertzMindlin>>();
}

TEST(Hertz, LinearLawDurationIsHalfPeriod) {
  // The linear reading of Eq. 1 (K from Eq. 3 taken as N/m): t_c = pi sqrt(m*/K), independent of v.
  const ContactParams params = make_contact_params(testing::table1_material(), testing::table1_material(), 0.0, 0.0);
  const double m = 4.0 / 3.0 * M_PI * std::pow(testing::ball_radius, 3) * testing::table1_density;
  const double t_c = M_PI * std::sqrt(m / 2 / (params.hertz_coefficient * std::sqrt(testing::ball_radius / 2)));
  // The paper's 15 mm balls with Table 1 properties: about 45 us, so dt = 10 us gives 4-5 steps.
  EXPECT_NEAR(t_c, 44.7e-6, 0.5e-6);
  for (double v : {0.1, 2.0}) {
    const auto r = impact<LinearVoigt>(params, v, t_c / 400, false);
    EXPECT_NEAR(r.contact_time / t_c, 1.0, 0.01);
  }
}

}  // namespace
}  // namespace millopt::dem
