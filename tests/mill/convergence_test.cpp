// The fidelity ladder cut from batch records: rung means and errors, deviations from the axis
// references, and the cheapest fidelity for a target error.
#include <gtest/gtest.h>

#include <cmath>

#include "mill/convergence.h"

namespace millopt::mill {
namespace {

// Batches whose E_W decays from a spin-up transient towards 10, with power 100 W and +-1 noise.
MillResult synthetic_run(int batches, double offset, double batch_wall_time) {
  MillResult r;
  r.presample_wall_time = 5.0;
  for (int b = 0; b < batches; ++b) {
    BatchRecord rec{};
    rec.specific_impact_energy = 10.0 + offset + 4.0 * std::exp(-2.0 * b) + (b % 2 ? 0.1 : -0.1);
    rec.power = 100.0 + offset + (b % 2 ? 1.0 : -1.0);
    rec.wall_time = batch_wall_time;
    r.batches.push_back(rec);
  }
  return r;
}

// Batches [first, first + n) of r, shifted by `offset` in E_W and power, each taking
// `batch_wall_time`: a run of 1 warm-up and n samples (its warm-up discarded) that differs from r
// by the offset alone.
MillResult batches_of(const MillResult& r, int first, int n, double offset, double batch_wall_time) {
  MillResult out;
  out.presample_wall_time = r.presample_wall_time;
  for (int b = first; b < first + n; ++b) {
    BatchRecord rec = r.batches[static_cast<std::size_t>(b)];
    rec.specific_impact_energy += offset;
    rec.power += offset;
    rec.wall_time = batch_wall_time;
    out.batches.push_back(rec);
  }
  return out;
}

TEST(Convergence, RungsAreCutFromTheBatches) {
  const MillResult sampling = synthetic_run(10, 0.0, 2.0);
  // Time-step runs hold only their 2 sampled batches: run_mill discarded the warm-up.
  const std::vector<std::pair<double, MillResult>> steps{{0.5e-6, synthetic_run(2, 0.2, 4.0)},
                                                         {0.25e-6, synthetic_run(2, 0.0, 8.0)}};
  const auto rungs = ladder(sampling, 1e-6, steps);
  ASSERT_EQ(rungs.size(), 12u + 3u);
  EXPECT_NEAR(rungs[13].specific_impact_energy.mean, 0.5 * (steps[0].second.batches[0].specific_impact_energy +
                                                            steps[0].second.batches[1].specific_impact_energy), 1e-12);
  EXPECT_NEAR(rungs[13].wall_time, 5.0 + 2 * 4.0, 1e-12);
  // warm-up 2, 8 samples: the reference of the sampling axis.
  const Rung& ref = rungs[11];
  EXPECT_TRUE(ref.reference);
  EXPECT_EQ(ref.warmup_revolutions, 2);
  EXPECT_EQ(ref.sample_revolutions, 8);
  double mean = 0;
  for (int b = 2; b < 10; ++b) mean += sampling.batches[b].specific_impact_energy / 8;
  EXPECT_NEAR(ref.specific_impact_energy.mean, mean, 1e-12);
  EXPECT_NEAR(ref.wall_time, 5.0 + 10 * 2.0, 1e-12);
  // No warm-up, one sample: the transient shows as a deviation; no standard error.
  const Rung& first = rungs[0];
  EXPECT_EQ(first.sample_revolutions, 1);
  EXPECT_EQ(first.specific_impact_energy.stderr_, 0.0);
  EXPECT_NEAR(first.energy_deviation, sampling.batches[0].specific_impact_energy - mean, 1e-12);
  EXPECT_NEAR(first.wall_time, 5.0 + 2.0, 1e-12);
  // Time-step axis: auto/4 is the reference, auto/2 deviates by the offset.
  EXPECT_TRUE(rungs[14].reference);
  EXPECT_NEAR(rungs[13].power_deviation, 0.2, 1e-9);
  EXPECT_NEAR(rungs[13].power_relative_error, std::max(0.2, rungs[13].power.stderr_) / rungs[14].power.mean, 1e-12);
}

TEST(Convergence, ARunTooShortForTheLadderIsRefused) {
  EXPECT_THROW(ladder(synthetic_run(5, 0.0, 1.0), 1e-6, {}), std::logic_error);
}

TEST(Convergence, CheapestFidelityMeetsTheTarget) {
  const MillResult sampling = synthetic_run(10, 0.0, 2.0);
  const std::vector<std::pair<double, MillResult>> steps{{0.5e-6, synthetic_run(2, 0.0, 4.0)},
                                                         {0.25e-6, synthetic_run(2, 0.0, 8.0)}};
  const auto rungs = ladder(sampling, 1e-6, steps);
  const auto loose = cheapest_meeting(rungs, 0.5);
  ASSERT_TRUE(loose.has_value());
  EXPECT_LE(loose->relative_error, 0.5);
  // The cheapest of all: no warm-up, 2 samples, the full auto step.
  EXPECT_EQ(loose->warmup_revolutions, 0);
  EXPECT_EQ(loose->sample_revolutions, 2);
  EXPECT_EQ(loose->time_step_factor, 1.0);
  const auto tight = cheapest_meeting(rungs, 0.01);
  ASSERT_TRUE(tight.has_value());
  EXPECT_LE(tight->relative_error, 0.01);
  EXPECT_GT(tight->wall_time, loose->wall_time);
  EXPECT_FALSE(cheapest_meeting(rungs, 1e-6).has_value()) << "the noise bounds what any rung can meet";
}

// The precision axis: the sampling run's 1 + 2 rung in the scene's precision and one run in the
// other, with the law in double as the reference whichever the scene runs.
TEST(Convergence, PrecisionAxisTakesDoubleAsItsReference) {
  using dem::LawPrecision;
  const MillResult sampling = synthetic_run(10, 0.0, 2.0);
  const std::vector<std::pair<double, MillResult>> steps{{0.5e-6, synthetic_run(2, 0.0, 4.0)},
                                                         {0.25e-6, synthetic_run(2, 0.0, 8.0)}};
  const MillResult other = batches_of(sampling, 1, 2, 0.3, 1.5);
  for (LawPrecision own : {LawPrecision::double_precision, LawPrecision::single_precision}) {
    const auto rungs = ladder(sampling, 1e-6, steps, {}, own, &other);
    ASSERT_EQ(rungs.size(), 12u + 3u + 2u);
    for (std::size_t k = 0; k < 15; ++k) EXPECT_EQ(rungs[k].law_precision, own) << "rung " << k;
    const Rung &cut = rungs[15], &run = rungs[16];
    EXPECT_EQ(cut.axis, "law_precision");
    EXPECT_EQ(cut.law_precision, own);
    EXPECT_EQ(run.law_precision, dem::other_precision(own));
    const Rung& in_double = own == LawPrecision::double_precision ? cut : run;
    const Rung& in_single = own == LawPrecision::double_precision ? run : cut;
    EXPECT_TRUE(in_double.reference);
    EXPECT_FALSE(in_single.reference);
    // The other run is the sampling run's batches offset by 0.3.
    const double sign = own == LawPrecision::double_precision ? 1.0 : -1.0;
    EXPECT_NEAR(in_single.power_deviation, sign * 0.3, 1e-9);
    EXPECT_NEAR(in_single.energy_deviation, sign * 0.3, 1e-9);
    EXPECT_NEAR(run.wall_time, 5.0 + 2 * 1.5, 1e-12);
    EXPECT_NEAR(cut.wall_time, 5.0 + 3 * 2.0, 1e-12) << "the warm-up and two samples of the sampling run";
  }
}

TEST(Convergence, CheapestFidelityTakesSinglePrecisionWhereItsErrorFits) {
  using dem::LawPrecision;
  const MillResult sampling = synthetic_run(10, 0.0, 2.0);
  const std::vector<std::pair<double, MillResult>> steps{{0.5e-6, synthetic_run(2, 0.0, 4.0)},
                                                         {0.25e-6, synthetic_run(2, 0.0, 8.0)}};
  // Single precision 0.8x the wall time of double's 1 + 2 rung (11 s).
  const MillResult close = batches_of(sampling, 1, 2, 0.01, 0.5 * (0.8 * 11.0 - 5.0));
  const auto near = cheapest_meeting(ladder(sampling, 1e-6, steps, {}, LawPrecision::double_precision, &close), 0.5);
  ASSERT_TRUE(near.has_value());
  EXPECT_EQ(near->law_precision, LawPrecision::single_precision);
  const auto without = cheapest_meeting(ladder(sampling, 1e-6, steps), 0.5);
  ASSERT_TRUE(without.has_value());
  EXPECT_EQ(without->law_precision, LawPrecision::double_precision) << "no precision axis: the table's own";
  EXPECT_NEAR(near->wall_time, 0.8 * without->wall_time, 1e-9);
  // Far off (10 % in power, 10 % in E_W): a 5 % target must keep double.
  const MillResult far = batches_of(sampling, 1, 2, 10.0, 0.5 * (0.8 * 11.0 - 5.0));
  const auto rungs = ladder(sampling, 1e-6, steps, {}, LawPrecision::double_precision, &far);
  const auto tight = cheapest_meeting(rungs, 0.05);
  ASSERT_TRUE(tight.has_value());
  EXPECT_EQ(tight->law_precision, LawPrecision::double_precision);
  EXPECT_LE(tight->relative_error, 0.05);
}

}  // namespace
}  // namespace millopt::mill
