// Sphere against plane, cylinder inside, box and rounded convex prism: faces, edges and corners,
// against values worked out by hand.
#include <gtest/gtest.h>

#include <random>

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

RoundedPrism polygon(std::initializer_list<std::pair<double, double>> vertices, double rounding, double z_lo = -INFINITY,
                     double z_hi = INFINITY) {
  RoundedPrism p;
  for (const auto& [x, y] : vertices) {
    p.x[p.count] = x;
    p.y[p.count] = y;
    ++p.count;
  }
  p.rounding = rounding;
  p.z_lo = z_lo;
  p.z_hi = z_hi;
  return p;
}

void expect_contact(const SurfaceContact& c, double overlap, const Vec3& normal, const Vec3& point) {
  EXPECT_NEAR(c.overlap, overlap, 1e-12);
  EXPECT_LT((c.normal - normal).norm(), 1e-12) << c.normal.transpose() << " against " << normal.transpose();
  EXPECT_LT((c.point - point).norm(), 1e-12) << c.point.transpose() << " against " << point.transpose();
}

TEST(WallGeometry, TrapezoidPrismFacesEdgesAndVertices) {
  // A fin-like trapezoid: its tip at x = 0 one wide, two wide from x = 2 on, to x = 3; along z
  // from -1 to 1.
  const RoundedPrism p = polygon({{0, -0.5}, {2, -1}, {3, -1}, {3, 1}, {2, 1}, {0, 0.5}}, 0.0, -1, 1);
  const double r = 0.1;
  SurfaceContact c;
  // The tip face.
  ASSERT_TRUE(prism_contact(Vec3(-0.05, 0.2, 0.3), r, p, c));
  expect_contact(c, 0.05, -Vec3::UnitX(), Vec3(0, 0.2, 0.3));
  // The slanted side from (0, 0.5) to (2, 1), at its middle (1, 0.75): outward normal (-0.5, 2) / |.|.
  const Vec3 n = Vec3(-0.5, 2, 0).normalized();
  ASSERT_TRUE(prism_contact(Vec3(1, 0.75, 0) + 0.07 * n, r, p, c));
  expect_contact(c, 0.03, n, Vec3(1, 0.75, 0));
  EXPECT_FALSE(prism_contact(Vec3(1, 0.75, 0) + 0.11 * n, r, p, c)) << "just out of reach";
  // The tip vertex (0, 0.5), from a direction between its faces' normals (-1, 0) and n.
  ASSERT_TRUE(prism_contact(Vec3(-0.03, 0.54, -0.2), r, p, c));
  expect_contact(c, 0.05, Vec3(-0.6, 0.8, 0), Vec3(0, 0.5, -0.2));
  // The edge of the tip face and the end face z = 1.
  ASSERT_TRUE(prism_contact(Vec3(-0.03, 0, 1.04), r, p, c));
  expect_contact(c, 0.05, Vec3(-0.6, 0, 0.8), Vec3(0, 0, 1));
  // The end face.
  ASSERT_TRUE(prism_contact(Vec3(1, 0, -1.06), r, p, c));
  expect_contact(c, 0.04, -Vec3::UnitZ(), Vec3(1, 0, -1));
  // Centre inside, nearest the tip face: out through it, overlap beyond the radius.
  ASSERT_TRUE(prism_contact(Vec3(0.02, 0, 0), r, p, c));
  expect_contact(c, 0.12, -Vec3::UnitX(), Vec3(0, 0, 0));
  // Centre inside, nearest the end face.
  ASSERT_TRUE(prism_contact(Vec3(1, 0, 0.99), r, p, c));
  expect_contact(c, 0.11, Vec3::UnitZ(), Vec3(1, 0, 1));
  // Beside the wide part, clear of it.
  EXPECT_FALSE(prism_contact(Vec3(2.5, 1.15, 0), r, p, c));
}

