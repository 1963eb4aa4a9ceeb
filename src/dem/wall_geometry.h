#pragma once
// Sphere against rigid surfaces, in the surface's own frame. Each returns true when the sphere
// of centre `c` and radius `r` overlaps the surface, and fills the contact: the unit normal from
// the surface towards the sphere centre, the overlap, and the contact point on the surface.
// The caller transforms to and from its frame and supplies the surface velocity at the point.
#include <algorithm>
#include <cmath>

#include "dem/vec3.h"

namespace millopt::dem {

struct SurfaceContact {
  Vec3 normal;     // unit, from the surface towards the sphere
  double overlap;  // [m], > 0
  Vec3 point;      // on the surface [m]
};

// Half-space boundary {x : n.x >= offset}: the sphere lives on the side n points to.
inline bool plane_contact(const Vec3& c, double r, const Vec3& n, double offset, SurfaceContact& out) {
  const double gap = n.dot(c) - offset;
  if (gap >= r) return false;
  out.normal = n;
  out.overlap = r - gap;
  out.point = c - gap * n;
  return true;
}

// Whether a sphere of radius r whose centre is rho2 = x^2 + y^2 off the axis touches the inside
// of a cylinder of radius R about the z axis: the test of cylinder_inside_contact, alone for
// vectorised passes (bitwise, no branch). A centre on the axis only touches when r >= R, which
// the scene validator refuses; it is reported as no contact (it has no normal).
inline bool cylinder_inside_touches(double rho2, double r, double R) {
  const double reach = R - r;
  return !((reach > 0.0) & (rho2 <= reach * reach)) & (rho2 != 0.0);
}

// Inside of a cylinder of radius R about the z axis (infinite length; end plates are planes).
inline bool cylinder_inside_contact(const Vec3& c, double r, double R, SurfaceContact& out) {
  const double rho2 = c.x() * c.x() + c.y() * c.y();
  if (!cylinder_inside_touches(rho2, r, R)) return false;
  const double rho = std::sqrt(rho2);
  const Vec3 radial(c.x() / rho, c.y() / rho, 0.0);
  out.normal = -radial;
  out.overlap = rho + r - R;
  out.point = Vec3(R * radial.x(), R * radial.y(), c.z());
  return true;
}

// Outside of an axis-aligned box [lo, hi]: faces, edges and corners through the closest point.
// A centre inside the box is reported with the smallest face exit (overlap >= r).
inline bool box_contact(const Vec3& c, double r, const Vec3& lo, const Vec3& hi, SurfaceContact& out) {
  const Vec3 q = c.cwiseMax(lo).cwiseMin(hi);
  const Vec3 d = c - q;
  const double dist2 = d.squaredNorm();
  if (dist2 >= r * r) return false;
  if (dist2 > 0.0) {
    const double dist = std::sqrt(dist2);
    out.normal = d / dist;
    out.overlap = r - dist;
    out.point = q;
    return true;
  }
  // Centre inside: leave through the nearest face.
  double best = INFINITY;
  int axis = 0, sign = 1;
  for (int k = 0; k < 3; ++k) {
    if (c[k] - lo[k] < best) { best = c[k] - lo[k]; axis = k; sign = -1; }
    if (hi[k] - c[k] < best) { best = hi[k] - c[k]; axis = k; sign = 1; }
  }
  out.normal = Vec3::Zero();
  out.normal[axis] = sign;
  out.overlap = r + best;
  out.point = c;
  out.point[axis] = sign > 0 ? hi[axis] : lo[axis];
  return true;
}

}  // namespace millopt::dem
