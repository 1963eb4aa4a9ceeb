#include "gaussian_process.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>

namespace millopt::optimizer {

namespace {

constexpr double sqrt5 = 2.23606797749978969641;
constexpr double jitter = 1e-10;  // on the standardised diagonal, for round-off

// Scaled distance over every input, and over every input but `skip`.
void scaled_distances(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& l, int skip, double& all,
                      double& shared) {
  double s = 0, sk = 0;
  for (long j = 0; j < a.size(); ++j) {
    const double u = (a(j) - b(j)) / l(j);
    s += u * u;
    if (j == skip) sk = u * u;
  }
  all = std::sqrt(s);
  shared = std::sqrt(std::max(0.0, s - sk));
}

// The kernel at inputs already warped.
double kernel(const GpHyperparameters& h, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double r, rs;
  scaled_distances(a, b, h.length_scales, h.shared_without, r, rs);
  return h.signal_variance * matern52(r) + (h.shared_without >= 0 ? h.shared_variance * matern52(rs) : 0.0);
}

// Inputs are kept off 0 and 1 by this much before warping, where the derivatives in ln a, ln b
// are singular (as BoTorch does).
constexpr double warp_eps = 1e-7;

// Kumaraswamy CDF w = 1 - (1 - x^a)^b, and its derivatives in ln a and ln b.
double kumaraswamy(double x, double a, double b, double* d_log_a = nullptr, double* d_log_b = nullptr) {
  x = warp_eps + (1 - 2 * warp_eps) * std::clamp(x, 0.0, 1.0);
  const double p = std::pow(x, a), q = 1 - p, qb = std::pow(q, b);
  if (d_log_a) *d_log_a = a * b * (qb / q) * p * std::log(x);
  if (d_log_b) *d_log_b = -b * qb * std::log(q);
  return 1 - qb;
}

int base_parameters(long d, int shared_without) { return static_cast<int>(d) + (shared_without >= 0 ? 3 : 2); }

// Hyperparameters from theta = (log l, log signal variance, log noise variance[, log shared]
// [, log a, log b of each input but shared_without]).
GpHyperparameters from_theta(const Eigen::VectorXd& theta, long d, int shared_without) {
  GpHyperparameters h;
  h.length_scales = theta.head(d).array().exp().matrix();
  h.signal_variance = std::exp(theta(d));
  h.noise_variance = std::exp(theta(d + 1));
  h.shared_without = shared_without;
  if (shared_without >= 0) h.shared_variance = std::exp(theta(d + 2));
  long k = base_parameters(d, shared_without);
  if (theta.size() > k) {
    h.warp_a = h.warp_b = Eigen::VectorXd::Ones(d);
    for (long j = 0; j < d; ++j) {
      if (j == shared_without) continue;
      h.warp_a(j) = std::exp(theta(k++));
      h.warp_b(j) = std::exp(theta(k++));
    }
  }
  return h;
}

}  // namespace

double matern52(double r) { return (1.0 + sqrt5 * r + 5.0 / 3.0 * r * r) * std::exp(-sqrt5 * r); }

Eigen::VectorXd warp_inputs(const GpHyperparameters& h, const Eigen::VectorXd& x) {
  if (h.warp_a.size() == 0) return x;
  Eigen::VectorXd w = x;
  for (long j = 0; j < x.size(); ++j)
    if (j != h.shared_without) w(j) = kumaraswamy(x(j), h.warp_a(j), h.warp_b(j));
  return w;
}

double gp_log_marginal_likelihood(const Eigen::MatrixXd& X0, const Eigen::VectorXd& y, const Eigen::VectorXd& noise,
                                  const Eigen::VectorXd& theta, Eigen::VectorXd* gradient, int shared_without) {
  const long n = X0.rows(), d = X0.cols();
  const int base = base_parameters(d, shared_without);
  const bool shared = shared_without >= 0;
  const bool warp = theta.size() > base;
  if (warp && theta.size() != base + 2 * (d - (shared ? 1 : 0)))
    throw std::invalid_argument("gp_log_marginal_likelihood: theta holds neither no warping nor one (a, b) per input");
  const GpHyperparameters h = from_theta(theta, d, shared_without);
  // The warped inputs, and their derivatives in each warping parameter (column k - base).
  Eigen::MatrixXd X = X0, dW;
  std::vector<long> warp_input;  // the input of each warping parameter
  if (warp) {
    dW.setZero(n, theta.size() - base);
    for (long j = 0, k = 0; j < d; ++j) {
      if (j == shared_without) continue;
      for (long i = 0; i < n; ++i) X(i, j) = kumaraswamy(X0(i, j), h.warp_a(j), h.warp_b(j), &dW(i, k), &dW(i, k + 1));
      warp_input.push_back(j);
      warp_input.push_back(j);
      k += 2;
    }
  }
  Eigen::MatrixXd K(n, n), R1(n, n), R2(n, n), D1(n, n), D2(n, n);
  for (long a = 0; a < n; ++a)
    for (long b = 0; b <= a; ++b) {
      double r, rs;
      scaled_distances(X.row(a), X.row(b), h.length_scales, shared_without, r, rs);
      R1(a, b) = R1(b, a) = matern52(r);
      R2(a, b) = R2(b, a) = shared ? matern52(rs) : 0.0;
      // d m52 / d log l_j = 5/3 (1 + sqrt5 r) exp(-sqrt5 r) (dx_j / l_j)^2, the common factor here
      D1(a, b) = D1(b, a) = 5.0 / 3.0 * (1.0 + sqrt5 * r) * std::exp(-sqrt5 * r);
      D2(a, b) = D2(b, a) = shared ? 5.0 / 3.0 * (1.0 + sqrt5 * rs) * std::exp(-sqrt5 * rs) : 0.0;
      K(a, b) = K(b, a) = h.signal_variance * R1(a, b) + h.shared_variance * R2(a, b);
    }
  K.diagonal().array() += noise.array() + h.noise_variance + jitter;
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  const Eigen::VectorXd alpha = llt.solve(y);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  const double lml = -0.5 * y.dot(alpha) - 0.5 * log_det - 0.5 * static_cast<double>(n) * std::log(2 * M_PI);
  if (gradient) {
    // d lml / d theta_j = 1/2 tr((alpha alpha^T - K^-1) dK/dtheta_j)
    const Eigen::MatrixXd W = alpha * alpha.transpose() - llt.solve(Eigen::MatrixXd::Identity(n, n));
    gradient->setZero(theta.size());
    for (long a = 0; a < n; ++a)
      for (long b = 0; b < n; ++b) {
        for (long j = 0; j < d; ++j) {
          const double u = (X(a, j) - X(b, j)) / h.length_scales(j);
          const double dk = h.signal_variance * D1(a, b) + (j == shared_without ? 0.0 : h.shared_variance * D2(a, b));
          (*gradient)(j) += 0.5 * W(a, b) * dk * u * u;
        }
        // Warping: dK/du_j = -dk u_j, du_j = (dw_a - dw_b) / l_j.
        for (long k = 0; k < static_cast<long>(warp_input.size()); ++k) {
          const long j = warp_input[k];
          const double u = (X(a, j) - X(b, j)) / h.length_scales(j);
          const double dk = h.signal_variance * D1(a, b) + h.shared_variance * D2(a, b);
          (*gradient)(base + k) -= 0.5 * W(a, b) * dk * u * (dW(a, k) - dW(b, k)) / h.length_scales(j);
        }
        (*gradient)(d) += 0.5 * W(a, b) * h.signal_variance * R1(a, b);
        if (shared) (*gradient)(d + 2) += 0.5 * W(a, b) * h.shared_variance * R2(a, b);
      }
    (*gradient)(d + 1) = 0.5 * W.trace() * h.noise_variance;
  }
  return lml;
}

GaussianProcess::GaussianProcess(Eigen::MatrixXd X, Eigen::VectorXd y, Eigen::VectorXd known_noise, GpHyperparameters h)
    : X_(std::move(X)), y_(std::move(y)), noise_(std::move(known_noise)), h_(std::move(h)) {
  const long n = X_.rows();
  if (y_.size() != n || noise_.size() != n || h_.length_scales.size() != X_.cols())
    throw std::invalid_argument("GaussianProcess: inputs, outputs, noise and length scales disagree in size");
  if (n == 0) throw std::invalid_argument("GaussianProcess: no observations");
  offset_ = y_.mean();
  const double var = n > 1 ? (y_.array() - offset_).square().sum() / static_cast<double>(n - 1) : 0.0;
  scale_ = var > 0 ? std::sqrt(var) : 1.0;
  Xw_ = X_;
  for (long i = 0; i < n; ++i) Xw_.row(i) = warp_inputs(h_, X_.row(i).transpose()).transpose();
  condition();
}

void GaussianProcess::condition() {
  const long n = X_.rows();
  Eigen::MatrixXd K(n, n);
  for (long a = 0; a < n; ++a)
    for (long b = 0; b <= a; ++b) K(a, b) = K(b, a) = kernel(h_, Xw_.row(a), Xw_.row(b));
  K.diagonal().array() += noise_.array() / (scale_ * scale_) + h_.noise_variance + jitter;
  llt_.compute(K);
  if (llt_.info() != Eigen::Success) throw std::runtime_error("GaussianProcess: covariance not positive definite");
  const Eigen::VectorXd ys = (y_.array() - offset_) / scale_;
  alpha_ = llt_.solve(ys);
  const double log_det = 2.0 * llt_.matrixL().toDenseMatrix().diagonal().array().log().sum();
  lml_ = -0.5 * ys.dot(alpha_) - 0.5 * log_det - 0.5 * static_cast<double>(n) * std::log(2 * M_PI);
}

double GaussianProcess::prior(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  return kernel(h_, warp_inputs(h_, a), warp_inputs(h_, b));
}

Eigen::VectorXd GaussianProcess::prior_column(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd w = warp_inputs(h_, x);
  Eigen::VectorXd k(X_.rows());
  for (long i = 0; i < X_.rows(); ++i) k(i) = kernel(h_, w, Xw_.row(i));
  return k;
}

GpPrediction GaussianProcess::predict(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd k = prior_column(x);
  const Eigen::VectorXd v = llt_.matrixL().solve(k);
  const double var = std::max(0.0, prior(x, x) - v.squaredNorm());
  return {offset_ + scale_ * k.dot(alpha_), var * scale_ * scale_};
}

double GaussianProcess::covariance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  const Eigen::VectorXd ka = prior_column(a), kb = prior_column(b);
  return (prior(a, b) - ka.dot(llt_.solve(kb))) * scale_ * scale_;
}

