// How many evaluations each optimiser needs, through the proposers the tool uses
// (optimizer/proposer.h), on problems with a known optimum:
//   - analytic functions shaped like mill responses: 4 variables (ball diameter with 4 listed
//     sizes, fin height, J, N/Nc), known relative noise per evaluation;
//   - optionally a recorded DEM response (--grid FILE: a grid of measured designs with their
//     standard errors, results/surrogate-grid/), replayed by multilinear interpolation with its
//     measured noise; --refine FILE inserts a denser grid of one ball size around the optimum
//     (results/surrogate-grid-refined/, bench/grid_replay.h); --replay pchip interpolates ln(time)
//     between the nodes by monotone cubics instead (continuously differentiable; grid_replay.h).
// Metric: simple regret, the true value at the recommended design over the optimum, minus 1. The
// surrogate recommends its best posterior mean; NLopt and random search their best noisy value
// (what the tool reported before the surrogate). Each NLopt strategy is run afresh for each
// budget (its budget is shared between the ball sizes, so a shorter run is a different run).
//
//   build/bench/surrogate_bench [--seeds 20] [--grid results/surrogate-grid/grid.csv] [--refine FILE] [--replay pchip] [--csv out.csv]
//                               [--methods eqi,aei,nei,ei,LN_BOBYQA,LN_COBYLA,GN_DIRECT_L,random]
//                               [--problems mill,valley,two,narrow,DEM] [--trace] [--no-timing]
//   build/bench/surrogate_bench --grid FILE [--refine FILE] --at FILE: designs measured between the nodes
//                               against both replays (multilinear and PCHIP), in standard deviations
// Beside the regret, each table gives the median regret of the best design evaluated (by its true
// value): a perfect recommendation's, so that the search's failures are told from the answer's.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <nlopt.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/grid_replay.h"
#include "optimizer/design_coding.h"
#include "optimizer/gaussian_process.h"
#include "optimizer/training_data.h"
#include "optimizer/proposer.h"
#include "optimizer/recommendation.h"
#include "optimizer/surrogate.h"

using namespace millopt;