TEST(WallGeometry, RoundedPrismTipSidesAndInside) {
  // A rounded fin: the segment from (0.5, 0) to (3, 0) rounded by 0.5, its tip a half-round
  // reaching x = 0; endless along z.
  const double rho = 0.5, r = 0.1;
  const RoundedPrism p = polygon({{0.5, 0}, {3, 0}}, rho);
  SurfaceContact c;
  // On the half-round, 60 degrees off the axis: distance 0.55 from its centre.
  const Vec3 e(-0.5, std::sqrt(3) / 2, 0), centre(0.5, 0, 7);
  ASSERT_TRUE(prism_contact(centre + 0.55 * e, r, p, c));
  expect_contact(c, r + rho - 0.55, e, centre + rho * e);
  // At the tip, straight on.
  ASSERT_TRUE(prism_contact(Vec3(-0.08, 0, 0), r, p, c));
  expect_contact(c, 0.02, -Vec3::UnitX(), Vec3(0, 0, 0));
  // A side, beside the core.
  ASSERT_TRUE(prism_contact(Vec3(1.5, -0.55, 0), r, p, c));
  expect_contact(c, 0.05, -Vec3::UnitY(), Vec3(1.5, -0.5, 0));
  EXPECT_FALSE(prism_contact(Vec3(1.5, -0.65, 0), r, p, c));
  EXPECT_FALSE(prism_contact(centre + 0.65 * e, r, p, c));
  // Inside the rounding: overlap beyond the radius, the normal still from the core.
  ASSERT_TRUE(prism_contact(Vec3(1.5, 0.45, 0), r, p, c));
  expect_contact(c, r + rho - 0.45, Vec3::UnitY(), Vec3(1.5, 0.5, 0));
  // On the core itself: out through the side of its first edge.
  ASSERT_TRUE(prism_contact(Vec3(1.5, 0, 0), r, p, c));
  expect_contact(c, r + rho, -Vec3::UnitY(), Vec3(1.5, -0.5, 0));

  // A rectangle rounded by 0.2: at its corner (0, 0.3) the rounding's quarter circle.
  const RoundedPrism q = polygon({{0, -0.3}, {3, -0.3}, {3, 0.3}, {0, 0.3}}, 0.2);
  ASSERT_TRUE(prism_contact(Vec3(0, 0.3, 0) + 0.25 * Vec3(-0.6, 0.8, 0), r, q, c));
  expect_contact(c, r + 0.2 - 0.25, Vec3(-0.6, 0.8, 0), Vec3(0, 0.3, 0) + 0.2 * Vec3(-0.6, 0.8, 0));
  // Inside the rectangle, nearest its side y = 0.3: out through the rounded side.
  ASSERT_TRUE(prism_contact(Vec3(1, 0.25, 0), r, q, c));
  expect_contact(c, r + 0.05 + 0.2, Vec3::UnitY(), Vec3(1, 0.5, 0));
}

TEST(WallGeometry, PrismOfABoxIsTheBox) {
  // The box [0, 3] x [-0.5, 0.5] x [-1, 1] as a prism (no rounding), against box_contact at
  // random centres around it and inside it: the same contacts, to rounding.
  const Vec3 lo(0, -0.5, -1), hi(3, 0.5, 1);
  const RoundedPrism p = polygon({{0, -0.5}, {3, -0.5}, {3, 0.5}, {0, 0.5}}, 0.0, -1, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-0.2, 3.2), y(-0.7, 0.7), z(-1.2, 1.2);
  const double r = 0.15;
  int touching = 0, inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 c(x(rng), y(rng), z(rng));
    SurfaceContact a{Vec3::Zero(), 0.0, Vec3::Zero()}, b = a;
    const bool box = box_contact(c, r, lo, hi, a);
    ASSERT_EQ(prism_contact(c, r, p, b), box) << c.transpose();
    if (!box) continue;
    ++touching;
    inside += a.overlap >= r;
    EXPECT_NEAR(b.overlap, a.overlap, 1e-14) << c.transpose();
    EXPECT_LT((b.normal - a.normal).norm(), 1e-14) << c.transpose();
    EXPECT_LT((b.point - a.point).norm(), 1e-14) << c.transpose();
  }
  EXPECT_GT(touching - inside, 1000);
  EXPECT_GT(inside, 1000);
}

}  // namespace
}  // namespace millopt::dem
