// Objectives of one evaluation: E_W -> Kp -> Eq. 12 -> time, energy, throughput.
#include <gtest/gtest.h>

#include <cmath>

#include "study/study.h"

namespace millopt::study {
namespace {

TEST(Study, ObjectivesFromSpecificImpactEnergy) {
  Study s;
  s.grinding = {40e-6, 10e-6, 0.135};
  s.relation = grinding::fit_kp_relation({10, 20, 40}, {0.01, 0.02, 0.04}, grinding::KpForm::proportional);
  const Objectives o = objectives_of(s, 30.0, 1.0, 200.0, 10.0);
  EXPECT_NEAR(o.kp, 0.03, 1e-12);
  EXPECT_NEAR(o.kp_stderr, 0.001, 1e-9);  // slope 1e-3 x 1.0; the exact fit adds nothing
  const double t = std::pow(std::log((40e-6 - 5.4e-6) / (10e-6 - 5.4e-6)) / 0.03, 2);
  EXPECT_NEAR(o.grinding_time, t, 1e-9 * t);
  EXPECT_NEAR(o.grinding_time_stderr, 2 * t / 30, 1e-9 * t);
  EXPECT_NEAR(o.specific_energy, 200 * t / 10 / 3600, 1e-9);  // kWh/t = kJ/kg / 3.6
  EXPECT_NEAR(o.throughput, 10 / t * 3600, 1e-9);
  s.objective = ObjectiveKind::throughput;
  EXPECT_LT(objective_value(s, o), 0) << "throughput is maximised";
  s.grinding.target_d50 = 5e-6;
  EXPECT_THROW(objectives_of(s, 30.0, 1.0, 200.0, 10.0), grinding::UnreachableTarget);
}

// The grinding time's two 95 % intervals, against Eq. 12 in closed form at the ends of Kp's
// intervals worked out here from the relation's covariance and scatter (normal quantile: no
// degrees of freedom recorded).
TEST(Study, GrindingTimeIntervalsOfTheMeanRelationAndOfANewMill) {
  Study s;
  s.grinding = {40e-6, 10e-6, 0.135};
  const double d_l = 0.135 * 40e-6, log_ratio = std::log((40e-6 - d_l) / (10e-6 - d_l));
  const auto time_at = [&](double kp) { return std::pow(log_ratio / kp, 2); };
  grinding::KpRelation& r = s.relation;
  r.form = grinding::KpForm::linear;
  r.a = 1e-3, r.b = 5e-3;
  r.set_covariance(4e-10, -2e-9, 2e-8);
  r.scatter = 4e-3;
  r.degrees_of_freedom = 0;
  const double e = 20, e_se = 0.5, kp = 1e-3 * e + 5e-3;
  const double mean_var = e * e * 4e-10 + 2 * e * -2e-9 + 2e-8 + 1e-6 * e_se * e_se;
  const double h_mean = 1.959963984540054 * std::sqrt(mean_var);
  const double h_new = 1.959963984540054 * std::sqrt(mean_var + 16e-6);
  Objectives o = objectives_of(s, e, e_se, 200.0, 10.0);
  EXPECT_NEAR(o.kp_stderr, std::sqrt(mean_var), 1e-12);
  EXPECT_NEAR(o.grinding_time, time_at(kp), 1e-9 * time_at(kp));
  EXPECT_NEAR(o.grinding_time_mean95[0], time_at(kp + h_mean), 1e-9 * time_at(kp));
  EXPECT_NEAR(o.grinding_time_mean95[1], time_at(kp - h_mean), 1e-9 * time_at(kp));
  EXPECT_NEAR(o.grinding_time_new_mill95[0], time_at(kp + h_new), 1e-9 * time_at(kp));
  EXPECT_NEAR(o.grinding_time_new_mill95[1], time_at(kp - h_new), 1e-9 * time_at(kp));
  // Without a scatter of mills the new mill's interval is the mean relation's.
  r.scatter = 0;
  o = objectives_of(s, e, e_se, 200.0, 10.0);
  EXPECT_DOUBLE_EQ(o.grinding_time_new_mill95[1], o.grinding_time_mean95[1]);
  // Where a new mill's Kp interval reaches 0 its time has no upper bound; the mean's stays finite.
  r.scatter = 4e-3;
  o = objectives_of(s, 2.0, 0.0, 200.0, 10.0);  // Kp 0.007 against 1.96 x 0.004
  EXPECT_TRUE(std::isinf(o.grinding_time_new_mill95[1]));
  EXPECT_TRUE(std::isfinite(o.grinding_time_mean95[1]));
  EXPECT_GT(o.grinding_time_new_mill95[0], 0);
  // The power law's intervals are symmetric in ln Kp, so (t ~ Kp^-2) geometric about the time.
  r.form = grinding::KpForm::power_law;
  r.a = 1e-3, r.b = 1.0;
  r.set_covariance(1e-3, 0, 1e-4);
  r.scatter = 0.1;
  o = objectives_of(s, e, e_se, 200.0, 10.0);
  for (const auto& v : {o.grinding_time_mean95, o.grinding_time_new_mill95})
    EXPECT_NEAR(std::sqrt(v[0] * v[1]), o.grinding_time, 1e-9 * o.grinding_time);
  const double ln_new = 1.959963984540054 * std::sqrt(1e-3 + std::log(e) * std::log(e) * 1e-4 + std::pow(e_se / e, 2) + 0.01);
  EXPECT_NEAR(o.grinding_time_new_mill95[1] / o.grinding_time, std::exp(2 * ln_new), 1e-9);
}

}  // namespace
}  // namespace millopt::study
