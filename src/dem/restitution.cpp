#include "dem/restitution.h"

#include <cmath>

namespace millopt::dem {

// Units with m* = k = 1 and unit impact speed: delta'' = -delta - 2 zeta delta'.
double linear_restitution(double zeta) {
  if (zeta <= 0.0) return 1.0;
  if (zeta < 1.0) {
    const double wd = std::sqrt(1.0 - zeta * zeta);
    // F = delta + 2 zeta delta' = 0  <=>  tan(wd t) = -2 zeta wd / (1 - 2 zeta^2)
    const double t = linear_contact_duration(zeta);
    const double rate = std::exp(-zeta * t) * (std::cos(wd * t) - zeta / wd * std::sin(wd * t));
    return -rate;
  }
  if (zeta == 1.0) return std::exp(-2.0);  // delta = t e^-t, force zero at t = 2
  const double s = std::sqrt(zeta * zeta - 1.0);
  const double r1 = -zeta + s, r2 = -zeta - s;
  const double t = linear_contact_duration(zeta);
  const double rate = (r1 * std::exp(r1 * t) - r2 * std::exp(r2 * t)) / (r1 - r2);
  return -rate;
}

double linear_contact_duration(double zeta) {
  if (zeta <= 0.0) return M_PI;
  if (zeta < 1.0) {
    const double wd = std::sqrt(1.0 - zeta * zeta);
    return (M_PI - std::atan2(2.0 * zeta * wd, 1.0 - 2.0 * zeta * zeta)) / wd;
  }
  if (zeta == 1.0) return 2.0;
  const double s = std::sqrt(zeta * zeta - 1.0);
  const double r1 = -zeta + s, r2 = -zeta - s;
  return std::log((1.0 + 2.0 * zeta * r2) / (1.0 + 2.0 * zeta * r1)) / (r1 - r2);
}

// Units with m* = K = 1, unit impact speed: x'' = -x^1.5 - 2 zeta sqrt(1.5) x^0.25 x'.
double hertz_restitution(double zeta) {
  if (zeta <= 0.0) return 1.0;
  const double c = 2.0 * zeta * std::sqrt(1.5);
  auto accel = [c](double x, double v) {
    const double xp = x > 0.0 ? x : 0.0;
    return -std::pow(xp, 1.5) - c * std::pow(xp, 0.25) * v;
  };
  // Undamped Hertz contact duration in these units is about 3.2; 20000 steps resolve it finely.
  const double h = 3.2 / 20000.0;
  double x = 0.0, v = 1.0;
  for (int step = 0; step < 2000000; ++step) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double force = std::pow(x > 0 ? x : 0, 1.5) + c * std::pow(x > 0 ? x : 0, 0.25) * v;
    if (x <= 0.0 || (v < 0.0 && force <= 0.0)) return v < 0.0 ? -v : 0.0;
  }
  return 0.0;
}

}  // namespace millopt::dem
