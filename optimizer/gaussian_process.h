#pragma once
// A Gaussian process over the unit cube, the surrogate's model of a noisy, expensive response.
//
// Kernel: Matern 5/2 with one length scale per input (ARD). A DEM response is smooth in the
// design but not analytic at the scale of its noise; Matern 5/2 (twice differentiable) is the
// usual choice for such responses (Snoek et al. 2012), where the squared exponential's infinitely
// smooth samples make it overconfident between points.
// With a discrete input (the listed ball sizes) the kernel is the sum of that Matern over every
// input and a second one, with the same length scales, that ignores the discrete input:
//   k = s1 m52(r(x, x')) + s2 m52(r without the ball size).
// A mill's response to speed, filling and fins has the same shape for each ball size, shifted
// and bent a little by the size (the paper's Figs. 7-11). The second term lets an evaluation at
// one size teach the model that shape at every size, the first the size's own offset and
// interactions. With the first term alone, a short length scale along the size makes each size
// learn alone, and a long one makes the model sure that sizes it has barely seen are like their
// neighbours: on the benchmark's mill-like function (bench/surrogate_bench) it then settled on a
// size 3 % worse than the best in most seeds.
//
// Noise: each observation carries its own variance (the DEM's batch-means standard error squared)
// on the diagonal, plus one fitted homoscedastic term. A standard error from two batches is
// itself uncertain by about 70 %, so the fitted term keeps a record whose batches happened to
// agree from being taken as exact.
//
// Input warping (Snoek et al. 2014, "Input warping for Bayesian optimization of non-stationary
// functions"): each continuous input passes through a Kumaraswamy CDF w = 1 - (1 - x^a)^b before
// the kernel, a and b fitted with the other hyperparameters under a log-normal prior centred on
// the identity. One length scale per input over the whole space is otherwise set by the largest
// effect: on the refined DEM grid (results/surrogate-grid-refined) it was 0.63 of the fin range,
// set by the 3-9 mm fins, and smoothed away the optimum's dip at 1.5 mm. A warping that stretches
// one end of a range gives it a shorter effective length scale there.
//
// The outputs are standardised (zero mean, unit variance) before fitting; predictions are in the
// original units. Hyperparameters maximise the log marginal likelihood plus a log-normal prior on
// the length scales (GpFitSettings), multi-start, with NLopt's L-BFGS on the analytic gradient.
#include <Eigen/Dense>
#include <cstdint>

namespace millopt::optimizer {

struct GpHyperparameters {
  Eigen::VectorXd length_scales;  // per input, in unit-cube units
  double signal_variance = 1.0;   // of the standardised output
  double noise_variance = 1e-3;   // fitted term, standardised units, beside each record's own
  // A second component over every input but `shared_without` (-1: none), with the same length
  // scales: the part of the response that every ball size shares (see the kernel above).
  int shared_without = -1;
  double shared_variance = 0.0;
  // Input warping (Snoek et al. 2014): the kernel sees w_j(x_j) = 1 - (1 - x^a_j)^b_j, a
  // Kumaraswamy CDF, instead of x_j. Empty: no warping; else one (a, b) per input, (1, 1) the
  // identity (and always so along the discrete input).
  Eigen::VectorXd warp_a, warp_b;
};

// The warped inputs the kernel sees (x itself without warping).
Eigen::VectorXd warp_inputs(const GpHyperparameters& h, const Eigen::VectorXd& x);

struct GpFitSettings {
  int shared_without = -1;       // the discrete input the shared component leaves out (-1: none)
  int restarts = 4;              // starts besides the default one
  std::uint32_t seed = 1;        // of the restarts' draws
  int max_evaluations = 150;     // of the likelihood, per start
  double min_length_scale = 0.03, max_length_scale = 20.0;
  // Along the discrete input (shared_without): at most the coded span of the list. A longer one
  // makes the model sure that sizes it has not measured near the optimum are like those it has
  // (on the mill-like benchmark it fitted 17 and never tried the best size there).
  double max_discrete_length_scale = 1.0;
  double min_noise_variance = 1e-6, max_noise_variance = 1.0;
  double min_signal_variance = 0.05, max_signal_variance = 20.0;
  // A normal prior on each ln(length scale), median 0.5 (half the coded range; 95 % within
  // 0.19-1.33), so that the fit is a posterior mode, not a maximum likelihood (sd 0: none).
  // Bunched data make the likelihood flat in the long length scales: on the recorded DEM grid
  // (results/surrogate-grid), after 40 evaluations near one design, maximum likelihood fitted
  // 2.2 and 1.9 along fin height and J and predicted the true optimum, a third of the range
  // away, 57 % slower than it is (6.6 standard deviations off); the surrogate never went there.
  // The prior is about as strong as BoTorch's former Gamma(3, 6) (mean 0.5); data that keep
  // showing a long length scale still get one (tests/optimizer/gaussian_process_test.cpp).
  double log_length_scale_prior_mean = -0.6931471805599453, log_length_scale_prior_sd = 0.5;
  // Input warping fitted with the other hyperparameters, on every input but the discrete one:
  // ln a and ln b within +-ln(max_warp), each with a normal prior of sd warp_prior_sd centred
  // on the identity (BoTorch's Warp: log-normal, variance 0.75).
  // Off by default: on the refined DEM grid it lowered eqi's median regret at 64 evaluations
  // (2.7 -> 2.3 %) but raised it at 20-60 (20: 3.9 -> 5.2 %, 90th percentile 7.2 -> 12.8 %), where
  // the shipped studies' budgets lie, and doubled the valley's 90th percentile at 30
  // (bench/README.md, "Input warping"): not a clear gain, and it moves the recommendations of
  // committed runs.
  bool warp = false;
  double max_warp = 10.0, warp_prior_sd = 0.866;
};

struct GpPrediction {
  double mean = 0.0;
  double variance = 0.0;  // of the latent function, without observation noise
};

// Matern 5/2 correlation at scaled distance r.
double matern52(double r);

class GaussianProcess {
 public:
  // X: n x d inputs in [0,1]^d; y: n outputs; known_noise: each output's own variance (>= 0).
  GaussianProcess(Eigen::MatrixXd X, Eigen::VectorXd y, Eigen::VectorXd known_noise, GpHyperparameters h);

