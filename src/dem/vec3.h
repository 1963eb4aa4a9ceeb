#pragma once
// Small fixed-size vectors used inside the contact arithmetic. Storage stays structure-of-arrays
// (see particles.h); values are loaded into vectors only for the duration of one contact.
//
// Vec3 (Eigen) serves the geometry and the bookkeeping. The contact law itself is written on
// Plain3, three bare doubles: Eigen's own 2-lane packets inside a Vector3d hide a loop over
// contacts from gcc's vectoriser, which then cannot batch the law across contacts.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace millopt::dem {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Plain3 {
  double x, y, z;
  constexpr Plain3(double a, double b, double c) : x(a), y(b), z(c) {}
  explicit Plain3(const Vec3& v) : x(v.x()), y(v.y()), z(v.z()) {}
};
[[gnu::always_inline]] inline Plain3 operator+(Plain3 a, Plain3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
[[gnu::always_inline]] inline Plain3 operator-(Plain3 a, Plain3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
[[gnu::always_inline]] inline Plain3 operator*(double s, Plain3 a) { return {s * a.x, s * a.y, s * a.z}; }
[[gnu::always_inline]] inline double dot(Plain3 a, Plain3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
[[gnu::always_inline]] inline Plain3 cross(Plain3 a, Plain3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
}  // namespace millopt::dem