Eigen::MatrixXd GaussianProcess::covariance(const Eigen::MatrixXd& Xs) const {
  const long m = Xs.rows();
  Eigen::MatrixXd Ks(X_.rows(), m), prior_ss(m, m);
  for (long j = 0; j < m; ++j) {
    Ks.col(j) = prior_column(Xs.row(j));
    for (long i = 0; i <= j; ++i) prior_ss(i, j) = prior_ss(j, i) = prior(Xs.row(i), Xs.row(j));
  }
  const Eigen::MatrixXd V = llt_.matrixL().solve(Ks);
  return (prior_ss - V.transpose() * V) * scale_ * scale_;
}

Eigen::VectorXd GaussianProcess::cross_covariance(const Eigen::VectorXd& x) const {
  // Cov(f(x), f(X)) = k - S K^-1 k with S the signal part of K = S + N; S K^-1 = I - N K^-1
  // gives N K^-1 k, one solve.
  const Eigen::VectorXd v = llt_.solve(prior_column(x));
  return (total_noise_standardised().array() * v.array()).matrix() * (scale_ * scale_);
}

Eigen::MatrixXd GaussianProcess::training_covariance() const {
  // S - S K^-1 S = N - N K^-1 N, by the same identity.
  const Eigen::VectorXd n = total_noise_standardised();
  const Eigen::MatrixXd N = n.asDiagonal();
  return (Eigen::MatrixXd(N) - n.asDiagonal() * llt_.solve(N)) * (scale_ * scale_);
}

