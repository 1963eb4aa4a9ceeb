// Critical speed (paper Eq. 11) and the pot's motion.
#include <gtest/gtest.h>

#include "mill/filling.h"
#include "mill/pot_motion.h"
#include "mill/pot_geometry.h"

namespace millopt::mill {
namespace {

TEST(CriticalSpeed, PaperTable2Mills) {
  EXPECT_NEAR(critical_speed_rpm(0.344), 72.0, 0.5);  // 60 L mill
  EXPECT_NEAR(critical_speed_rpm(0.590), 55.0, 0.5);  // 300 L mill
  // At N_c the centrifugal acceleration at the wall equals g.
  const double D = 0.344, w = rpm_to_rad_per_s(critical_speed_rpm(D));
  EXPECT_NEAR(w * w * D / 2, standard_gravity, 1e-9);
}

TEST(PotMotion, TumblingAndRockingAngularVelocity) {
  const double spin = 3.0;
  PotMotion m(spin, Rocking{0.5, 0.2}, 1.0);
  // At rest before the start.
  const PotPose rest = m.pose<true>(0.5);
  EXPECT_TRUE(rest.orientation.isApprox(Mat3::Identity()));
  EXPECT_EQ(rest.angular_velocity.norm(), 0.0);
  // omega = theta' e_x + Omega axis, checked against a finite difference of Q.
  const double t = 2.3, h = 1e-6;
  const PotPose p = m.pose<true>(t);
  const Mat3 dQ = (m.pose<true>(t + h).orientation - m.pose<true>(t - h).orientation) / (2 * h);
  const Mat3 W = dQ * p.orientation.transpose();  // skew matrix of omega
  EXPECT_NEAR(W(2, 1), p.angular_velocity.x(), 1e-6);
  EXPECT_NEAR(W(0, 2), p.angular_velocity.y(), 1e-6);
  EXPECT_NEAR(W(1, 0), p.angular_velocity.z(), 1e-6);
  EXPECT_NEAR(p.axis.dot(p.orientation.col(2)), 1.0, 1e-12);
  // Swing amplitude: theta(t) = A sin(2 pi f (t - t0)) about world x.
  const double theta = 0.5 * std::sin(2 * M_PI * 0.2 * (t - 1.0));
  EXPECT_NEAR(std::atan2(p.axis.y() * -1.0, p.axis.z()), theta, 1e-12);
}

// A small charge in a large pot: the lowest sites, found without storing the whole lattice (a
// 2.5 m pot of 10 mm balls has about 1e7 sites; the loader fuzzer ran out of memory on a 5 m one).
TEST(Filling, SmallChargeInALargePotSitsAtTheBottom) {
  PotGeometry pot;
  pot.diameter = 2.5;
  pot.length = 2.5;
  long sites = 0;
  EXPECT_TRUE(charge_fits(pot, 0.01, 100, sites));
  EXPECT_EQ(sites, 100) << "the count stops at the charge";
  const auto x = place_balls(pot, 0.01, 100, 1);
  ASSERT_EQ(x.size(), 100u);
  for (const auto& c : x) EXPECT_LT(c.y(), -1.25 + 0.03) << "in the lowest row";
  PotGeometry small;
  small.diameter = 0.05;
  small.length = 0.02;
  EXPECT_FALSE(charge_fits(small, 0.01, 1000, sites));
  EXPECT_LT(sites, 1000);
  EXPECT_THROW(place_balls(small, 0.01, 1000, 1), ChargeDoesNotFit);
}

}  // namespace
}  // namespace millopt::mill
