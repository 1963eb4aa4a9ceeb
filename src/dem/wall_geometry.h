#pragma once
// Sphere against rigid surfaces, in the surface's own frame. Each returns true when the sphere
// of centre `c` and radius `r` overlaps the surface, and fills the contact: the unit normal from
// the surface towards the sphere centre, the overlap, and the contact point on the surface.
// The caller transforms to and from its frame and supplies the surface velocity at the point.
#include <algorithm>
#include <array>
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

// A convex polygon in the x-y plane (vertices counter-clockwise; two make a segment), rounded by
// `rounding` (its Minkowski sum with a disk of that radius) and extruded along z over
// [z_lo, z_hi]. Rounding keeps the contact exact: the distance to the polygon less the radius.
struct RoundedPrism {
  static constexpr int max_vertices = 8;
  int count = 0;
  std::array<double, max_vertices> x{}, y{};
  double rounding = 0.0;  // [m]
  double z_lo = -INFINITY, z_hi = INFINITY;
};

// Outside of a RoundedPrism: the side through the polygon's closest point to the centre (normal
// along centre minus that point, at the rounded surface), the end faces and their edges. A
// centre inside is reported with the nearest exit (overlap >= r), as box_contact does.
inline bool prism_contact(const Vec3& c, double r, const RoundedPrism& p, SurfaceContact& out) {
  // The polygon's boundary point nearest to (x, y): a vertex, or the foot on an edge; and
  // whether (x, y) is inside the polygon.
  double best = INFINITY, qx = 0.0, qy = 0.0, ex_best = 1.0, ey_best = 0.0;
  bool on_edge = false, inside = p.count >= 3;
  for (int i = 0; i < p.count; ++i) {
    const int j = i + 1 == p.count ? 0 : i + 1;
    const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], dx = c.x() - p.x[i], dy = c.y() - p.y[i];
    const double along = dx * ex + dy * ey, len2 = ex * ex + ey * ey;
    double fx = p.x[i], fy = p.y[i];
    if (along >= len2) {
      fx = p.x[j];
      fy = p.y[j];
    } else if (along > 0.0) {
      fx += along / len2 * ex;
      fy += along / len2 * ey;
    }
    const double d2 = (c.x() - fx) * (c.x() - fx) + (c.y() - fy) * (c.y() - fy), side = ex * dy - ey * dx;
    // Of a segment's two edges (the same, reversed), the one the centre lies outside of.
    if (d2 < best || (d2 == best && side < 0.0)) {
      best = d2; qx = fx; qy = fy; ex_best = ex; ey_best = ey;
      on_edge = along > 0.0 && along < len2;
    }
    inside = inside && side > 0.0;  // left of every counter-clockwise edge
  }
  const double d = std::sqrt(best);
  // The outward normal of the rounded polygon there: the edge's at a foot on it (exact, where the
  // direction to the foot would carry the foot's rounding over a short distance), else along the
  // centre minus the vertex.
  double nx, ny;
  if (on_edge || d == 0.0) {
    const double len = std::hypot(ex_best, ey_best);
    nx = ey_best / len;
    ny = -ex_best / len;
  } else {
    const double sign = inside ? -1.0 : 1.0;
    nx = sign * (c.x() - qx) / d;
    ny = sign * (c.y() - qy) / d;
  }
  const double gap = (inside ? -d : d) - p.rounding;  // signed, from the rounded side
  const double sx = qx + p.rounding * nx, sy = qy + p.rounding * ny;  // on the rounded side
  const double dz = c.z() < p.z_lo ? c.z() - p.z_lo : c.z() > p.z_hi ? c.z() - p.z_hi : 0.0;
  const double zq = c.z() - dz;  // the centre's height clamped to the prism
  if (gap > 0.0) {  // beside the side (and maybe beyond an end: their edge)
    const double dist = dz == 0.0 ? gap : std::hypot(gap, dz);
    if (dist >= r) return false;
    out.normal = Vec3(gap * nx, gap * ny, dz) / dist;
    out.overlap = r - dist;
    out.point = Vec3(sx, sy, zq);
    return true;
  }
  if (dz != 0.0) {  // beyond an end face
    if (std::abs(dz) >= r) return false;
    out.normal = Vec3(0.0, 0.0, dz > 0.0 ? 1.0 : -1.0);
    out.overlap = r - std::abs(dz);
    out.point = Vec3(c.x(), c.y(), zq);
    return true;
  }
  // Centre inside: leave through the nearer of the side and the end faces.
  const double to_lo = c.z() - p.z_lo, to_hi = p.z_hi - c.z();
  if (-gap <= std::min(to_lo, to_hi)) {
    out.normal = Vec3(nx, ny, 0.0);
    out.overlap = r - gap;
    out.point = Vec3(sx, sy, c.z());
  } else {
    const bool up = to_hi < to_lo;
    out.normal = Vec3(0.0, 0.0, up ? 1.0 : -1.0);
    out.overlap = r + (up ? to_hi : to_lo);
    out.point = Vec3(c.x(), c.y(), up ? p.z_hi : p.z_lo);
  }
  return true;
}

}  // namespace millopt::dem
