#pragma once
// The pot: a cylinder of inner diameter D and length L about its own z axis, centred on the
// origin of the pot frame, closed by flat end plates at z = +-L/2, with `count` lifter fins
// (bars of radial height h and tangential width w along the full length), equally spaced.
//
// A fin's cross-section (its profile) lies in its own frame: u radial from the pot axis, s
// tangential. Every profile reaches from its tip at u = R - h out past the shell (so that only
// its inner part can be touched), is at most w wide and is a rounded convex polygon
// (dem::RoundedPrism): its contact is exact and analytic. The box is also handled as a box
// (dem::box_contact), as it was before the other profiles existed.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/wall_geometry.h"

namespace millopt::mill {

inline constexpr double standard_gravity = 9.80665;  // [m/s^2]

enum class FinProfile {
  box,        // a rectangle w wide: sharp edges (the default)
  plate,      // the same rectangle, named for a thin plate (a small w)
  trapezoid,  // w wide at the shell, top_width at the tip
  rounded,    // a rectangle w wide whose tip is a half-round of radius w / 2
};

struct Fins {
  int count = 0;        // 0: a smooth pot
  double height = 0.0;  // radial [m]
  double width = 0.0;   // tangential, at the shell: the widest [m]
  FinProfile profile = FinProfile::box;
  double top_width = 0.0;  // trapezoid: tangential at the tip, 0 to width [m]
  bool present() const { return count > 0 && height > 0.0; }
  // Whether the contact code takes the fin as a box.
  bool is_box() const { return profile == FinProfile::box || profile == FinProfile::plate; }
  // The cross-section inside the pot, with the shell taken flat across the fin's base [m^2].
  double cross_section() const {
    switch (profile) {
      case FinProfile::trapezoid: return 0.5 * (width + top_width) * height;
      case FinProfile::rounded: {
        // The half-round of radius w / 2, cut at the shell when the fin is lower than that: a
        // circular segment of height `tip`; then the rectangle.
        const double a = 0.5 * width, tip = std::min(height, a);
        const double segment = a * a * std::acos((a - tip) / a) - (a - tip) * std::sqrt(tip * (2 * a - tip));
        return segment + width * (height - tip);
      }
      default: return height * width;
    }
  }
};

inline const char* fin_profile_name(FinProfile p) {
  switch (p) {
    case FinProfile::plate: return "plate";
    case FinProfile::trapezoid: return "trapezoid";
    case FinProfile::rounded: return "rounded";
    default: return "box";
  }
}

// A fin's profile as a rounded convex polygon in its frame (x = u radial, y = s tangential),
// extruded along the pot axis over [-half_length, half_length], for a pot of radius R. Past the
// shell it runs on w wide for w, as the box does.
inline dem::RoundedPrism fin_prism(const Fins& f, double R, double half_length) {
  dem::RoundedPrism p;
  const double tip = R - f.height, hw = 0.5 * f.width, back = R + f.width;
  const auto add = [&p](double x, double y) {
    if (p.count > 0 && x == p.x[p.count - 1] && y == p.y[p.count - 1]) return;  // a triangle's tip
    p.x[p.count] = x;
    p.y[p.count] = y;
    ++p.count;
  };
  if (f.profile == FinProfile::rounded) {
    // The core is the segment along the fin's middle, from the half-round's centre outwards.
    p.rounding = hw;
    add(tip + hw, 0.0);
    add(back, 0.0);
  } else {
    const double top = f.profile == FinProfile::trapezoid ? 0.5 * f.top_width : hw;
    add(tip, -top);
    if (f.profile == FinProfile::trapezoid) add(R, -hw);
    add(back, -hw);
    add(back, hw);
    if (f.profile == FinProfile::trapezoid) add(R, hw);
    add(tip, top);
  }
  if (p.count > 2 && p.x[0] == p.x[p.count - 1] && p.y[0] == p.y[p.count - 1]) --p.count;
  p.z_lo = -half_length;
  p.z_hi = half_length;
  return p;
}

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
    if (!fins.present()) return cylinder;
    // The box as it always was, to the bit.
    if (fins.is_box()) return cylinder - fins.count * fins.height * fins.width * length;
    return cylinder - fins.count * fins.cross_section() * length;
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
