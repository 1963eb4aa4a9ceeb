// The surrogate through the interface the study runner uses, on functions with known minima:
// a noiseless quadratic solved to 1e-3, a noisy one to within its noise, the same proposals
// from the same records, batches that do not repeat a pending design, constraints known before
// a run respected.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "bench/grid_replay.h"
#include "optimizer/design_coding.h"
#include "optimizer/recommendation.h"
#include "optimizer/surrogate.h"

namespace millopt::optimizer {
namespace {

study::Study quadratic_study(int budget) {
  study::Study s;
  s.space.volume = 0.001;
  s.space.length_to_diameter = 1;
  s.space.ball_diameter.fixed = 0.01;
  s.space.fin_height = {std::nullopt, 0.0, 0.04, {}};
  s.space.fill = {std::nullopt, 0.2, 0.45, {}};
  s.space.speed_fraction = {std::nullopt, 0.5, 0.95, {}};
  s.optimizer.max_evaluations = budget;
  s.optimizer.stop_improvement = 0;
  s.optimizer.cost_aware = false;
  return s;
}

// Minimum 1 at the coded point c; the Hessian rotated and anisotropic.
double quadratic(const Eigen::VectorXd& u) {
  const Eigen::Vector3d c(0.3, 0.62, 0.75);
  const Eigen::Vector3d d = u - c;
  return 1.0 + 2.0 * d(0) * d(0) + 1.0 * d(1) * d(1) + 0.5 * d(2) * d(2) + 0.8 * d(0) * d(1);
}

study::Record record(int index, const study::Design& d, double value, double log_noise) {
  study::Record r;
  r.index = index;
  r.design = d;
  r.status = study::Status::ok;
  r.feasible = true;
  study::Measurement m;
  m.specific_impact_energy = {10.0, 10.0 * log_noise / 2};
  m.power = {100.0, 0.1};
  r.measured = m;
  study::Prediction p;
  p.objective = p.grinding_time = value;
  p.specific_energy = value;
  p.throughput = 1 / value;
  p.objective_log_noise = log_noise;
  r.predicted = p;
  return r;
}

// Runs the proposer to its end, with `noise` (relative) on each value; returns the records.
std::vector<study::Record> run(const study::Study& s, double noise, std::uint32_t seed) {
  ProposalContext ctx;
  ctx.study = &s;
  SurrogateProposer proposer(ctx);
  const DesignCoding coding(s.space);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0, 1);
  std::vector<study::Record> records;
  for (int k = 0;; ++k) {
    const auto p = proposer.propose(k, records, {});
    if (!p) break;
    const double truth = quadratic(coding.encode(p->design));
    records.push_back(record(k, p->design, truth * std::exp(noise * z(rng)), std::max(noise, 1e-4)));
  }
  return records;
}

TEST(Surrogate, SolvesANoiselessQuadraticToOneThousandth) {
  const study::Study s = quadratic_study(40);
  const auto records = run(s, 0.0, 1);
  ASSERT_EQ(records.size(), 40u);
  const DesignCoding coding(s.space);
  double best = INFINITY;
  for (const auto& r : records) best = std::min(best, quadratic(coding.encode(r.design)));
  EXPECT_LT(best - 1.0, 1e-3) << "regret after 40 evaluations";
  const Recommendation rec = recommend(s, records, 1);
  ASSERT_TRUE(rec.found);
  EXPECT_LT(quadratic(coding.encode(records[rec.best()->index].design)) - 1.0, 2e-3);
}

TEST(Surrogate, SolvesANoisyQuadraticToWithinItsNoise) {
  const study::Study s = quadratic_study(40);
  const double noise = 0.02;
  const DesignCoding coding(s.space);
  int within = 0;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const auto records = run(s, noise, seed);
    const Recommendation rec = recommend(s, records, seed);
    const double regret = quadratic(coding.encode(records[rec.best()->index].design)) - 1.0;
    within += regret < noise;
  }
  EXPECT_GE(within, 4) << "of 5 seeds, recommended designs within the noise (2 %) of the optimum";
}