  // Maximum marginal likelihood hyperparameters for these data.
  static GpHyperparameters fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& known_noise,
                               const GpFitSettings& settings = {});

  GpPrediction predict(const Eigen::VectorXd& x) const;
  // Posterior covariance of the latent function between two inputs.
  double covariance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  // Posterior covariance matrix at the rows of Xs.
  Eigen::MatrixXd covariance(const Eigen::MatrixXd& Xs) const;
  // Posterior covariance between x and each training input.
  Eigen::VectorXd cross_covariance(const Eigen::VectorXd& x) const;
  // Posterior covariance of the latent function at the training inputs.
  Eigen::MatrixXd training_covariance() const;

  // The same model with one more observation, the same hyperparameters and standardisation
  // (kriging believer).
  GaussianProcess with_observation(const Eigen::VectorXd& x, double y, double noise_variance) const;

  double log_marginal_likelihood() const { return lml_; }
  const GpHyperparameters& hyperparameters() const { return h_; }
  const Eigen::MatrixXd& inputs() const { return X_; }
  const Eigen::VectorXd& outputs() const { return y_; }
  const Eigen::VectorXd& known_noise() const { return noise_; }
  // Total noise variance of observation i in original units: its own plus the fitted term.
  double noise_variance(int i) const { return noise_(i) + h_.noise_variance * scale_ * scale_; }
  double fitted_noise_variance() const { return h_.noise_variance * scale_ * scale_; }
  int size() const { return static_cast<int>(X_.rows()); }

 private:
  void condition();  // factorises K for the data and the standardisation set
  double prior(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;  // standardised units
  Eigen::VectorXd prior_column(const Eigen::VectorXd& x) const;
  Eigen::VectorXd total_noise_standardised() const;

  Eigen::MatrixXd X_, Xw_;  // inputs, and as the kernel sees them (warped)
  Eigen::VectorXd y_, noise_;
  GpHyperparameters h_;
  double offset_ = 0.0, scale_ = 1.0;  // standardisation
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd alpha_;  // K^-1 (y - offset) / scale
  double lml_ = 0.0;
};

// Log marginal likelihood of standardised outputs for log-hyperparameters
// theta = (log l_1..d, log signal variance, log noise variance[, log shared variance]
//          [, log a, log b of each input but shared_without, in order]), and its
// gradient when asked. The shared variance is there when shared_without >= 0; the inputs are
// warped when theta holds the warping's parameters (its length says so).
double gp_log_marginal_likelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y_standardised,
                                  const Eigen::VectorXd& noise_standardised, const Eigen::VectorXd& theta,
                                  Eigen::VectorXd* gradient, int shared_without = -1);

}  // namespace millopt::optimizer
