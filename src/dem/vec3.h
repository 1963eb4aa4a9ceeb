#pragma once
// Small fixed-size vectors used inside the contact arithmetic. Storage stays structure-of-arrays
// (see particles.h); values are loaded into vectors only for the duration of one contact.
//
// Vec3 (Eigen) serves the geometry and the bookkeeping. The contact law itself is written on
// Bare3, three bare scalars (Plain3: doubles; floats for a law in single precision): Eigen's own
// 2-lane packets inside a Vector3d hide a loop over contacts from gcc's vectoriser, which then
// cannot batch the law across contacts.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <type_traits>

namespace millopt::dem {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

template <class R>
struct Bare3 {
  R x, y, z;
  constexpr Bare3(R a, R b, R c) : x(a), y(b), z(c) {}
  explicit Bare3(const Vec3& v)
    requires std::is_same_v<R, double>
      : x(v.x()), y(v.y()), z(v.z()) {}
};
using Plain3 = Bare3<double>;
template <class R> [[gnu::always_inline]] inline Bare3<R> operator+(Bare3<R> a, Bare3<R> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class R> [[gnu::always_inline]] inline Bare3<R> operator-(Bare3<R> a, Bare3<R> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
// The scalar converts to the vector's type (a double literal times a float vector stays float).
template <class R> [[gnu::always_inline]] inline Bare3<R> operator*(std::type_identity_t<R> s, Bare3<R> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class R> [[gnu::always_inline]] inline R dot(Bare3<R> a, Bare3<R> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class R> [[gnu::always_inline]] inline Bare3<R> cross(Bare3<R> a, Bare3<R> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
}  // namespace millopt::dem