// The bound on replicates: on a noisy (4 %) bowl whose minimum lies on two bounds, as the
// recorded DEM grid's does, the most records within 0.02 of one design of the 38 were, without
// the bound, 22 (ei), 7 (aei), 12 (eqi) and 1 (nei); with it 5, 4, 8 and 2. So ei and eqi need
// the bound; nei does not chase its incumbent by itself. Every acquisition is held to it.
class ReplicateBound : public ::testing::TestWithParam<const char*> {};
TEST_P(ReplicateBound, DoesNotKeepReplicatingItsIncumbent) {
  study::Study s = quadratic_study(38);
  s.optimizer.acquisition = GetParam();
  const double noise = 0.04;
  ProposalContext ctx;
  ctx.study = &s;
  SurrogateProposer proposer(ctx);
  const DesignCoding coding(s.space);
  const auto truth = [](const Eigen::VectorXd& u) {
    const Eigen::Vector3d d = u - Eigen::Vector3d(0.0, 0.62, 1.0);
    return 1.0 + 2.0 * d(0) * d(0) + 3.0 * d(1) * d(1) + 1.0 * d(2) * d(2);
  };
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z(0, 1);
  std::vector<study::Record> records;
  for (int k = 0; k < 38; ++k) {
    const auto p = proposer.propose(k, records, {});
    ASSERT_TRUE(p);
    records.push_back(record(k, p->design, truth(coding.encode(p->design)) * std::exp(noise * z(rng)), noise));
  }
  int cluster = 0;  // the most records within 0.02 of one record
  for (const auto& a : records) {
    int n = 0;
    for (const auto& b : records) n += (coding.encode(a.design) - coding.encode(b.design)).norm() < 0.02;
    cluster = std::max(cluster, n);
  }
  EXPECT_LE(cluster, 10) << "records within 0.02 of one design";
}
INSTANTIATE_TEST_SUITE_P(Surrogate, ReplicateBound, ::testing::Values("ei", "aei", "eqi", "nei"));

TEST(Surrogate, ProposalsAreAFunctionOfTheRecordsAndTheSeed) {
  const study::Study s = quadratic_study(20);
  const auto records = run(s, 0.01, 3);
  ProposalContext ctx;
  ctx.study = &s;
  // A fresh proposer (a resumed run) proposes evaluation k from records 0..k-1 as before.
  for (int k : {10, 14, 19}) {
    SurrogateProposer again(ctx);
    const std::vector<study::Record> before(records.begin(), records.begin() + k);
    const auto p = again.propose(k, before, {});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->design.fin_height, records[k].design.fin_height) << k;
    EXPECT_EQ(p->design.fill, records[k].design.fill) << k;
    EXPECT_EQ(p->design.speed_fraction, records[k].design.speed_fraction) << k;
  }
}

TEST(Surrogate, APendingDesignIsNotProposedAgain) {
  study::Study s = quadratic_study(30);
  s.optimizer.batch_size = 3;
  const auto records = run(quadratic_study(30), 0.0, 2);
  ProposalContext ctx;
  ctx.study = &s;
  SurrogateProposer proposer(ctx);
  const std::vector<study::Record> complete(records.begin(), records.begin() + 12);
  const auto first = proposer.propose(14, complete, {records[12].design, records[13].design});
  ASSERT_TRUE(first);
  // The same records, with `first` pending too: its believed value keeps the proposal away.
  const auto second = proposer.propose(14, complete, {records[12].design, records[13].design, first->design});
  ASSERT_TRUE(second);
  const DesignCoding coding(s.space);
  EXPECT_GT((coding.encode(first->design) - coding.encode(second->design)).norm(), 0.02)
      << "the believer at the pending design keeps the next proposal away from it";
  EXPECT_EQ(first->provenance.proposed_from, 12);
  EXPECT_EQ(first->provenance.pending, (std::vector<int>{12, 13}));
}

TEST(Surrogate, InitialDesignIsALatinHypercubeWithEqualShares) {
  study::Study s = quadratic_study(30);
  s.space.ball_diameter = {std::nullopt, 0, 0, {0.01, 0.015, 0.02, 0.03}};
  EXPECT_EQ(initial_design_size(s), 10);  // 2 (d + 1), d = 4
  s.optimizer.initial_designs = 12;
  ProposalContext ctx;
  ctx.study = &s;
  SurrogateProposer proposer(ctx);
  std::map<double, int> per_size;
  std::vector<int> strata(12, 0);
  for (int k = 0; k < 12; ++k) {
    const auto p = proposer.propose(k, {}, {});
    ++per_size[p->design.ball_diameter];
    ++strata[static_cast<int>(std::floor((p->design.fill - 0.2) / 0.25 * 12))];
    EXPECT_EQ(p->provenance.source, "initial");
  }
  for (const auto& [d, n] : per_size) EXPECT_EQ(n, 3) << d;
  for (int n : strata) EXPECT_EQ(n, 1) << "one design in each of the 12 strata of J";
}

