// WallHistory::permute, which follows the neighbour list's reordering of the balls: after it, new
// ball k must hold exactly what old ball order[k] held, in every slot, and every other slot must
// be zero.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "dem/wall_contact.h"

namespace millopt::dem {
namespace {

// A history of `balls` balls with `slots` slots each: about a third of the balls drawn, each slot
// of those touching with probability 1/2 (so a drawn ball may end up with no contact), and the
// springs of the touching slots nonzero.
WallHistory random_history(std::size_t balls, int slots, std::mt19937& rng) {
  WallHistory h;
  h.resize(balls, slots);
  std::uniform_real_distribution<double> spring(-1e-4, 1e-4);
  for (std::size_t i = 0; i < balls; ++i) {
    if (rng() % 3 != 0) continue;
    for (int s = 0; s < slots; ++s) {
      if (rng() % 2 == 0) continue;
      const std::size_t slot = i * slots + s;
      h.touch(i, slot);
      for (int c = 0; c < 3; ++c) h.spring[3 * slot + c] = spring(rng);
    }
  }
  return h;
}

TEST(WallHistory, PermuteCarriesEverySlotOfEveryBallAndLeavesTheRestZero) {
  std::mt19937 rng(7);
  for (int round = 0; round < 3; ++round) {
    const std::size_t balls = 500;
    const int slots = 6;
    WallHistory h = random_history(balls, slots, rng);
    const WallHistory before = h;
    std::vector<std::uint32_t> order(balls);
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), rng);
    h.permute(order);
    h.permute(order);  // twice: the second starts from the first's result
    std::vector<std::uint32_t> twice(balls);
    for (std::size_t k = 0; k < balls; ++k) twice[k] = order[order[k]];  // new k holds old twice[k]
    std::size_t moved = 0;
    for (std::size_t k = 0; k < balls; ++k) {
      const std::size_t from = twice[k];
      ASSERT_EQ(h.contacts[k], before.contacts[from]) << "ball " << k;
      moved += h.contacts[k] != 0;
      for (int s = 0; s < slots; ++s) {
        ASSERT_EQ(h.touching[k * slots + s], before.touching[from * slots + s]) << "ball " << k << " slot " << s;
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(h.spring[3 * (k * slots + s) + c], before.spring[3 * (from * slots + s) + c]);
      }
    }
    EXPECT_GT(moved, balls / 5);  // the case exercises the moving balls, not only zeros
    EXPECT_LT(moved, balls / 2);
  }
}

TEST(WallHistory, PermuteOfNoContactsLeavesAllZero) {
  WallHistory h;
  h.resize(4, 3);
  h.permute({3, 1, 0, 2});
  EXPECT_TRUE(std::all_of(h.spring.begin(), h.spring.end(), [](double v) { return v == 0.0; }));
  EXPECT_TRUE(std::all_of(h.touching.begin(), h.touching.end(), [](std::uint8_t v) { return v == 0; }));
  EXPECT_TRUE(std::all_of(h.contacts.begin(), h.contacts.end(), [](std::uint8_t v) { return v == 0; }));
}

}  // namespace
}  // namespace millopt::dem
