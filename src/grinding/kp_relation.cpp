#include "grinding/kp_relation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "grinding/kinetics.h"

namespace millopt::grinding {

const char* kp_form_name(KpForm f) {
  switch (f) {
    case KpForm::proportional: return "proportional";
    case KpForm::linear: return "linear";
    case KpForm::power_law: return "power_law";
  }
  return "?";
}

double KpRelation::kp(double e) const {
  switch (form) {
    case KpForm::proportional: return a * e;
    case KpForm::linear: return a * e + b;
    case KpForm::power_law: return a * std::pow(e, b);
  }
  return 0;
}

double KpRelation::slope(double e) const {
  return form == KpForm::power_law ? a * b * std::pow(e, b - 1) : a;
}

double KpRelation::kp_fit_stderr(double e) const {
  switch (form) {
    case KpForm::proportional: return e * a_stderr;
    case KpForm::linear:
      return std::sqrt(std::max(0.0, e * e * a_stderr * a_stderr + b_stderr * b_stderr + 2 * e * ab_covariance));
    case KpForm::power_law: {
      // ln Kp = ln a + b ln E: var = var(ln a) + ln^2 E var(b) + 2 ln E cov.
      const double l = std::log(e), var_ln_a = (a_stderr / a) * (a_stderr / a);
      return kp(e) * std::sqrt(std::max(0.0, var_ln_a + l * l * b_stderr * b_stderr + 2 * l * ab_covariance));
    }
  }
  return 0;
}

KpRelation::Range KpRelation::range_of(double e) const {
  if (e >= fitted_min && e <= fitted_max) return Range::inside;
  if (e >= fitted_min / far_outside_factor && e <= fitted_max * far_outside_factor) return Range::extrapolated;
  return Range::far_outside;
}

KpRelation fit_kp_relation(const std::vector<double>& e, const std::vector<double>& kp, KpForm form) {
  if (e.size() != kp.size()) throw std::invalid_argument("E_W and Kp lists must have the same length");
  const std::size_t n = e.size();
  const std::size_t params = form == KpForm::proportional ? 1 : 2;
  if (n < params + 1)
    throw std::invalid_argument(std::string("the ") + kp_form_name(form) + " form needs at least " +
                                std::to_string(params + 1) + " (E_W, Kp) pairs, got " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k)
    if (!(e[k] > 0) || !(kp[k] > 0) || !std::isfinite(e[k]) || !std::isfinite(kp[k]))
      throw std::invalid_argument("E_W and Kp must be positive and finite (pair " + std::to_string(k) + ")");
  KpRelation r;
  r.form = form;
  r.fitted_min = *std::min_element(e.begin(), e.end());
  r.fitted_max = *std::max_element(e.begin(), e.end());
  Eigen::MatrixXd X(n, params);
  Eigen::VectorXd y(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool log_space = form == KpForm::power_law;
    X(k, 0) = log_space ? 1.0 : e[k];
    if (params == 2) X(k, 1) = log_space ? std::log(e[k]) : 1.0;
    y(k) = log_space ? std::log(kp[k]) : kp[k];
  }
  const Eigen::MatrixXd XtX = X.transpose() * X;
  const Eigen::VectorXd beta = XtX.ldlt().solve(X.transpose() * y);
  const double dof = static_cast<double>(n - params);
  const Eigen::MatrixXd cov = (y - X * beta).squaredNorm() / dof * XtX.inverse();
  const double t = student_t95(static_cast<int>(n - params));
  if (form == KpForm::power_law) {
    r.a = std::exp(beta(0));
    r.a_stderr = r.a * std::sqrt(cov(0, 0));  // delta method on exp
    r.a_ci95[0] = std::exp(beta(0) - t * std::sqrt(cov(0, 0)));
    r.a_ci95[1] = std::exp(beta(0) + t * std::sqrt(cov(0, 0)));
    r.b = beta(1);
    r.b_stderr = std::sqrt(cov(1, 1));
  } else {
    r.a = beta(0);
    r.a_stderr = std::sqrt(cov(0, 0));
    r.a_ci95[0] = r.a - t * r.a_stderr;
    r.a_ci95[1] = r.a + t * r.a_stderr;
    if (params == 2) {
      r.b = beta(1);
      r.b_stderr = std::sqrt(cov(1, 1));
    }
  }
  if (params == 2) {
    r.ab_covariance = cov(0, 1);
    r.b_ci95[0] = r.b - t * r.b_stderr;
    r.b_ci95[1] = r.b + t * r.b_stderr;
  }
  double mean = 0, ss_res = 0, ss_tot = 0;
  for (double v : kp) mean += v / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double res = kp[k] - r.kp(e[k]);
    r.residuals.push_back(res);
    ss_res += res * res;
    ss_tot += (kp[k] - mean) * (kp[k] - mean);
  }
  r.r_squared = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  return r;
}

}  // namespace millopt::grinding