TEST(Surrogate, NeverProposesADesignThatViolatesAKnownConstraint) {
  const study::Study s = quadratic_study(25);
  ProposalContext ctx;
  ctx.study = &s;
  // The optimum sits at J = 0.355: forbid J above 0.3.
  ctx.admissible = [](const study::Design& d) { return d.fill <= 0.3; };
  SurrogateProposer proposer(ctx);
  const DesignCoding coding(s.space);
  std::vector<study::Record> records;
  for (int k = 0; k < 25; ++k) {
    const auto p = proposer.propose(k, records, {});
    ASSERT_TRUE(p);
    if (k >= initial_design_size(s)) {
      EXPECT_LE(p->design.fill, 0.3 + 1e-12) << k;
    }
    records.push_back(record(k, p->design, quadratic(coding.encode(p->design)), 1e-4));
  }
}

}  // namespace
}  // namespace millopt::optimizer

namespace millopt::optimizer {
namespace {

// Three listed sizes sharing the quadratic's shape, the middle one 3 % better: the confirmations
// are one design per size, each near that size's optimum, the best size first.
TEST(Surrogate, ConfirmationsTakeEachBallSizesOptimum) {
  study::Study s = quadratic_study(36);
  s.space.ball_diameter = {std::nullopt, 0, 0, {0.01, 0.015, 0.02}};
  const auto truth = [](const study::Design& d, const DesignCoding& c) {
    const Eigen::VectorXd u = c.encode(d);
    const double size = d.ball_diameter == 0.015 ? 0.97 : 1.0;
    return size * quadratic(u.tail(3));
  };
  ProposalContext ctx;
  ctx.study = &s;
  SurrogateProposer proposer(ctx);
  const DesignCoding coding(s.space);
  std::vector<study::Record> records;
  for (int k = 0; k < 36; ++k) {
    const auto p = proposer.propose(k, records, {});
    ASSERT_TRUE(p);
    records.push_back(record(k, p->design, truth(p->design, coding), 1e-3));
  }
  const auto confirm = confirmation_designs(s, records, 3, 1);
  ASSERT_EQ(confirm.size(), 3u);
  EXPECT_EQ(confirm[0].ball_diameter, 0.015) << "the best size first";
  std::set<double> sizes;
  for (const auto& d : confirm) {
    sizes.insert(d.ball_diameter);
    EXPECT_LT((coding.encode(d).tail(3) - Eigen::Vector3d(0.3, 0.62, 0.75)).norm(), 0.15)
        << "near the optimum, at " << d.ball_diameter * 1e3 << " mm";
  }
  EXPECT_EQ(sizes.size(), 3u);
}

}  // namespace
}  // namespace millopt::optimizer

