#pragma once
// Acquisition functions for minimising a noisy objective with a Gaussian process, each testable
// alone against a closed form or a numerical integral (tests/optimizer/acquisition_test.cpp).
//
//   ei   expected improvement below the best posterior mean of the evaluated designs ("plug-in"):
//        the noiseless EI of Jones et al. (1998) with a noise-robust incumbent.
//   aei  augmented EI (Huang et al. 2006): EI below the posterior mean of the evaluated design
//        that minimises mean + sd, times 1 - tau / sqrt(s^2 + tau^2), which stops it from
//        re-sampling a design whose uncertainty is only noise.
//   eqi  expected quantile improvement (Picheny et al. 2013): the improvement of the beta-quantile
//        of the posterior that one more observation with noise tau^2 would bring.
//   nei  noisy EI (Letham et al. 2019): the noiseless EI averaged over joint posterior draws of
//        the evaluated designs' true values, the draw's best as incumbent, conditioned on the draw.
// Which one the surrogate uses is a study setting; bench/surrogate_bench measured them (docs/optimisation.md).
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "gaussian_process.h"

namespace millopt::optimizer {

enum class AcquisitionKind { ei, aei, eqi, nei };
const char* acquisition_name(AcquisitionKind k);
bool acquisition_from_name(const std::string& name, AcquisitionKind& out);

double normal_pdf(double z);
double normal_cdf(double z);
double normal_quantile(double p);  // inverse of normal_cdf, p in (0, 1)

// E[max(best - f, 0)] for f ~ N(mean, sd^2).
double expected_improvement(double mean, double sd, double best);

// The acquisition of one model at any input; larger is better. Built once per proposal: the
// incumbent (and, for nei, the joint draws) come from the model's training inputs, of which the
// first `evaluated` are real observations (the rest are pending designs with believed values).
class Acquisition {
 public:
  Acquisition(const GaussianProcess& model, AcquisitionKind kind, int evaluated, double eqi_beta = 0.9,
              int nei_samples = 64, std::uint32_t seed = 1);
  double operator()(const Eigen::VectorXd& x) const;
  double incumbent() const { return incumbent_; }  // the best value the improvement is measured from
  // Noise variance assumed for a new observation (the mean of the evaluated ones' total noise).
  double new_noise_variance() const { return tau2_; }

 private:
  const GaussianProcess& gp_;
  AcquisitionKind kind_;
  int evaluated_;
  double beta_, incumbent_ = 0.0, tau2_ = 0.0;
  // nei: draws of f at the evaluated inputs, their minima, and Sigma^-1 (draw - mean).
  Eigen::LDLT<Eigen::MatrixXd> sigma_;
  std::vector<double> draw_best_;
  Eigen::MatrixXd weights_;  // n x samples
};

}  // namespace millopt::optimizer
