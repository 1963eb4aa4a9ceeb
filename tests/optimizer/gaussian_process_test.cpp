// The Gaussian process against closed forms: the posterior of two observations written out by
// hand, the likelihood's gradient against finite differences, and the fit recovering the length
// scales of the process that drew the data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "optimizer/gaussian_process.h"

namespace millopt::optimizer {
namespace {

GpHyperparameters hyper(std::initializer_list<double> l, double signal, double noise) {
  GpHyperparameters h;
  h.length_scales = Eigen::Map<const Eigen::VectorXd>(l.begin(), static_cast<long>(l.size()));
  h.signal_variance = signal;
  h.noise_variance = noise;
  return h;
}

TEST(GaussianProcess, Matern52AtKnownDistances) {
  EXPECT_DOUBLE_EQ(matern52(0.0), 1.0);
  // (1 + sqrt5 + 5/3) exp(-sqrt5) at r = 1
  EXPECT_NEAR(matern52(1.0), (1 + std::sqrt(5.0) + 5.0 / 3.0) * std::exp(-std::sqrt(5.0)), 1e-15);
  EXPECT_NEAR(matern52(3.0), (1 + 3 * std::sqrt(5.0) + 15.0) * std::exp(-3 * std::sqrt(5.0)), 1e-15);
  EXPECT_LT(matern52(3.0), matern52(2.9));
}

// Two observations with their own noise: mean and variance from the 2 x 2 inverse, by hand.
TEST(GaussianProcess, TwoPointPosteriorMatchesTheClosedForm) {
  Eigen::MatrixXd X(2, 1);
  X << 0.2, 0.5;
  Eigen::VectorXd y(2), noise(2);
  y << 1.0, 3.0;
  noise << 0.04, 0.25;  // known variances, original units
  const double l = 0.3, s2 = 1.5, n2 = 0.01;
  const GaussianProcess gp(X, y, noise, hyper({l}, s2, n2));
  // Standardisation: offset 2, scale sqrt(2) (sample sd of {1, 3}).
  const double off = 2.0, sc = std::sqrt(2.0);
  const double k12 = s2 * matern52(0.3 / l);
  const double a = s2 + noise(0) / (sc * sc) + n2 + 1e-10, d = s2 + noise(1) / (sc * sc) + n2 + 1e-10;
  const double det = a * d - k12 * k12;
  const double ys0 = (1.0 - off) / sc, ys1 = (3.0 - off) / sc;
  for (double x : {0.0, 0.2, 0.35, 0.5, 0.9}) {
    const double k1 = s2 * matern52(std::abs(x - 0.2) / l), k2 = s2 * matern52(std::abs(x - 0.5) / l);
    // K^-1 = [d -k12; -k12 a] / det
    const double w1 = (d * k1 - k12 * k2) / det, w2 = (-k12 * k1 + a * k2) / det;
    const double mean = off + sc * (w1 * ys0 + w2 * ys1);
    const double var = sc * sc * (s2 - (w1 * k1 + w2 * k2));
    const GpPrediction p = gp.predict(Eigen::VectorXd::Constant(1, x));
    EXPECT_NEAR(p.mean, mean, 1e-12) << "x = " << x;
    EXPECT_NEAR(p.variance, var, 1e-12) << "x = " << x;
  }
  // The noisier point is pulled further towards the other: its posterior variance exceeds the
  // quieter one's.
  EXPECT_GT(gp.predict(Eigen::VectorXd::Constant(1, 0.5)).variance, gp.predict(Eigen::VectorXd::Constant(1, 0.2)).variance);
}

TEST(GaussianProcess, CovarianceFormsAgree) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd X(6, 2);
  Eigen::VectorXd y(6), noise(6);
  for (int i = 0; i < 6; ++i) {
    X.row(i) << u(rng), u(rng);
    y(i) = std::sin(3 * X(i, 0)) + X(i, 1);
    noise(i) = 0.01 * (1 + i);
  }
  const GaussianProcess gp(X, y, noise, hyper({0.4, 0.7}, 1.0, 1e-3));
  const Eigen::MatrixXd train = gp.training_covariance(), direct = gp.covariance(X);
  EXPECT_LT((train - direct).cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::VectorXd x = (Eigen::VectorXd(2) << 0.3, 0.6).finished();
  const Eigen::VectorXd cross = gp.cross_covariance(x);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(cross(i), gp.covariance(x, X.row(i).transpose()), 1e-9);
  EXPECT_NEAR(gp.covariance(x, x), gp.predict(x).variance, 1e-12);
}

TEST(GaussianProcess, LikelihoodGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 12;
  Eigen::MatrixXd X(n, 3);
  Eigen::VectorXd y(n), noise(n);
  for (int i = 0; i < n; ++i) {
    X.row(i) << u(rng), u(rng), u(rng);
    y(i) = std::cos(4 * X(i, 0)) * X(i, 1) + 0.1 * u(rng);
    noise(i) = 0.02 * u(rng);
  }
  y = (y.array() - y.mean()) / std::sqrt((y.array() - y.mean()).square().sum() / (n - 1));
  // Without and with the component shared across input 0 (the ball size's place).
  for (int shared : {-1, 0}) {
    Eigen::VectorXd theta(shared >= 0 ? 6 : 5);
    theta.head(5) << std::log(0.3), std::log(0.8), std::log(2.0), std::log(1.3), std::log(0.05);
    if (shared >= 0) theta(5) = std::log(0.7);
    // The analytic gradient against central differences, component by component.
    const auto expect_gradient = [&](const Eigen::VectorXd& t, const char* label) {
      Eigen::VectorXd g;
      gp_log_marginal_likelihood(X, y, noise, t, &g, shared);
      for (int j = 0; j < t.size(); ++j) {
        Eigen::VectorXd up = t, down = t;
        up(j) += 1e-6;
        down(j) -= 1e-6;
        const double fd = (gp_log_marginal_likelihood(X, y, noise, up, nullptr, shared) -
                           gp_log_marginal_likelihood(X, y, noise, down, nullptr, shared)) / 2e-6;
        EXPECT_NEAR(g(j), fd, 1e-5 * std::max(1.0, std::abs(fd))) << label << "component " << j << ", shared " << shared;
      }
    };
    expect_gradient(theta, "");
    // With the inputs warped: (ln a, ln b) of each input but the shared one, away from the identity.
    Eigen::VectorXd tw(theta.size() + (shared >= 0 ? 4 : 6));
    tw.head(theta.size()) = theta;
    for (long k = theta.size(); k < tw.size(); ++k) tw(k) = 0.3 * std::sin(1.7 * static_cast<double>(k));
    expect_gradient(tw, "warped, ");
  }
}

// Samples of a known process (short length scale along x0, long along x1, noise 1e-3 of the
// signal): the fit finds the short one short and the long one long.
TEST(GaussianProcess, FitRecoversTheLengthScalesOfTheSamplingProcess) {
  const int n = 90;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> z(0, 1);
  Eigen::MatrixXd X(n, 2);
  for (int i = 0; i < n; ++i) X.row(i) << u(rng), u(rng);
  const double l0 = 0.15, l1 = 1.2;
  Eigen::MatrixXd K(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double r = std::hypot((X(a, 0) - X(b, 0)) / l0, (X(a, 1) - X(b, 1)) / l1);
      K(a, b) = matern52(r) + (a == b ? 1e-3 : 0.0);
    }
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(K).matrixL();
  Eigen::VectorXd e(n);
  for (int i = 0; i < n; ++i) e(i) = z(rng);
  const Eigen::VectorXd y = L * e;
  const GpHyperparameters h = GaussianProcess::fit(X, y, Eigen::VectorXd::Zero(n));
  EXPECT_GT(h.length_scales(0), l0 / 1.6);
  EXPECT_LT(h.length_scales(0), l0 * 1.6);
  EXPECT_GT(h.length_scales(1), 0.6);
  // The fit is at least as likely as the truth (in the fit's own standardised units).
  const GaussianProcess fitted(X, y, Eigen::VectorXd::Zero(n), h);
  const double sd = std::sqrt((y.array() - y.mean()).square().sum() / (n - 1));
  GaussianProcess truth(X, y, Eigen::VectorXd::Zero(n), hyper({l0, l1}, 1.0 / (sd * sd), 1e-3 / (sd * sd)));
  EXPECT_GE(fitted.log_marginal_likelihood(), truth.log_marginal_likelihood() - 1e-6);
}

// Data bunched along x1 (every point within 0.02 of x1 = 0.9), varying along x0 only: the
// likelihood cannot see a length scale along x1 and, alone, runs it to its bound (20); the
// prior keeps it near half the range, so the model stays unsure away from the bunch.
TEST(GaussianProcess, BunchedDataDoNotGiveAnUnboundedLengthScale) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd X(30, 2);
  Eigen::VectorXd y(30);
  for (long i = 0; i < X.rows(); ++i) {
    X.row(i) << u(rng), 0.9 + 0.02 * u(rng);
    y(i) = std::sin(3 * X(i, 0));
  }
  const Eigen::VectorXd noise = Eigen::VectorXd::Constant(30, 1e-4);
  const GpHyperparameters h = GaussianProcess::fit(X, y, noise);
  EXPECT_LT(h.length_scales(1), 2.0);
  const GaussianProcess gp(X, y, noise, h);
  EXPECT_GT(std::sqrt(gp.predict(Eigen::Vector2d(0.5, 0.3)).variance), 0.1) << "sure, far from the bunch";
}

TEST(GaussianProcess, BelievedObservationKeepsTheMeanAndShrinksTheVariance) {
  Eigen::MatrixXd X(3, 1);
  X << 0.1, 0.5, 0.9;
  const Eigen::VectorXd y = (Eigen::VectorXd(3) << 1.0, 0.2, 0.7).finished();
  const GaussianProcess gp(X, y, Eigen::VectorXd::Constant(3, 1e-4), hyper({0.3}, 1.0, 1e-4));
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.3);
  const GpPrediction before = gp.predict(x);
  const GaussianProcess believer = gp.with_observation(x, before.mean, 1e-4);
  const GpPrediction after = believer.predict(x);
  EXPECT_NEAR(after.mean, before.mean, 1e-3 * std::abs(before.mean));
  EXPECT_LT(after.variance, 0.05 * before.variance);
}


