#pragma once
// Small fixed-size vector used inside the contact arithmetic. Storage stays structure-of-arrays
// (see particles.h); values are loaded into Vec3 only for the duration of one contact.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace millopt::dem {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
}  // namespace millopt::dem
