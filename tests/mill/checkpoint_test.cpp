// A run interrupted at a checkpoint (its state saved, the run dropped, a new run loaded from the
// bytes) ends with the result of the uninterrupted run, bit for bit: every field of MillResult
// but the wall times. Checkpoints taken while settling, warming up, mid-batch and at a batch's
// end; a rocking pot; a sliced pot with end correction, resumed in either slice. Writing
// checkpoints changes nothing either, and a state is refused by a run of another scene.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mill/mill_run.h"
#include "same_result.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

using testing::expect_same;

// The run with a checkpoint after every chunk, all kept.
MillResult run_saving_all(const MillScene& s, std::vector<std::string>& states) {
  Checkpoints c;
  c.due = [] { return true; };
  c.save = [&states](const std::string& state) { states.push_back(state); };
  return run_mill(s, nullptr, &c);
}

MillResult resumed(const MillScene& s, const std::string& state) {
  Checkpoints c;
  c.resume = state;
  return run_mill(s, nullptr, &c);
}

// A short run of the finned lab pot on two threads: settling, warm-up and two batches.
MillScene short_lab_run(int balls) {
  MillScene s = testing::lab_scene(balls, 0.8, true);
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.2;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 0.3;
  s.run.threads = 2;
  return s;
}

TEST(Checkpoint, ResumedRunsEndBitForBitAsTheUninterruptedOne) {
  const MillScene s = short_lab_run(60);
  const MillResult plain = run_mill(s);
  std::vector<std::string> states;
  const MillResult saving = run_saving_all(s, states);
  expect_same(plain, saving, "writing checkpoints");
  // One after each chunk: at the multiples of chunk_steps and at each stretch's end.
  const long chunks = static_cast<long>(states.size());
  ASSERT_GE(chunks, plain.steps / chunk_steps + 1);
  // While settling; at its end (before the check that may extend it); in the warm-up; mid-sampling;
  // after the last chunk (the batches not yet reduced).
  const long settle_chunks = std::lround(s.run.settle_time / s.run.time_step) / chunk_steps;
  ASSERT_GE(settle_chunks, 2);
  for (const long k : {2L, settle_chunks + 1, settle_chunks + 3, (chunks + settle_chunks) / 2, chunks}) {
    const MillResult r = resumed(s, states[k - 1]);
    expect_same(plain, r, "resumed after chunk " + std::to_string(k) + " of " + std::to_string(chunks));
  }
}

TEST(Checkpoint, RockingPotResumesBitForBit) {
  MillScene s = testing::lab_scene(40, 0.8, false);
  s.rocking = Rocking{0.3, 1.5 * s.speed_rpm / 60.0};  // swings shorter than a revolution
  s.run.settle_time = 0.05;
  s.run.warmup_revolutions = 0.2;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 0.5;
  const MillResult plain = run_mill(s);
  std::vector<std::string> states;
  run_saving_all(s, states);
  ASSERT_GE(states.size(), 4u);
  expect_same(plain, resumed(s, states[states.size() * 2 / 3]), "rocking, resumed while sampling");
}

TEST(Checkpoint, SlicedPotResumesInEitherSlice) {
  MillScene s = testing::lab_scene(0, 0.8, true);
  s.pot.length = 0.16;
  s.balls.count = 150;
  s.run.periodic_slice = 0.08;  // 75 balls in each of the two slices
  s.run.end_correction = true;
  s.run.settle_time = 0.05;
  s.run.warmup_revolutions = 0.2;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 0.25;
  const MillResult plain = run_mill(s);
  ASSERT_TRUE(plain.capped_slice);
  std::vector<std::string> states;
  expect_same(plain, run_saving_all(s, states), "writing checkpoints");
  ASSERT_GE(states.size(), 4u);
  expect_same(plain, resumed(s, states[states.size() / 4]), "resumed in the periodic slice");
  expect_same(plain, resumed(s, states[states.size() * 3 / 4]), "resumed in the capped slice");
}

TEST(Checkpoint, AStateOfAnotherSceneIsRefused) {
  MillScene s = short_lab_run(30);
  s.run.sample_revolutions = 2;
  std::vector<std::string> states;
  Checkpoints c;
  c.due = [&states] { return states.empty(); };  // the first chunk's only
  c.save = [&states](const std::string& state) { states.push_back(state); };
  run_mill(s, nullptr, &c);
  ASSERT_EQ(states.size(), 1u);
  MillScene other = s;
  other.run.threads = 1;
  EXPECT_THROW(resumed(other, states[0]), dem::StateMismatch) << "another thread count";
  other = s;
  other.balls.count = 31;
  EXPECT_THROW(resumed(other, states[0]), dem::StateMismatch) << "another ball count";
  other = s;
  other.pot.fins = {};
  EXPECT_THROW(resumed(other, states[0]), dem::StateMismatch) << "a pot without fins";
  EXPECT_THROW(resumed(s, states[0].substr(0, states[0].size() / 2)), dem::StateMismatch) << "a state cut short";
}

}  // namespace
}  // namespace millopt::mill
