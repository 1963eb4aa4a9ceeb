#include "surrogate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <random>

#include "acquisition.h"
#include "maximise.h"
#include "training_data.h"

namespace millopt::optimizer {

namespace {
// A bound on replicates: a design whose posterior standard deviation is below this fraction of
// one evaluation's noise (the information of 1 / 0.5^2 = 4 replicates) is not proposed again.
// With noise, eqi (and ei, aei) keep finding a little improvement in the incumbent's quantile
// by sampling beside it, while a model fitted to such bunched data grows sure that nothing far
// away is better: on the recorded DEM grid (results/surrogate-grid) eqi spent 40 of 60
// evaluations within 0.06 of one design 10 % above the optimum. With the floor the proposals
// go to the edge of what is known, which widens while the incumbent stops changing.
constexpr double replicate_sd_floor = 0.5;
}  // namespace

int initial_design_size(const study::Study& study) {
  if (study.optimizer.initial_designs > 0) return study.optimizer.initial_designs;
  return 2 * (DesignCoding(study.space).dimensions() + 1);
}

SurrogateProposer::SurrogateProposer(const ProposalContext& context)
    : study_(*context.study), context_(context), coding_(study_.space) {
  initial_ = latin_hypercube(initial_design_size(study_), coding_.dimensions(), study_.optimizer.seed,
                             coding_.ball_levels().empty() ? -1 : coding_.ball_dimension(), coding_.ball_levels());
}

Proposed SurrogateProposer::initial(int k) const {
  Proposed p;
  p.design = coding_.decode(initial_.row(k));
  p.provenance.source = "initial";
  p.provenance.proposed_from = 0;
  if (context_.predicted_work) p.provenance.predicted_work = context_.predicted_work(p.design);
  return p;
}


std::optional<Proposed> SurrogateProposer::propose(int k, const std::vector<study::Record>& complete,
                                                   const std::vector<study::Design>& pending) {
  const auto& opt = study_.optimizer;
  if (k >= opt.max_evaluations) return std::nullopt;
  const int n0 = static_cast<int>(initial_.rows());
  if (k < n0) return initial(k);

  const bool pareto = study_.objective == study::ObjectiveKind::pareto;
  const TrainingData data =
      training_data(coding_, study_, complete, pareto ? Response::pareto : Response::objective, pareto_weight(k));
  const int d = coding_.dimensions();
  Proposed p;
  p.provenance.proposed_from = k + 1 - lag();
  for (int i = k + 1 - lag(); i < k; ++i) p.provenance.pending.push_back(i);
  if (data.observed < 2) {  // too little to model: a random design, seeded by the index
    std::mt19937_64 rng(opt.seed * 7919ull + static_cast<unsigned>(k));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Eigen::VectorXd x(d);
    for (int j = 0; j < d; ++j) x(j) = u(rng);
    p.design = coding_.decode(x);
    p.provenance.source = "random";
    return p;
  }

  GpFitSettings fit;
  fit.seed = opt.seed * 1000003u + static_cast<std::uint32_t>(k);
  fit.shared_without = coding_.ball_levels().empty() ? -1 : coding_.ball_dimension();
  GaussianProcess gp(data.X, data.y, data.noise, GaussianProcess::fit(data.X, data.y, data.noise, fit));
  AcquisitionKind kind = AcquisitionKind::eqi;
  acquisition_from_name(opt.acquisition, kind);
  // Pending designs at their believed value (the posterior mean), with the typical noise.
  double tau2 = 0;
  for (int i = 0; i < data.observed; ++i) tau2 += gp.noise_variance(i) / data.observed;
  for (const auto& design : pending) {
    const Eigen::VectorXd u = coding_.encode(design);
    gp = gp.with_observation(u, gp.predict(u).mean, tau2);
  }
  // The believers count as observations for the incumbent too: a pending design then offers no
  // improvement of its own (with the real records only, the predicted optimum kept its
  // improvement however many believers sat on it).
  const Acquisition acquisition(gp, kind, gp.size(), 0.9, 64, fit.seed);

  std::optional<GaussianProcess> power;
  if (study_.max_power > 0) {
    const TrainingData pd = training_data(coding_, study_, complete, Response::power);
    if (pd.observed >= 2)
      power.emplace(pd.X, pd.y, pd.noise, GaussianProcess::fit(pd.X, pd.y, pd.noise, fit));
  }
  // Cost cooling: the exponent falls from 1 after the initial design to 0 at the budget.
  const double alpha = opt.cost_aware && context_.predicted_work
                           ? std::clamp(static_cast<double>(opt.max_evaluations - k) / std::max(1, opt.max_evaluations - n0), 0.0, 1.0)
                           : 0.0;
  double work_ref = 1;
  if (alpha > 0) {
    std::vector<double> w;
    for (const auto& r : complete) w.push_back(context_.predicted_work(r.design));
    std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
    work_ref = w[w.size() / 2];
  }

  double largest_raw = 0;
  bool floor_on = true;
  const auto score = [&](const Eigen::VectorXd& u) {
    const study::Design design = coding_.decode(u);
    if (context_.admissible && !context_.admissible(design)) return 0.0;
    const Eigen::VectorXd snapped = coding_.encode(design);
    for (long i = 0; i < gp.inputs().rows(); ++i)  // the same seed would give the same numbers again
      if ((gp.inputs().row(i).transpose() - snapped).squaredNorm() < 1e-12) return 0.0;
    if (floor_on && gp.predict(snapped).variance < replicate_sd_floor * replicate_sd_floor * tau2) return 0.0;
    double a = acquisition(snapped);
    if (power) {
      const GpPrediction pp = power->predict(snapped);
      a *= normal_cdf((std::log(study_.max_power) - pp.mean) / std::sqrt(pp.variance + 1e-300));
    }
    largest_raw = std::max(largest_raw, a);
    if (alpha > 0) a /= std::pow(std::max(1e-12, context_.predicted_work(design) / work_ref), alpha);
    return a;
  };

  // Each listed ball size in turn, the other coordinates by NLopt.
  Eigen::VectorXd best_u(d);
  double best = maximise_over_levels(score, d, coding_.ball_dimension(), coding_.ball_levels(), best_u);
  if (!(best > 0)) {  // every design is known to within the floor: the acquisition alone decides
    floor_on = false;
    best = maximise_over_levels(score, d, coding_.ball_dimension(), coding_.ball_levels(), best_u);
  }
  const double noise_sd = std::sqrt(tau2);
  if (opt.stop_improvement > 0 && k >= n0 + d && largest_raw < opt.stop_improvement * noise_sd) return std::nullopt;

  p.design = coding_.decode(best_u);
  p.provenance.source = "acquisition";
  p.provenance.acquisition = best;
  const GpPrediction pr = gp.predict(coding_.encode(p.design));
  p.provenance.predicted_objective = pareto ? NAN : objective_of_rate(study_, pr.mean);
  p.provenance.predicted_sd = std::sqrt(pr.variance) / std::abs(pr.mean);  // relative
  if (context_.predicted_work) p.provenance.predicted_work = context_.predicted_work(p.design);
  return p;
}

}  // namespace millopt::optimizer