namespace millopt::optimizer {
namespace {

// The Pareto set of the records equals a brute-force non-dominated filter, and leaves out
// infeasible and failed records.
TEST(Recommendation, ParetoFrontIsTheNonDominatedFeasibleSet) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(1, 10);
  std::vector<study::Record> records;
  for (int k = 0; k < 60; ++k) {
    study::Record r = record(k, {}, u(rng), 0.01);
    r.predicted->specific_energy = u(rng);
    if (k % 7 == 3) r.feasible = false;
    if (k % 11 == 5) r.status = study::Status::failed;
    records.push_back(r);
  }
  std::set<int> brute;
  for (const auto& a : records) {
    if (!competes(a)) continue;
    bool dominated = false;
    for (const auto& b : records)
      if (competes(b) && b.predicted->grinding_time <= a.predicted->grinding_time &&
          b.predicted->specific_energy <= a.predicted->specific_energy &&
          (b.predicted->grinding_time < a.predicted->grinding_time || b.predicted->specific_energy < a.predicted->specific_energy))
        dominated = true;
    if (!dominated) brute.insert(a.index);
  }
  const auto front = pareto_front(records);
  EXPECT_EQ(std::set<int>(front.begin(), front.end()), brute);
  EXPECT_GE(front.size(), 3u);
  for (std::size_t i = 1; i < front.size(); ++i)
    EXPECT_LT(records[front[i - 1]].predicted->grinding_time, records[front[i]].predicted->grinding_time) << "in order of time";
}

// A power limit that cuts the quadratic's optimum off (power rises with N/Nc): the proposals after
// the initial design keep mostly within it, and the answer is within it.
TEST(Surrogate, PowerLimitHoldsInTheProposalsAndTheAnswer) {
  study::Study s = quadratic_study(30);
  s.max_power = 150;
  ProposalContext ctx;
  ctx.study = &s;
  SurrogateProposer proposer(ctx);
  const DesignCoding coding(s.space);
  std::vector<study::Record> records;
  int within = 0, later = 0;
  for (int k = 0; k < 30; ++k) {
    const auto p = proposer.propose(k, records, {});
    ASSERT_TRUE(p);
    const Eigen::VectorXd x = coding.encode(p->design);
    study::Record r = record(k, p->design, quadratic(x), 1e-3);
    r.measured->power = {100.0 * (1 + x(2)), 0.1};  // the limit at coded N/Nc 0.5; the optimum at 0.75
    r.feasible = r.measured->power.mean <= s.max_power;
    if (k >= initial_design_size(s)) {
      ++later;
      within += r.feasible;
    }
    records.push_back(r);
  }
  EXPECT_GE(within, later * 8 / 10) << within << " of " << later << " later proposals within the limit";
  const Recommendation rec = recommend(s, records, 1);
  ASSERT_TRUE(rec.found);
  EXPECT_TRUE(records[rec.best()->index].feasible);
  EXPECT_NEAR(coding.encode(records[rec.best()->index].design)(2), 0.5, 0.08) << "on the limit, the best it allows";
}

// surrogate_bench's replay of a recorded grid with a refinement inside it (bench/grid_replay.h).
// Coarse: one ball size, fin {0, 2, 4} x fill {0, 2, 4} x speed {0, 2}, ln(time) linear (so the
// coarse interpolant is exact); refined: fin {0, 1} x fill {3, 4} x speed {0, 1, 2}, each measured
// node 1.5x the coarse law. The box is fin 0-2 x fill 2-4 x speed 0-2: its faces at fin 2 and
// fill 2 lie inside the design space and take the coarse values; the others are bounds.
double grid_law(double f, double j, double s) { return std::exp(1.0 + 0.1 * f - 0.2 * j + 0.05 * s); }

std::vector<bench::GridNode> coarse_grid() {
  std::vector<bench::GridNode> g;
  for (double f : {0.0, 2.0, 4.0})
    for (double j : {0.0, 2.0, 4.0})
      for (double s : {0.0, 2.0}) g.push_back({{1.0, f, j, s}, grid_law(f, j, s), 0.01});
  return g;
}

std::vector<bench::GridNode> refined_grid() {
  std::vector<bench::GridNode> g;
  for (double f : {0.0, 1.0})
    for (double j : {3.0, 4.0})
      for (double s : {0.0, 1.0, 2.0}) g.push_back({{1.0, f, j, s}, 1.5 * grid_law(f, j, s), 0.02});
  return g;
}

TEST(GridReplay, ARefinementIsUsedInsideItsBoxAndIsContinuousAcrossItsInnerFace) {
  const bench::GridReplay coarse(coarse_grid()), replay(coarse_grid(), refined_grid());
  EXPECT_EQ(replay.refined_measured(), 12u);
  EXPECT_NEAR(replay.objective({1.0, 1.0, 3.0, 1.0}) / grid_law(1, 3, 1), 1.5, 1e-12) << "a refined node";
  EXPECT_NEAR(replay.log_sd({1.0, 1.0, 3.0, 1.0}), 0.02, 1e-12);
  for (double f : {0.0, 0.7, 1.6, 2.0})
    for (double s : {0.0, 0.3, 1.5}) {
      EXPECT_NEAR(replay.objective({1.0, f, 1.2, s}), coarse.objective({1.0, f, 1.2, s}), 1e-12) << "outside the box";
      for (double j : {2.0, 3.0}) {  // the box's inner face, and a plane of refined nodes
        const double below = replay.objective({1.0, f, j - 1e-9, s}), above = replay.objective({1.0, f, j + 1e-9, s});
        EXPECT_NEAR(above / below, 1.0, 1e-6) << "fin " << f << ", fill " << j << ", speed " << s;
        const double inside = replay.objective({1.0, 2.0 - 1e-9, j + 0.4, s}), outside = replay.objective({1.0, 2.0 + 1e-9, j + 0.4, s});
        EXPECT_NEAR(inside / outside, 1.0, 1e-6) << "across fin 2 at fill " << j + 0.4 << ", speed " << s;
      }
    }
  EXPECT_NEAR(replay.objective({1.0, 0.5, 2.0, 0.5}), coarse.objective({1.0, 0.5, 2.0, 0.5}), 1e-12) << "on the inner face";
}

TEST(GridReplay, ARefinedPlaneAtAnInnerCoarseNodeLiesInsideTheBox) {
  // Coarse fill {0, 2, 4, 6}; refined fill {4, 5, 6}: the box reaches down to fill 2, so that the
  // measured plane at fill 4 is used and the replay stays continuous at fill 2.
  std::vector<bench::GridNode> coarse, refined;
  for (double f : {0.0, 2.0, 4.0})
    for (double j : {0.0, 2.0, 4.0, 6.0})
      for (double s : {0.0, 2.0}) coarse.push_back({{1.0, f, j, s}, grid_law(f, j, s), 0.01});
  for (double f : {0.0, 1.0})
    for (double j : {4.0, 5.0, 6.0})
      for (double s : {0.0, 1.0, 2.0}) refined.push_back({{1.0, f, j, s}, 1.5 * grid_law(f, j, s), 0.02});
  const bench::GridReplay base(coarse), replay(coarse, refined);
  EXPECT_NEAR(replay.objective({1.0, 0.0, 4.0, 1.0}) / grid_law(0, 4, 1), 1.5, 1e-12) << "the plane at fill 4";
  EXPECT_NEAR(replay.objective({1.0, 0.5, 1.5, 0.5}), base.objective({1.0, 0.5, 1.5, 0.5}), 1e-12) << "below the box";
  EXPECT_NEAR(replay.objective({1.0, 0.5, 2.0 + 1e-9, 0.5}) / replay.objective({1.0, 0.5, 2.0 - 1e-9, 0.5}), 1.0, 1e-6);
}

TEST(GridReplay, TheOptimumIsTheLeastNodeTheReplayUses) {
  auto coarse = coarse_grid();
  for (auto& n : coarse)
    if (n.x[1] == 0 && n.x[2] == 4 && n.x[3] == 0) n.objective = 0.1;  // a coarse node inside the box, superseded
  auto refined = refined_grid();
  for (auto& n : refined)
    if (n.x[1] == 1 && n.x[2] == 4 && n.x[3] == 1) n.objective = 0.5;  // the least the replay uses
  const bench::GridReplay replay(coarse, refined);
  EXPECT_NEAR(replay.optimum(), 0.5, 1e-12);
  EXPECT_NEAR(bench::GridReplay(coarse_grid(), refined_grid()).optimum(), grid_law(2, 4, 0), 1e-12) << "a node of the inner face";
  EXPECT_NEAR(bench::GridReplay(coarse).optimum(), 0.1, 1e-12);
}

// PCHIP between nodes (--replay pchip): ln(time) V-shaped along the fin height (a dip one node
// wide, as the refined DEM grid's at 1.5 mm), on unequal spacing, linear in fill and speed.
// Reference values: SciPy 1.10's PchipInterpolator([0, 1, 2, 3.5], [2, 1, 1.5, 3]) at 0.5, 1.5,
// 2.5 and 3.2 (an independent implementation; 1.28125 also by hand).
TEST(GridReplay, PchipMatchesSciPyKeepsTheNodesAndSmoothsTheKinkWithoutANewMinimum) {
  const std::vector<double> fin = {0.0, 1.0, 2.0, 3.5}, ln_at = {2.0, 1.0, 1.5, 3.0};
  std::vector<bench::GridNode> g;
  for (std::size_t i = 0; i < fin.size(); ++i)
    for (double j : {0.0, 1.0})
      for (double s : {0.0, 1.0}) g.push_back({{1.0, fin[i], j, s}, std::exp(ln_at[i] + 0.1 * j + 0.05 * s), 0.01});
  const bench::GridReplay pchip(g, {}, bench::Interpolation::pchip), linear(g);
  const std::vector<std::pair<double, double>> scipy = {{0.5, 1.28125}, {1.5, 1.16847826}, {2.5, 1.88937198}, {3.2, 2.62570435}};
  for (const auto& [f, ln] : scipy)
    EXPECT_NEAR(std::log(pchip.objective({1.0, f, 0.3, 0.6})), ln + 0.03 + 0.03, 1e-8) << "fin " << f;
  for (std::size_t i = 0; i < fin.size(); ++i)
    EXPECT_NEAR(std::log(pchip.objective({1.0, fin[i], 1.0, 0.0})), ln_at[i] + 0.1, 1e-12) << "a node";
  double least = INFINITY;
  for (double f = 0; f <= 3.5; f += 0.01) least = std::min(least, pchip.objective({1.0, f, 0.0, 0.0}));
  EXPECT_GE(least, std::exp(1.0) * (1 - 1e-12)) << "below the least node";
  EXPECT_NEAR(pchip.optimum(), std::exp(1.0), 1e-12);
  // The V's vertex: one-sided slopes of ln(time) at fin 1 agree (both 0) with PCHIP; multilinear
  // interpolation has the kink (-1 and +0.5).
  const auto slope = [](const bench::GridReplay& r, double h) {
    return (std::log(r.objective({1.0, 1.0 + h, 0.0, 0.0})) - std::log(r.objective({1.0, 1.0, 0.0, 0.0}))) / h;
  };
  EXPECT_NEAR(slope(pchip, 1e-6), 0.0, 1e-4);
  EXPECT_NEAR(slope(pchip, -1e-6), 0.0, 1e-4);
  EXPECT_NEAR(slope(linear, -1e-6), -1.0, 1e-4);
  EXPECT_NEAR(slope(linear, 1e-6), 0.5, 1e-4);
  // A linear ln(time) is reproduced exactly between nodes.
  const bench::GridReplay law(coarse_grid(), {}, bench::Interpolation::pchip);
  EXPECT_NEAR(law.objective({1.0, 0.7, 1.3, 1.9}), grid_law(0.7, 1.3, 1.9), 1e-12);
}

// With a refinement and PCHIP the replay stays continuous across the box's inner faces (fin 2,
// fill 2) on a curved coarse law, where the fine nodes' own PCHIP would take the faces' values
// from other nodes than the coarse one does; the refined nodes keep their values.
TEST(GridReplay, PchipWithARefinementIsContinuousAcrossTheInnerFaces) {
  auto coarse = coarse_grid();
  for (auto& n : coarse) n.objective *= std::exp(0.3 * std::pow(n.x[1] - 1.5, 2) * (1 + 0.2 * n.x[2]) - 0.1 * n.x[2] * n.x[3]);
  const bench::GridReplay replay(coarse, refined_grid(), bench::Interpolation::pchip);
  for (const auto& n : refined_grid()) EXPECT_NEAR(replay.objective(n.x) / n.objective, 1.0, 1e-12) << "a refined node";
  for (double f : {0.3, 0.7, 1.6})
    for (double s : {0.0, 0.3, 1.5}) {
      const double below = replay.objective({1.0, f, 2.0 - 1e-9, s}), above = replay.objective({1.0, f, 2.0 + 1e-9, s});
      EXPECT_NEAR(above / below, 1.0, 1e-6) << "across fill 2 at fin " << f << ", speed " << s;
      const double inside = replay.objective({1.0, 2.0 - 1e-9, 2.0 + f, s}), outside = replay.objective({1.0, 2.0 + 1e-9, 2.0 + f, s});
      EXPECT_NEAR(inside / outside, 1.0, 1e-6) << "across fin 2 at fill " << 2.0 + f << ", speed " << s;
    }
  double least = INFINITY;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j)
      for (int k = 0; k <= 20; ++k) least = std::min(least, replay.objective({1.0, 0.1 * i, 0.1 * j, 0.1 * k}));
  EXPECT_GE(least, replay.optimum() * (1 - 1e-12)) << "a value below the least node";
}

TEST(GridReplay, RefusesARefinementThatWouldLeaveAStepOrAHole) {
  auto on_face = refined_grid();
  on_face.push_back({{1.0, 0.0, 2.0, 0.0}, 5.0, 0.02});  // measured on the inner face
  EXPECT_THROW(bench::GridReplay(coarse_grid(), on_face), std::runtime_error);
  auto holed = refined_grid();
  holed.pop_back();
  EXPECT_THROW(bench::GridReplay(coarse_grid(), holed), std::runtime_error);
  auto other_size = refined_grid();
  for (auto& n : other_size) n.x[0] = 2.0;
  EXPECT_THROW(bench::GridReplay(coarse_grid(), other_size), std::runtime_error);
}

}  // namespace
}  // namespace millopt::optimizer