Eigen::VectorXd GaussianProcess::total_noise_standardised() const {
  return (noise_.array() / (scale_ * scale_) + h_.noise_variance + jitter).matrix();
}

GaussianProcess GaussianProcess::with_observation(const Eigen::VectorXd& x, double y, double noise_variance) const {
  // The same standardisation, so that the believed point changes the model only near it.
  GaussianProcess g = *this;
  g.X_.conservativeResize(X_.rows() + 1, Eigen::NoChange);
  g.X_.row(X_.rows()) = x.transpose();
  g.Xw_.conservativeResize(Xw_.rows() + 1, Eigen::NoChange);
  g.Xw_.row(Xw_.rows()) = warp_inputs(h_, x).transpose();
  g.y_.conservativeResize(y_.size() + 1);
  g.y_(y_.size()) = y;
  g.noise_.conservativeResize(noise_.size() + 1);
  g.noise_(noise_.size()) = noise_variance;
  g.condition();
  return g;
}

GpHyperparameters GaussianProcess::fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& known_noise,
                                       const GpFitSettings& s) {
  const long n = X.rows(), d = X.cols();
  if (n == 0 || y.size() != n || known_noise.size() != n) throw std::invalid_argument("GaussianProcess::fit: sizes disagree");
  const double offset = y.mean();
  const double var = n > 1 ? (y.array() - offset).square().sum() / static_cast<double>(n - 1) : 0.0;
  const double scale = var > 0 ? std::sqrt(var) : 1.0;
  const Eigen::VectorXd ys = (y.array() - offset) / scale;
  const Eigen::VectorXd ns = known_noise / (scale * scale);

  const bool shared = s.shared_without >= 0;
  const long base = base_parameters(d, s.shared_without);
  const long np = base + (s.warp ? 2 * (d - (shared ? 1 : 0)) : 0);
  std::vector<double> lower(np), upper(np);
  for (long k = base; k < np; ++k) {
    lower[k] = -std::log(s.max_warp);
    upper[k] = std::log(s.max_warp);
  }
  for (long j = 0; j < d; ++j) {
    lower[j] = std::log(s.min_length_scale);
    upper[j] = std::log(j == s.shared_without ? s.max_discrete_length_scale : s.max_length_scale);
  }
  lower[d] = std::log(s.min_signal_variance);
  upper[d] = std::log(s.max_signal_variance);
  lower[d + 1] = std::log(s.min_noise_variance);
  upper[d + 1] = std::log(s.max_noise_variance);
  if (shared) {
    lower[d + 2] = std::log(s.min_signal_variance);
    upper[d + 2] = std::log(s.max_signal_variance);
  }

  struct Data {
    const Eigen::MatrixXd* X;
    const Eigen::VectorXd *y, *noise;
    int shared_without;
    long d, base;
    double prior_mean, prior_sd;
    double warp_prior_sd;
  } data{&X, &ys, &ns, s.shared_without, d, base, s.log_length_scale_prior_mean, s.log_length_scale_prior_sd, s.warp_prior_sd};
  const auto objective = [](const std::vector<double>& t, std::vector<double>& grad, void* p) {
    const Data& dd = *static_cast<Data*>(p);
    const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<long>(t.size()));
    Eigen::VectorXd g;
    double v =
        gp_log_marginal_likelihood(*dd.X, *dd.y, *dd.noise, theta, grad.empty() ? nullptr : &g, dd.shared_without);
    if (dd.prior_sd > 0 && std::isfinite(v))  // the length scales' prior: a MAP fit
      for (long j = 0; j < dd.d; ++j) {
        const double z = (theta(j) - dd.prior_mean) / dd.prior_sd;
        v -= 0.5 * z * z;
        if (!grad.empty()) g(j) -= z / dd.prior_sd;
      }
    if (dd.warp_prior_sd > 0 && std::isfinite(v))  // the warping's prior, centred on the identity (none: no warping)
      for (long k = dd.base; k < theta.size(); ++k) {
        const double z = theta(k) / dd.warp_prior_sd;
        v -= 0.5 * z * z;
        if (!grad.empty()) g(k) -= z / dd.warp_prior_sd;
      }
    if (!grad.empty()) {
      for (std::size_t k = 0; k < grad.size(); ++k) grad[k] = std::isfinite(v) ? g(static_cast<long>(k)) : 0.0;
    }
    return std::isfinite(v) ? v : -1e300;
  };

  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> best_theta;
  double best = -std::numeric_limits<double>::infinity();
  for (int start = 0; start <= s.restarts; ++start) {
    std::vector<double> t(np);
    if (start == 0) {  // the default: a third of the cube, unit signal (split when shared), small noise
      for (long j = 0; j < d; ++j) t[j] = std::log(0.3);
      t[d] = shared ? std::log(0.5) : 0.0;
      t[d + 1] = std::log(1e-2);
      if (shared) t[d + 2] = std::log(0.5);
      for (long k = base; k < np; ++k) t[k] = 0.0;  // the identity
    } else {
      for (long j = 0; j < base; ++j) t[j] = lower[j] + u(rng) * (upper[j] - lower[j]);
      // The warping's start within its prior's sd of the identity, not anywhere in its bounds.
      for (long k = base; k < np; ++k) t[k] = s.warp_prior_sd * (2 * u(rng) - 1);
    }
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(np));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_max_objective(objective, &data);
    opt.set_maxeval(s.max_evaluations);
    opt.set_ftol_rel(1e-7);
    double v = -std::numeric_limits<double>::infinity();
    try {
      opt.optimize(t, v);
    } catch (const std::exception&) {
      // roundoff_limited and friends: t holds the last point, whose value is evaluated below.
      Eigen::Map<const Eigen::VectorXd> theta(t.data(), np);
      v = gp_log_marginal_likelihood(X, ys, ns, theta, nullptr, s.shared_without);
    }
    if (std::isfinite(v) && v > best) {
      best = v;
      best_theta = t;
    }
  }
  if (best_theta.empty()) throw std::runtime_error("GaussianProcess::fit: no start gave a finite likelihood");
  return from_theta(Eigen::Map<const Eigen::VectorXd>(best_theta.data(), np), d, s.shared_without);
}

}  // namespace millopt::optimizer
