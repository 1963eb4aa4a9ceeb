// Two mill runs that must agree bit for bit (a checkpointed and an uninterrupted run, a run with
// snapshots and one without): every field of MillResult but the wall times.
#pragma once
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "mill/mill_run.h"

namespace millopt::mill::testing {

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Every field but the wall times (stepping, pre-sample, per batch and per stage, and the rate).
inline void expect_same(const MillResult& a, const MillResult& b, const std::string& where) {
  SCOPED_TRACE(where);
  const auto estimate = [](const Estimate& x, const Estimate& y) { return same_bits(x.mean, y.mean) && same_bits(x.stderr_, y.stderr_); };
  EXPECT_TRUE(estimate(a.specific_impact_energy, b.specific_impact_energy))
      << a.specific_impact_energy.mean << " against " << b.specific_impact_energy.mean;
  EXPECT_TRUE(estimate(a.specific_impact_energy_normal, b.specific_impact_energy_normal));
  EXPECT_TRUE(estimate(a.specific_impact_energy_full, b.specific_impact_energy_full));
  EXPECT_TRUE(estimate(a.specific_impact_energy_full_once, b.specific_impact_energy_full_once));
  EXPECT_TRUE(estimate(a.specific_dissipation_normal, b.specific_dissipation_normal));
  EXPECT_TRUE(estimate(a.power, b.power)) << a.power.mean << " against " << b.power.mean;
  EXPECT_TRUE(estimate(a.swing_power, b.swing_power));
  EXPECT_TRUE(same_bits(a.impact_energy, b.impact_energy));
  EXPECT_EQ(std::memcmp(&a.totals, &b.totals, sizeof a.totals), 0) << "collisions and spectrum";
  ASSERT_EQ(a.batches.size(), b.batches.size());
  for (std::size_t k = 0; k < a.batches.size(); ++k) {
    const BatchRecord &x = a.batches[k], &y = b.batches[k];
    EXPECT_TRUE(same_bits(x.duration, y.duration) && same_bits(x.specific_impact_energy, y.specific_impact_energy) &&
                same_bits(x.specific_impact_energy_normal, y.specific_impact_energy_normal) &&
                same_bits(x.specific_impact_energy_full, y.specific_impact_energy_full) &&
                same_bits(x.specific_impact_energy_full_once, y.specific_impact_energy_full_once) &&
                same_bits(x.specific_dissipation_normal, y.specific_dissipation_normal) && same_bits(x.power, y.power) &&
                same_bits(x.swing_power, y.swing_power) && x.collisions == y.collisions &&
                same_bits(x.energy.pot_work, y.energy.pot_work) && same_bits(x.energy.dissipation, y.energy.dissipation) &&
                same_bits(x.energy.energy_change, y.energy.energy_change) &&
                same_bits(x.energy.round_off_floor, y.energy.round_off_floor))
        << "batch " << k;
  }
  EXPECT_TRUE(same_bits(a.sampled_time, b.sampled_time));
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_TRUE(same_bits(a.settle_time, b.settle_time));
  EXPECT_TRUE(same_bits(a.settle_speed, b.settle_speed));
  EXPECT_EQ(a.neighbour_builds, b.neighbour_builds);
  EXPECT_TRUE(same_bits(a.max_overlap_ratio, b.max_overlap_ratio));
  EXPECT_TRUE(same_bits(a.max_step_travel, b.max_step_travel));
  EXPECT_TRUE(same_bits(a.energy_balance.pot_work, b.energy_balance.pot_work) &&
              same_bits(a.energy_balance.dissipation, b.energy_balance.dissipation) &&
              same_bits(a.energy_balance.energy_change, b.energy_balance.energy_change) &&
              same_bits(a.energy_balance.round_off_floor, b.energy_balance.round_off_floor));
  EXPECT_EQ(a.tensile_clamps, b.tensile_clamps);
  EXPECT_TRUE(same_bits(a.contacts_per_ball, b.contacts_per_ball));
  EXPECT_EQ(a.simulated_balls, b.simulated_balls);
  EXPECT_TRUE(same_bits(a.slice_scale, b.slice_scale));
  for (const auto& [x, y] : {std::pair{&a.periodic_slice, &b.periodic_slice}, std::pair{&a.capped_slice, &b.capped_slice}}) {
    ASSERT_EQ(x->has_value(), y->has_value());
    if (*x) {
      EXPECT_TRUE(estimate((*x)->specific_impact_energy, (*y)->specific_impact_energy) && estimate((*x)->power, (*y)->power));
    }
  }
  EXPECT_EQ(a.warnings, b.warnings);
}

}  // namespace millopt::mill::testing
