#pragma once
// The Kp(E_W) relation of the paper's Results 4 (Fig. 9): grinding rate against the specific
// impact energy of the balls, fitted from (E_W, Kp) pairs of calibration experiments.
//   proportional  Kp = a E_W            (the form Kano and co-workers report)
//   linear        Kp = a E_W + b
//   power_law     Kp = a E_W^b          (fitted as ln Kp = ln a + b ln E_W)
#include <string>
#include <vector>

namespace millopt::grinding {

enum class KpForm { proportional, linear, power_law };
const char* kp_form_name(KpForm f);

// Using the relation beyond this factor outside the fitted E_W range is an error unless allowed.
inline constexpr double far_outside_factor = 3.0;

struct KpRelation {
  KpForm form = KpForm::proportional;
  double a = 0, b = 0;                // coefficients (b unused for proportional)
  double a_stderr = 0, b_stderr = 0;  // standard errors
  double ab_covariance = 0;           // of (a, b); for the power law of (ln a, b)
  double a_ci95[2] = {0, 0}, b_ci95[2] = {0, 0};
  double r_squared = 0;               // on Kp
  std::vector<double> residuals;      // measured - fitted Kp
  double fitted_min = 0, fitted_max = 0;  // E_W range of the data [J/(kg s)]

  double kp(double specific_impact_energy) const;
  // d Kp / d E_W, for carrying E_W's standard error into Kp.
  double slope(double specific_impact_energy) const;
  // Standard error of the fitted Kp at E_W from the coefficients' covariance (no E_W error).
  double kp_fit_stderr(double specific_impact_energy) const;

  enum class Range { inside, extrapolated, far_outside };
  Range range_of(double specific_impact_energy) const;
};

// Least squares with Eigen. Throws std::invalid_argument for fewer points than the form needs
// (proportional 1... but at least 2 for an error estimate; linear and power law 3), mismatched
// lengths, non-positive or non-finite values.
KpRelation fit_kp_relation(const std::vector<double>& specific_impact_energy, const std::vector<double>& kp,
                           KpForm form);

}  // namespace millopt::grinding
