#pragma once
// Kinematics of the pot. World frame: gravity along -y, the rocking axis is world x, and at
// rest the pot axis is world z. The pot turns about its own axis at Omega (tumbling) and, for a
// rocking mill, that axis swings about world x by theta(t) = A sin(2 pi f t):
//     Q(t) = R_x(theta) R_z(phi),  phi = Omega t,
//     omega(t) = theta' e_x + Omega R_x(theta) e_z.
// Motion starts at `start_time` (the pot is at rest while the charge settles).
#include <cmath>
#include <numbers>

#include "dem/vec3.h"

namespace millopt::mill {

using dem::Mat3;
using dem::Vec3;

struct Rocking {
  double amplitude = 0.0;  // A [rad]
  double frequency = 0.0;  // f [1/s] (paper: 12 swings per minute = 0.2 Hz)
};

struct PotPose {
  Mat3 orientation;       // pot frame -> world
  Vec3 angular_velocity;  // world [rad/s]
  Vec3 axis;              // pot axis in world
  double spin_rate;       // Omega, 0 before the start [rad/s]
  double swing_rate;      // theta' [rad/s]
};

class PotMotion {
 public:
  PotMotion(double spin_rate, Rocking rocking, double start_time)
      : omega_(spin_rate), rocking_(rocking), start_(start_time) {}

  double spin_rate() const { return omega_; }
  const Rocking& rocking() const { return rocking_; }
  double start_time() const { return start_; }

  template <bool HasRocking>
  PotPose pose(double t) const {
    const double s = t > start_ ? t - start_ : 0.0;
    const double spinning = t > start_ ? omega_ : 0.0;
    const double phi = omega_ * s;
    const double c = std::cos(phi), sn = std::sin(phi);
    Mat3 rz;
    rz << c, -sn, 0, sn, c, 0, 0, 0, 1;
    if constexpr (!HasRocking) {
      return {rz, Vec3(0, 0, spinning), Vec3::UnitZ(), spinning, 0.0};
    } else {
      const double w = 2.0 * std::numbers::pi * rocking_.frequency;
      const double theta = rocking_.amplitude * std::sin(w * s);
      const double theta_rate = t > start_ ? rocking_.amplitude * w * std::cos(w * s) : 0.0;
      const double ct = std::cos(theta), st = std::sin(theta);
      Mat3 rx;
      rx << 1, 0, 0, 0, ct, -st, 0, st, ct;
      const Vec3 axis = rx.col(2);
      return {rx * rz, theta_rate * Vec3::UnitX() + spinning * axis, axis, spinning, theta_rate};
    }
  }

 private:
  double omega_;
  Rocking rocking_;
  double start_;
};

}  // namespace millopt::mill