namespace {

struct Problem {
  std::string name;
  double noise;  // relative standard deviation of one evaluation
  std::function<double(const study::Design&)> truth;
  std::function<double(const study::Design&)> noise_of;  // per design (the grid's); null: `noise`
  double optimum = 0;
};

study::Study mill_space() {
  study::Study s;
  s.space.volume = 0.06;
  s.space.length_to_diameter = 2;
  s.space.ball_diameter.values = {0.010, 0.015, 0.020, 0.030};
  s.space.fin_height = {std::nullopt, 0.0, 0.043, {}};
  s.space.fill = {std::nullopt, 0.2, 0.45, {}};
  s.space.speed_fraction = {std::nullopt, 0.5, 0.95, {}};
  s.optimizer.stop_improvement = 0;
  s.optimizer.cost_aware = false;
  return s;
}

// A grinding time t ~ 1/E_W^2 with E_W a product of smooth responses: a maximum in N/Nc that moves
// with the fin height, one in J, a fin height that helps up to a point, the ball size mattering
// least. The optimum is interior in three variables.
double mill_like(const study::Design& d) {
  const double b = std::log(d.ball_diameter / 0.010) / std::log(3.0);  // 0..1
  const double f = d.fin_height / 0.043, j = (d.fill - 0.2) / 0.25, s = (d.speed_fraction - 0.5) / 0.45;
  const double s_best = 0.72 - 0.25 * f;
  const double e = (1.0 - 0.12 * (b - 0.35) * (b - 0.35)) * (1.0 + 0.35 * f - 0.5 * f * f) *
                   (1.0 - 0.9 * (j - 0.55) * (j - 0.55)) * (1.0 - 1.6 * (s - s_best) * (s - s_best));
  return 1.0 / (e * e);
}

// A curved valley (Rosenbrock's, scaled) in fin height and N/Nc, a bowl in J, a step between ball
// sizes: hard for a quadratic model.
double valley(const study::Design& d) {
  const double b = std::log(d.ball_diameter / 0.010) / std::log(3.0);
  const double x = 2 * d.fin_height / 0.043 - 1, y = 2 * (d.speed_fraction - 0.5) / 0.45 - 1, j = (d.fill - 0.2) / 0.25;
  return 1.0 + 0.5 * (std::pow(y - x * x, 2) * 5 + std::pow(0.6 - x, 2)) + 0.8 * (j - 0.3) * (j - 0.3) +
         0.15 * std::abs(b - 0.5);
}

// Two basins of similar depth (the better one narrower), noise 3 %.
double two_basins(const study::Design& d) {
  const double b = std::log(d.ball_diameter / 0.010) / std::log(3.0);
  const double f = d.fin_height / 0.043, j = (d.fill - 0.2) / 0.25, s = (d.speed_fraction - 0.5) / 0.45;
  const double a = std::pow(f - 0.2, 2) + std::pow(s - 0.3, 2) + std::pow(j - 0.4, 2);
  const double c = std::pow(f - 0.8, 2) + std::pow(s - 0.75, 2) + std::pow(j - 0.7, 2);
  return 1.6 - 0.5 * std::exp(-a / 0.08) - 0.6 * std::exp(-c / 0.05) + 0.1 * b * b;
}

// A narrow dip near a bound, beside a large effect (the refined DEM grid's shape,
// results/surrogate-grid-refined): fins cost time steeply over most of their range, but a dip
// a tenth of that range wide, at 15 % of it, is 10 % deep; the best speed and filling are
// interior. A model with one length scale per input, set by the steep part, smooths the dip away.
double narrow_dip(const study::Design& d) {
  const double b = std::log(d.ball_diameter / 0.010) / std::log(3.0);
  const double f = d.fin_height / 0.043, j = (d.fill - 0.2) / 0.25, s = (d.speed_fraction - 0.5) / 0.45;
  const double e = (1.0 - 0.12 * (b - 0.35) * (b - 0.35)) * (1.0 - 0.9 * (j - 0.55) * (j - 0.55)) *
                   (1.0 - 1.6 * (s - 0.7) * (s - 0.7));
  return (1.0 + 2.0 * f * f) * (1.0 - 0.10 * std::exp(-std::pow((f - 0.15) / 0.07, 2))) / (e * e);
}

// The minimum of the true function: each ball size, DIRECT-L then BOBYQA on the others.
double optimum_of(const study::Study& s, const std::function<double(const study::Design&)>& f) {
  double best = INFINITY;
  for (double size : s.space.ball_diameter.values) {
    const auto g = [&](const std::vector<double>& x) {
      study::Design d{size, x[0], x[1], x[2]};
      return f(d);
    };
    struct C {
      const decltype(g)* fn;
    } c{&g};
    const auto call = [](const std::vector<double>& x, std::vector<double>&, void* p) { return (*static_cast<C*>(p)->fn)(x); };
    std::vector<double> x = {0.02, 0.3, 0.7};
    for (auto a : {nlopt::GN_DIRECT_L, nlopt::LN_BOBYQA}) {
      nlopt::opt o(a, 3);
      o.set_lower_bounds({0.0, 0.2, 0.5});
      o.set_upper_bounds({0.043, 0.45, 0.95});
      o.set_min_objective(call, &c);
      o.set_maxeval(a == nlopt::GN_DIRECT_L ? 20000 : 2000);
      o.set_xtol_rel(1e-10);
      double v;
      try {
        o.optimize(x, v);
      } catch (const std::exception&) {
      }
      best = std::min(best, g(x));
    }
  }
  return best;
}

study::Record record_of(int index, const study::Design& d, double value, double log_noise) {
  study::Record r;
  r.index = index;
  r.design = d;
  r.status = study::Status::ok;
  r.feasible = true;
  study::Measurement m;
  m.specific_impact_energy = {10.0, 10.0 * log_noise / 2};
  m.power = {100.0, 0.0};
  r.measured = m;
  study::Prediction p;
  p.objective = p.grinding_time = p.specific_energy = value;
  p.grinding_time_stderr = value * log_noise;
  p.throughput = 1 / value;
  p.objective_log_noise = log_noise;
  r.predicted = p;
  return r;
}

// Runs a proposer to `budget` evaluations; returns the records.
std::vector<study::Record> run(const study::Study& s, const Problem& pb, std::uint32_t noise_seed, int budget) {
  optimizer::ProposalContext ctx;
  ctx.study = &s;
  auto proposer = optimizer::make_proposer(ctx);
  std::mt19937_64 rng(noise_seed);
  std::normal_distribution<double> z(0, 1);
  std::vector<study::Record> records;
  for (int k = 0; k < budget; ++k) {
    const auto p = proposer->propose(k, records, {});
    if (!p) break;
    const double sd = pb.noise_of ? pb.noise_of(p->design) : pb.noise;
    records.push_back(record_of(k, p->design, pb.truth(p->design) * std::exp(sd * z(rng)), sd));
    records.back().x = p->x;
    records.back().ball_diameter_choice = p->ball_diameter_choice;
  }
  return records;
}

// The least true value among the first n evaluated designs: what a perfect recommendation would
// give, so that a regret well above it blames the recommendation and one near it the search.
double best_evaluated_truth(const std::vector<study::Record>& r, std::size_t n, const Problem& pb) {
  double best = INFINITY;
  for (std::size_t i = 0; i < std::min(n, r.size()); ++i) best = std::min(best, pb.truth(r[i].design));
  return best;
}

double best_observed_truth(const std::vector<study::Record>& r, std::size_t n, const Problem& pb) {
  double best = INFINITY, truth = NAN;
  for (std::size_t i = 0; i < std::min(n, r.size()); ++i)
    if (r[i].predicted->objective < best) {
      best = r[i].predicted->objective;
      truth = pb.truth(r[i].design);
    }
  return truth;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]) : v.back();
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20;
  std::string grid_file, refine_file, csv_file, method_list = "eqi,aei,nei,ei,LN_BOBYQA,LN_COBYLA,GN_DIRECT_L,random";
  std::string problem_filter;  // comma-separated prefixes of problem names (empty: all)
  std::string at_file;         // designs measured between the grid's nodes (grid format): both replays there
  bool timing = true, trace = false;
  bench::Interpolation replay = bench::Interpolation::multilinear;
  std::vector<int> budgets;  // the numbers of evaluations tabulated (--budgets 10,20,...; ascending)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
    else if (a == "--grid" && i + 1 < argc) grid_file = argv[++i];
    else if (a == "--refine" && i + 1 < argc) refine_file = argv[++i];
    else if (a == "--replay" && i + 1 < argc && (std::strcmp(argv[i + 1], "pchip") == 0 || std::strcmp(argv[i + 1], "multilinear") == 0))
      replay = std::strcmp(argv[++i], "pchip") == 0 ? bench::Interpolation::pchip : bench::Interpolation::multilinear;
    else if (a == "--csv" && i + 1 < argc) csv_file = argv[++i];
    else if (a == "--methods" && i + 1 < argc) method_list = argv[++i];
    else if (a == "--no-timing") timing = false;
    else if (a == "--budgets" && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      for (std::string b; std::getline(ss, b, ',');) budgets.push_back(std::stoi(b));
      std::sort(budgets.begin(), budgets.end());
    }
    else if (a == "--trace") trace = true;
    else if (a == "--problems" && i + 1 < argc) problem_filter = argv[++i];
    else if (a == "--at" && i + 1 < argc) at_file = argv[++i];
    else {
      std::fprintf(stderr, "usage: surrogate_bench [--seeds N] [--grid FILE] [--refine FILE] [--replay multilinear|pchip] [--budgets 10,20,...] [--csv FILE] [--methods a,b,...] [--problems mill,valley,two,narrow,DEM] [--trace] [--no-timing] [--grid FILE --at FILE]\n");
      return 2;
    }
  }
  std::vector<std::string> methods;
  for (std::stringstream ss(method_list); std::getline(ss, method_list, ',');) methods.push_back(method_list);

  // --at FILE (with --grid): designs measured between the nodes, against what each replay puts
  // there; the truth between nodes is what the two replays disagree on.
  if (!at_file.empty()) {
    try {
      const auto coarse = bench::read_grid_nodes(grid_file);
      const auto fine = refine_file.empty() ? std::vector<bench::GridNode>{} : bench::read_grid_nodes(refine_file);
      const bench::GridReplay linear(coarse, fine), smooth(coarse, fine, bench::Interpolation::pchip);
      std::printf("| ball, fin, J, N/Nc | measured [s] | multilinear | (measured - it) / sd | PCHIP | (measured - it) / sd |\n|---|---|---|---|---|---|\n");
      double chi_linear = 0, chi_smooth = 0;
      const auto nodes = bench::read_grid_nodes(at_file);
      for (const auto& n : nodes) {
        const double l = linear.objective(n.x), m = smooth.objective(n.x);
        const double zl = std::log(n.objective / l) / n.log_sd, zm = std::log(n.objective / m) / n.log_sd;
        chi_linear += zl * zl;
        chi_smooth += zm * zm;
        std::printf("| %.0f mm, %.2f mm, %.2f, %.3f | %.0f +- %.1f %% | %.0f | %+.1f | %.0f | %+.1f |\n", n.x[0] * 1e3, n.x[1] * 1e3,
                    n.x[2], n.x[3], n.objective, 100 * n.log_sd, l, zl, m, zm);
      }
      std::printf("\nsum of squared deviations over %zu designs: multilinear %.1f, PCHIP %.1f\n", nodes.size(), chi_linear, chi_smooth);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "surrogate_bench --at: %s\n", e.what());
      return 2;
    }
    return 0;
  }

  const study::Study base = mill_space();
  std::vector<Problem> problems = {{"mill-like, 2 % noise", 0.02, mill_like, nullptr},
                                   {"valley, 1 % noise", 0.01, valley, nullptr},
                                   {"two basins, 3 % noise", 0.03, two_basins, nullptr},
                                   {"narrow dip, 2 % noise", 0.02, narrow_dip, nullptr}};
  bench::GridReplay grid;
  study::Study grid_space = base;
  if (!grid_file.empty()) {
    try {
      grid = bench::GridReplay(bench::read_grid_nodes(grid_file),
                               refine_file.empty() ? std::vector<bench::GridNode>{} : bench::read_grid_nodes(refine_file), replay);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "surrogate_bench: %s: %s\n", (refine_file.empty() ? grid_file : refine_file).c_str(), e.what());
      return 2;
    }
    grid_space.space.ball_diameter.values = grid.axis(0);
    grid_space.space.fin_height = {std::nullopt, grid.axis(1).front(), grid.axis(1).back(), {}};
    grid_space.space.fill = {std::nullopt, grid.axis(2).front(), grid.axis(2).back(), {}};
    grid_space.space.speed_fraction = {std::nullopt, grid.axis(3).front(), grid.axis(3).back(), {}};
    const auto at = [](const study::Design& d) {
      return std::array<double, 4>{d.ball_diameter, d.fin_height, d.fill, d.speed_fraction};
    };
    std::string name = "DEM grid (" + std::to_string(grid.coarse_size()) + " designs";
    if (grid.refined()) name += ", " + std::to_string(grid.refined_measured()) + " refined near the optimum";
    if (replay == bench::Interpolation::pchip) name += ", PCHIP between nodes";
    problems.push_back({name + ")", 0, [&grid, at](const study::Design& d) { return grid.objective(at(d)); },
                        [&grid, at](const study::Design& d) { return grid.log_sd(at(d)); }});
  }
  // 64: a third of the recorded coarse grid's 192 designs, issue 29's budget for it; a refinement
  // adds nodes to the replay, not evaluations to the budget.
  if (budgets.empty()) budgets = {10, 15, 20, 30, 40, 60, 64};
  std::FILE* csv = csv_file.empty() ? nullptr : std::fopen(csv_file.c_str(), "w");
  if (csv) std::fprintf(csv, "problem,method,evaluations,seed,regret,best_evaluated_regret\n");

  for (auto& pb : problems) {
    if (!problem_filter.empty()) {
      bool keep = false;
      std::string prefix;
      for (std::stringstream ss(problem_filter); std::getline(ss, prefix, ',');) keep |= pb.name.rfind(prefix, 0) == 0;
      if (!keep) continue;
    }
    const study::Study& space = pb.name.rfind("DEM", 0) == 0 ? grid_space : base;
    if (pb.name.rfind("DEM", 0) == 0) {
      pb.optimum = grid.optimum();
    } else {
      pb.optimum = optimum_of(space, pb.truth);
    }
    std::printf("\n## %s (optimum %.6g)\n\n| method | evaluations | median regret | 90th percentile | median, best evaluated |\n|---|---|---|---|---|\n",
                pb.name.c_str(), pb.optimum);
    for (const auto& m : methods) {
      std::map<int, std::vector<double>> regret, searched;
      for (int seed = 1; seed <= seeds; ++seed) {
        study::Study s = space;
        s.optimizer.seed = static_cast<std::uint32_t>(seed);
        if (m == "random") {
          std::mt19937_64 rng(seed * 7 + 1);
          std::uniform_real_distribution<double> u(0, 1);
          std::normal_distribution<double> z(0, 1);
          const optimizer::DesignCoding coding(s.space);
          std::vector<study::Record> r;
          for (int k = 0; k < budgets.back(); ++k) {
            Eigen::VectorXd x(coding.dimensions());
            for (int j = 0; j < x.size(); ++j) x(j) = u(rng);
            const study::Design d = coding.decode(x);
            const double sd = pb.noise_of ? pb.noise_of(d) : pb.noise;
            r.push_back(record_of(k, d, pb.truth(d) * std::exp(sd * z(rng)), sd));
          }
          for (int b : budgets) {
            regret[b].push_back(best_observed_truth(r, b, pb) / pb.optimum - 1);
            searched[b].push_back(best_evaluated_truth(r, b, pb) / pb.optimum - 1);
          }
        } else if (m == "eqi" || m == "aei" || m == "nei" || m == "ei") {
          s.optimizer.algorithm = "surrogate";
          s.optimizer.acquisition = m;
          s.optimizer.max_evaluations = budgets.back();
          const auto r = run(s, pb, 1000 + seed, budgets.back());
          if (trace && seed == 1)
            for (const auto& x : r)
              std::printf("  %d: %.0f mm %.4f %.4f %.4f -> %.5g (truth %.5g) %s\n", x.index, x.design.ball_diameter * 1e3,
                          x.design.fin_height, x.design.fill, x.design.speed_fraction, x.predicted->objective, pb.truth(x.design),
                          x.proposal.source.c_str());
          if (trace && seed == 1) {  // the model after 40: each size at the best design's other coordinates
            const optimizer::DesignCoding coding(s.space);
            const std::vector<study::Record> first(r.begin(), r.begin() + 40);
            const auto data = optimizer::training_data(coding, s, first, optimizer::Response::objective);
            optimizer::GpFitSettings fit;
            fit.shared_without = coding.ball_dimension();
            const auto h = optimizer::GaussianProcess::fit(data.X, data.y, data.noise, fit);
            const optimizer::GaussianProcess gp(data.X, data.y, data.noise, h);
            std::printf("  hyper: l =");
            for (int j = 0; j < h.length_scales.size(); ++j) std::printf(" %.3g", h.length_scales(j));
            std::printf(", s1 %.3g, s2 %.3g, noise %.3g (standardised)\n", h.signal_variance, h.shared_variance, h.noise_variance);
            const auto rec = optimizer::recommend(s, first, 1);
            study::Design d = r[rec.best()->index].design;
            for (double size : s.space.ball_diameter.values) {
              d.ball_diameter = size;
              const auto p = gp.predict(coding.encode(d));
              std::printf("  %.0f mm: predicted %.4g (relative sd %.3g), truth %.4g\n", size * 1e3, optimizer::objective_of_rate(s, p.mean),
                          std::sqrt(p.variance) / std::abs(p.mean), pb.truth(d));
            }
          }
          for (int b : budgets) {
            searched[b].push_back(best_evaluated_truth(r, b, pb) / pb.optimum - 1);
            if (b < optimizer::initial_design_size(s)) {
              regret[b].push_back(best_observed_truth(r, b, pb) / pb.optimum - 1);
              continue;
            }
            const std::vector<study::Record> first(r.begin(), r.begin() + std::min<std::size_t>(b, r.size()));
            const auto rec = optimizer::recommend(s, first, s.optimizer.seed);
            regret[b].push_back(pb.truth(r[rec.best()->index].design) / pb.optimum - 1);
          }
        } else {
          s.optimizer.algorithm = m;
          for (int b : budgets) {
            s.optimizer.max_evaluations = b;
            const auto r = run(s, pb, 1000 + seed, b);
            regret[b].push_back(best_observed_truth(r, b, pb) / pb.optimum - 1);
            searched[b].push_back(best_evaluated_truth(r, b, pb) / pb.optimum - 1);
          }
        }
      }
      for (int b : budgets) {
        std::printf("| %s | %d | %.2f %% | %.2f %% | %.2f %% |\n", m.c_str(), b, 100 * quantile(regret[b], 0.5),
                    100 * quantile(regret[b], 0.9), 100 * quantile(searched[b], 0.5));
        if (csv)
          for (std::size_t i = 0; i < regret[b].size(); ++i)
            std::fprintf(csv, "%s,%s,%d,%zu,%.6g,%.6g\n", pb.name.c_str(), m.c_str(), b, i + 1, regret[b][i], searched[b][i]);
      }
      std::fflush(stdout);
    }
  }
  if (csv) std::fclose(csv);

  if (timing) {
    // The surrogate's own time per proposal at 100 evaluations (4 dimensions, 2 % noise).
    study::Study s = base;
    s.optimizer.max_evaluations = 101;
    const Problem pb{"mill-like", 0.02, mill_like, nullptr};
    const auto r = run(s, pb, 7, 100);
    for (const char* a : {"eqi", "aei", "nei", "ei"}) {
      s.optimizer.acquisition = a;
      optimizer::ProposalContext ctx;
      ctx.study = &s;
      optimizer::SurrogateProposer p(ctx);
      std::vector<double> t;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        p.propose(100, r, {});
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::printf("\nproposal time at 100 evaluations (%s): median %.3f s of 3\n", a, quantile(t, 0.5));
    }
  }
  return 0;
}
