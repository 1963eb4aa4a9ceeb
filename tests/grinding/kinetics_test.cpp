// Paper Eq. 12 and the fits: synthetic curves from known Kp and D_l are recovered.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grinding/kinetics.h"
#include "grinding/kp_relation.h"

namespace millopt::grinding {
namespace {

GrindingCurve synthetic(double kp, double d0, double dl, double noise, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const GrindingCurveModel m{d0, dl, kp};
  GrindingCurve c;
  for (double t : {0.0, 300.0, 600.0, 1200.0, 1800.0, 3600.0, 5400.0, 7200.0, 10800.0}) {
    c.time.push_back(t);
    c.d50.push_back(t == 0 ? d0 : m.d50_at(t) + noise * n(rng));  // absolute noise [m]
  }
  return c;
}

TEST(Kinetics, Equation12AndTimeToTarget) {
  const GrindingCurveModel m{40e-6, 0.135 * 40e-6, 0.02};
  EXPECT_DOUBLE_EQ(m.d50_at(0), 40e-6);
  EXPECT_NEAR(m.d50_at(1e12), 0.135 * 40e-6, 1e-12);
  // Closed form: t = [ln((D0 - Dl)/(Dt - Dl)) / Kp]^2
  const double target = 10e-6;
  const double t = std::pow(std::log((40e-6 - 5.4e-6) / (target - 5.4e-6)) / 0.02, 2);
  EXPECT_NEAR(m.time_to(target), t, 1e-9 * t);
  EXPECT_NEAR(m.d50_at(m.time_to(target)), target, 1e-15);
  EXPECT_THROW(m.time_to(5.4e-6), UnreachableTarget);
  EXPECT_THROW(m.time_to(3e-6), UnreachableTarget);
  EXPECT_THROW(m.time_to(50e-6), UnreachableTarget);
}

TEST(Kinetics, UnitConversionFromPerRootMinute) {
  // Kp t^0.5 is dimensionless: Kp [min^-0.5] sqrt(t / 60 s) = Kp' [s^-0.5] sqrt(t).
  const double kp_min = 0.3;
  const double kp_s = kp_per_root_minute_to_per_root_second(kp_min);
  EXPECT_NEAR(kp_s * std::sqrt(3600.0), kp_min * std::sqrt(60.0), 1e-12);
}

TEST(Kinetics, FitRecoversKpExactlyWithoutNoise) {
  const auto c = synthetic(0.021, 40e-6, 0.135 * 40e-6, 0.0, 1);
  const KpFit f = fit_grinding_rate(c, 0.135);
  EXPECT_NEAR(f.grinding_rate, 0.021, 1e-12);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  const KpFit g = fit_grinding_rate(c, 0.3, true);  // wrong start for D_l: fitted back
  EXPECT_NEAR(g.grinding_rate, 0.021, 1e-8);
  EXPECT_NEAR(g.limit_d50, 0.135 * 40e-6, 1e-12);
}

TEST(Kinetics, NoisyFitsCoverTheTrueKpAtTheStatedRate) {
  // 0.5 um noise on D50: the 95 % interval must contain the true Kp in about 95 % of 400 trials.
  int covered = 0, covered_dl = 0;
  for (std::uint32_t seed = 0; seed < 400; ++seed) {
    const auto c = synthetic(0.021, 40e-6, 5.4e-6, 0.5e-6, seed);
    const KpFit f = fit_grinding_rate(c, 0.135);
    covered += f.ci95_low <= 0.021 && 0.021 <= f.ci95_high;
    const KpFit g = fit_grinding_rate(c, 0.135, true);
    covered_dl += g.ci95_low <= 0.021 && 0.021 <= g.ci95_high;
  }
  EXPECT_NEAR(covered / 400.0, 0.95, 0.04);
  EXPECT_NEAR(covered_dl / 400.0, 0.95, 0.05);
}

TEST(Kinetics, BadCurvesAreRefused) {
  auto good = synthetic(0.02, 40e-6, 5.4e-6, 0.0, 1);
  auto bad = good;
  bad.time = {0, 600};
  bad.d50 = {40e-6, 30e-6};
  EXPECT_THROW(fit_grinding_rate(bad, 0.135), std::invalid_argument);  // too few points
  bad = good;
  bad.time[3] = bad.time[2];
  EXPECT_THROW(fit_grinding_rate(bad, 0.135), std::invalid_argument);  // non-increasing
  bad = good;
  bad.d50[2] = -1e-6;
  EXPECT_THROW(fit_grinding_rate(bad, 0.135), std::invalid_argument);  // non-positive
  bad = good;
  bad.d50[2] = 45e-6;
  EXPECT_THROW(fit_grinding_rate(bad, 0.135), std::invalid_argument);  // above D0
  bad = good;
  bad.d50[5] = 5e-6;
  EXPECT_THROW(fit_grinding_rate(bad, 0.135), std::invalid_argument);  // below D_l
}

TEST(KpRelation, EachFormRecoversKnownCoefficients) {
  const std::vector<double> e = {5, 10, 20, 40, 80};
  std::vector<double> prop, lin, pow_;
  for (double x : e) {
    prop.push_back(1.5e-3 * x);
    lin.push_back(1.2e-3 * x + 4e-3);
    pow_.push_back(2e-3 * std::pow(x, 0.7));
  }
  const KpRelation p = fit_kp_relation(e, prop, KpForm::proportional);
  EXPECT_NEAR(p.a, 1.5e-3, 1e-15);
  const KpRelation l = fit_kp_relation(e, lin, KpForm::linear);
  EXPECT_NEAR(l.a, 1.2e-3, 1e-14);
  EXPECT_NEAR(l.b, 4e-3, 1e-13);
  const KpRelation w = fit_kp_relation(e, pow_, KpForm::power_law);
  EXPECT_NEAR(w.a, 2e-3, 1e-12);
  EXPECT_NEAR(w.b, 0.7, 1e-12);
  EXPECT_NEAR(w.kp(30), 2e-3 * std::pow(30, 0.7), 1e-12);
  EXPECT_EQ(w.range_of(30), KpRelation::Range::inside);
  EXPECT_EQ(w.range_of(100), KpRelation::Range::extrapolated);
  EXPECT_EQ(w.range_of(1000), KpRelation::Range::far_outside);
  EXPECT_THROW(fit_kp_relation({5}, {0.01}, KpForm::proportional), std::invalid_argument);
  EXPECT_THROW(fit_kp_relation({5, 6}, {0.01, 0.02}, KpForm::linear), std::invalid_argument);
  EXPECT_THROW(fit_kp_relation({5, -6, 7}, {0.01, 0.02, 0.03}, KpForm::linear), std::invalid_argument);
}

TEST(KpRelation, NoisyProportionalFitCoversTheTrueSlope) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.05);  // sd of Kp = 1.2e-3
  int covered = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<double> e = {5, 10, 20, 40, 80, 120}, kp;
    for (double x : e) kp.push_back(1.5e-3 * x + 1.5e-3 * 40 * 0.4 * n(rng));  // constant-variance noise
    const KpRelation r = fit_kp_relation(e, kp, KpForm::proportional);
    covered += r.a_ci95[0] <= 1.5e-3 && 1.5e-3 <= r.a_ci95[1];
  }
  EXPECT_NEAR(covered / 400.0, 0.95, 0.04);
}

}  // namespace
}  // namespace millopt::grinding
