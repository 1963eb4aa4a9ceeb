#include "grinding/kinetics.h"

#include <Eigen/Dense>
#include <cmath>

namespace millopt::grinding {

double GrindingCurveModel::d50_at(double t) const {
  return limit_d50 + (initial_d50 - limit_d50) * std::exp(-grinding_rate * std::sqrt(t));  // paper Eq. 12
}

double GrindingCurveModel::time_to(double target) const {
  if (!(target > limit_d50))
    throw UnreachableTarget("target D50 " + std::to_string(target) + " m is at or below the grinding limit D_l = " +
                            std::to_string(limit_d50) + " m (Eq. 12 approaches D_l only as t -> infinity)");
  if (target > initial_d50)
    throw UnreachableTarget("target D50 " + std::to_string(target) + " m is above the initial D50 " +
                            std::to_string(initial_d50) + " m");
  const double root = std::log((initial_d50 - limit_d50) / (target - limit_d50)) / grinding_rate;
  return root * root;
}

double student_t95(int dof) {
  // Table values for small dof, then the Cornish-Fisher expansion (error < 1e-4 beyond 30).
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                 2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                 2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) throw std::invalid_argument("degrees of freedom must be at least 1");
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959963984540054, n = dof;
  return z + (z * z * z + z) / (4 * n) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * n * n);
}

namespace {

void check_curve(const GrindingCurve& c) {
  if (c.time.size() != c.d50.size()) throw std::invalid_argument("time and d50 must have the same length");
  if (c.time.size() < 3) throw std::invalid_argument("a grinding curve needs t = 0 and at least two later points");
  if (c.time[0] != 0.0) throw std::invalid_argument("the first time must be 0 (its D50 is D_0)");
  for (std::size_t k = 1; k < c.time.size(); ++k)
    if (!(c.time[k] > c.time[k - 1])) throw std::invalid_argument("times must be strictly increasing (index " + std::to_string(k) + ")");
  for (std::size_t k = 0; k < c.d50.size(); ++k) {
    if (!(c.d50[k] > 0) || !std::isfinite(c.d50[k])) throw std::invalid_argument("D50 values must be positive (index " + std::to_string(k) + ")");
    if (c.d50[k] > c.d50[0]) throw std::invalid_argument("D50 at index " + std::to_string(k) + " is above D_0: grinding does not coarsen");
  }
}

void finish_fit(const GrindingCurve& c, KpFit& f) {
  const GrindingCurveModel m{c.d50[0], f.limit_d50, f.grinding_rate};
  double ss_res = 0, ss_tot = 0, mean = 0;
  for (double d : c.d50) mean += d / static_cast<double>(c.d50.size());
  f.residuals.clear();
  for (std::size_t k = 0; k < c.d50.size(); ++k) {
    const double r = c.d50[k] - m.d50_at(c.time[k]);
    f.residuals.push_back(r);
    ss_res += r * r;
    ss_tot += (c.d50[k] - mean) * (c.d50[k] - mean);
  }
  f.r_squared = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
}

}  // namespace

KpFit fit_grinding_rate(const GrindingCurve& c, double limit_ratio, bool fit_limit) {
  check_curve(c);
  if (!(limit_ratio >= 0 && limit_ratio < 1)) throw std::invalid_argument("limit ratio D_l/D_0 must lie in [0, 1)");
  const double d0 = c.d50[0];
  const std::size_t n = c.time.size() - 1;  // t = 0 fixes D_0 and carries no information on Kp
  if (fit_limit && n < 3) throw std::invalid_argument("fitting D_l as well needs at least three points after t = 0");
  double smallest = d0;
  for (double d : c.d50) smallest = std::min(smallest, d);
  double dl = limit_ratio * d0;
  if (fit_limit) dl = std::min(dl, 0.9 * smallest);  // a start below every point
  for (std::size_t k = 1; k <= n; ++k)
    if (!(c.d50[k] > dl))
      throw std::invalid_argument("D50 at index " + std::to_string(k) + " is at or below the grinding limit D_l = " +
                                  std::to_string(dl) + " m");
  // Start: Eq. 12 linearised, y = -ln((D - D_l)/(D_0 - D_l)) = Kp sqrt(t), through the origin.
  Eigen::VectorXd x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    x(k) = std::sqrt(c.time[k + 1]);
    y(k) = -std::log((c.d50[k + 1] - dl) / (d0 - dl));
  }
  double kp = x.dot(y) / x.dot(x);
  // Least squares on the measured D50 values themselves (Gauss-Newton), for Kp or (Kp, D_l).
  const int params = fit_limit ? 2 : 1;
  Eigen::MatrixXd J(n, params);
  Eigen::VectorXd r(n);
  const auto evaluate = [&] {
    for (std::size_t k = 0; k < n; ++k) {
      const double e = std::exp(-kp * x(k));
      r(k) = c.d50[k + 1] - (dl + (d0 - dl) * e);
      J(k, 0) = -(d0 - dl) * x(k) * e;
      if (fit_limit) J(k, 1) = 1.0 - e;
    }
  };
  for (int it = 0; it < 200; ++it) {
    evaluate();
    const Eigen::VectorXd step = (J.transpose() * J).ldlt().solve(J.transpose() * r);
    kp += step(0);
    if (fit_limit) dl += step(1);
    if (std::abs(step(0)) < 1e-14 * std::abs(kp) && (!fit_limit || std::abs(step(1)) < 1e-14 * d0)) break;
  }
  evaluate();
  if (!(kp > 0) || !std::isfinite(kp)) throw std::invalid_argument("the fit gives no positive grinding rate Kp");
  if (fit_limit && !(dl >= 0 && dl < d0)) throw std::invalid_argument("fitting D_l did not converge to 0 <= D_l < D_0");
  const int dof = static_cast<int>(n) - params;
  KpFit f;
  f.grinding_rate = kp;
  f.limit_d50 = dl;
  if (dof > 0) {
    const Eigen::MatrixXd cov = r.squaredNorm() / dof * (J.transpose() * J).inverse();
    f.grinding_rate_stderr = std::sqrt(cov(0, 0));
    if (fit_limit) f.limit_d50_stderr = std::sqrt(cov(1, 1));
    const double t = student_t95(dof);
    f.ci95_low = kp - t * f.grinding_rate_stderr;
    f.ci95_high = kp + t * f.grinding_rate_stderr;
  } else {
    f.ci95_low = f.ci95_high = kp;
  }
  finish_fit(c, f);
  return f;
}

}  // namespace millopt::grinding
