// Sphere against plane, cylinder inside and box: faces, edges and corners.
#include <gtest/gtest.h>

#include "dem/wall_geometry.h"

namespace millopt::dem {
namespace {

TEST(WallGeometry, Plane) {
  SurfaceContact c;
  EXPECT_FALSE(plane_contact(Vec3(0, 0.02, 0), 0.01, Vec3::UnitY(), 0.0, c));
  ASSERT_TRUE(plane_contact(Vec3(0.3, 0.008, 0), 0.01, Vec3::UnitY(), 0.0, c));
  EXPECT_NEAR(c.overlap, 0.002, 1e-15);
  EXPECT_TRUE(c.normal.isApprox(Vec3::UnitY()));
  EXPECT_TRUE(c.point.isApprox(Vec3(0.3, 0, 0)));
}

TEST(WallGeometry, CylinderInside) {
  SurfaceContact c;
  EXPECT_FALSE(cylinder_inside_contact(Vec3(0.05, 0, 0.3), 0.01, 0.1, c));
  ASSERT_TRUE(cylinder_inside_contact(Vec3(0, -0.095, 0.3), 0.01, 0.1, c));
  EXPECT_NEAR(c.overlap, 0.005, 1e-15);
  EXPECT_TRUE(c.normal.isApprox(Vec3::UnitY()));  // towards the axis
  EXPECT_TRUE(c.point.isApprox(Vec3(0, -0.1, 0.3)));
}

TEST(WallGeometry, BoxFacesEdgesAndCorners) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  SurfaceContact c;
  // Face.
  ASSERT_TRUE(box_contact(Vec3(0.5, 1.05, 0.5), 0.1, lo, hi, c));
  EXPECT_NEAR(c.overlap, 0.05, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Vec3::UnitY()));
  // Edge: the closest point is on the edge x = 1, y = 1, along the diagonal.
  const double d = 0.05;
  ASSERT_TRUE(box_contact(Vec3(1 + d, 1 + d, 0.5), 0.1, lo, hi, c));
  EXPECT_NEAR(c.overlap, 0.1 - std::sqrt(2) * d, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Vec3(1, 1, 0).normalized()));
  EXPECT_TRUE(c.point.isApprox(Vec3(1, 1, 0.5)));
  // Corner.
  ASSERT_TRUE(box_contact(Vec3(-d, -d, -d), 0.1, lo, hi, c));
  EXPECT_NEAR(c.overlap, 0.1 - std::sqrt(3) * d, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Vec3(-1, -1, -1).normalized()));
  EXPECT_TRUE(c.point.isApprox(Vec3::Zero()));
  // Near the corner but outside the reach of the sphere.
  EXPECT_FALSE(box_contact(Vec3(-0.07, -0.07, -0.07), 0.1, lo, hi, c));
  // Centre inside: pushed out through the nearest face, overlap beyond the radius.
  ASSERT_TRUE(box_contact(Vec3(0.5, 0.97, 0.5), 0.1, lo, hi, c));
  EXPECT_TRUE(c.normal.isApprox(Vec3::UnitY()));
  EXPECT_NEAR(c.overlap, 0.13, 1e-12);
}

}  // namespace
}  // namespace millopt::dem