// Samples of a function smooth in a warped input, f(w(x)) = sin(2 pi w) with w the Kumaraswamy
// CDF of a = 0.4, b = 1 (so w = x^0.4: half the variation within x < 0.18), noise 1e-4: the fit's
// warping recovers w to within 0.08 over the range, and it predicts held-out points better than
// the same fit without warping (one stationary length scale, which the steep part sets).
TEST(GaussianProcess, WarpedFitRecoversAKnownWarping) {
  const auto w_true = [](double x) { return std::pow(x, 0.4); };
  const auto f = [&](double x) { return std::sin(2 * M_PI * w_true(x)); };
  const int n = 30;
  Eigen::MatrixXd X(n, 1);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    X(i, 0) = (i + 0.5) / n;
    y(i) = f(X(i, 0));
  }
  const Eigen::VectorXd noise = Eigen::VectorXd::Constant(n, 1e-4);
  GpFitSettings warp;
  warp.warp = true;
  const GpHyperparameters h = GaussianProcess::fit(X, y, noise, warp);
  ASSERT_EQ(h.warp_a.size(), 1);
  for (double x : {0.02, 0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double w = warp_inputs(h, Eigen::VectorXd::Constant(1, x))(0);
    EXPECT_NEAR(w, w_true(x), 0.08) << "at x " << x << " (a " << h.warp_a(0) << ", b " << h.warp_b(0) << ")";
  }
  GpFitSettings plain;
  plain.warp = false;
  const GaussianProcess warped(X, y, noise, h), stationary(X, y, noise, GaussianProcess::fit(X, y, noise, plain));
  double e_warped = 0, e_stationary = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, (i + 0.5) / 200);
    e_warped += std::pow(warped.predict(x).mean - f(x(0)), 2);
    e_stationary += std::pow(stationary.predict(x).mean - f(x(0)), 2);
  }
  EXPECT_LT(e_warped, 0.5 * e_stationary);
}

}  // namespace
}  // namespace millopt::optimizer
