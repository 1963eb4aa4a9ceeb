#pragma once
// Grinding kinetics of paper Eq. 12:
//     (D_t - D_l) / (D_0 - D_l) = exp(-Kp t^0.5),
// D_0 the initial median size, D_l the grinding limit (D_l / D_0 = 0.135 for gibbsite, from the
// paper's experiments), Kp the grinding rate. Kp is in s^-0.5 throughout the tool.
#include <stdexcept>
#include <string>
#include <vector>

namespace millopt::grinding {

inline constexpr double paper_limit_ratio = 0.135;  // D_l / D_0, paper Results 2

// Converts a grinding rate stated in min^-0.5 to s^-0.5: t^0.5 in min^0.5 = (t/60)^0.5.
inline double kp_per_root_minute_to_per_root_second(double kp) { return kp / 7.745966692414834; }  // sqrt(60)

class UnreachableTarget : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct GrindingCurveModel {
  double initial_d50;    // D_0 [m]
  double limit_d50;      // D_l [m]
  double grinding_rate;  // Kp [s^-0.5]

  // D50 after grinding for t seconds (paper Eq. 12).
  double d50_at(double t) const;
  // Time [s] to reach `target` D50: [ln((D_0 - D_l)/(D_target - D_l)) / Kp]^2.
  // Throws UnreachableTarget when the target is at or below the limit, or above D_0.
  double time_to(double target) const;
};

// A measured curve: D50 [m] against time [s], times strictly increasing from t = 0 (the first
// point is D_0).
struct GrindingCurve {
  std::vector<double> time;
  std::vector<double> d50;
};

struct KpFit {
  double grinding_rate = 0;         // Kp [s^-0.5]
  double grinding_rate_stderr = 0;  // standard error
  double ci95_low = 0, ci95_high = 0;  // 95 % confidence interval of Kp (Student t)
  double limit_d50 = 0;             // D_l used or fitted [m]
  double limit_d50_stderr = 0;      // 0 when D_l was fixed
  double r_squared = 0;             // on the D50 values
  std::vector<double> residuals;    // measured - fitted D50 [m]
};

// Least-squares fit of Kp to a measured curve (Gauss-Newton on the D50 values, started from the
// linearised form -ln((D_t - D_l)/(D_0 - D_l)) = Kp sqrt(t)), with D_l = limit_ratio * D_0 fixed
// or, with `fit_limit`, fitted too. The interval assumes independent errors of equal variance.
// Throws std::invalid_argument naming the defect: fewer than two points after t = 0,
// non-increasing times, first time not 0, non-positive sizes, a size above D_0 or at/below D_l.
KpFit fit_grinding_rate(const GrindingCurve& curve, double limit_ratio, bool fit_limit = false);

// Two-sided 95 % Student t quantile for `dof` degrees of freedom (dof >= 1).
double student_t95(int dof);

}  // namespace millopt::grinding
