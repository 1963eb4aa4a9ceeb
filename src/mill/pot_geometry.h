#pragma once
// The pot: a cylinder of inner diameter D and length L about its own z axis, centred on the
// origin of the pot frame, closed by flat end plates at z = +-L/2, with `count` lifter fins
// (bars of radial height h and tangential width w along the full length), equally spaced.
#include <cmath>
#include <numbers>

namespace millopt::mill {

inline constexpr double standard_gravity = 9.80665;  // [m/s^2]

struct Fins {
  int count = 0;        // 0: a smooth pot
  double height = 0.0;  // radial [m]
  double width = 0.0;   // tangential [m]
  bool present() const { return count > 0 && height > 0.0; }
};

struct PotGeometry {
  double diameter = 0.0;  // inner D [m]
  double length = 0.0;    // inner L [m]
  Fins fins;
  // No end plates: the pot repeats along z with period `length` (a periodic slice standing for
  // the middle of a long tumbling pot).
  bool periodic = false;

  double radius() const { return 0.5 * diameter; }
  // Volume inside the pot, fins excluded [m^3].
  double free_volume() const {
    const double cylinder = std::numbers::pi * radius() * radius() * length;
    return fins.present() ? cylinder - fins.count * fins.height * fins.width * length : cylinder;
  }
  // Angle of fin k about the pot axis in the pot frame [rad].
  double fin_angle(int k) const { return 2.0 * std::numbers::pi * k / fins.count; }
};

// paper Eq. 11: N_c = (60/pi) sqrt(g / (2 D)) [rpm], the speed at which a ball at the wall
// (of negligible size) is held by the centrifugal force.
inline double critical_speed_rpm(double diameter, double g = standard_gravity) {
  return 60.0 / std::numbers::pi * std::sqrt(g / (2.0 * diameter));
}
inline double rpm_to_rad_per_s(double rpm) { return rpm * 2.0 * std::numbers::pi / 60.0; }

}  // namespace millopt::mill
