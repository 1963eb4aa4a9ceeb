// The contact law in single precision against the same law in double, contact by contact: the
// forces, springs and losses of random contacts across the range a mill sees agree to float's
// rounding. (The analytic impact tests run the single-precision law too: hertz_test,
// restitution_test, dissipation_test, conservation_test, incline_test.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dem/law_lanes.h"
#include "scenes.h"

namespace millopt::dem {
namespace {

struct Worst {
  double force = 0, spring = 0, loss = 0;  // relative to the output's terms
  int clamp_flips = 0;
};

// Fills a batch with random contacts of 15 mm balls (overlaps 1e-4 to 3 % of the radius, speeds
// 0.01 to 5 m/s, stored springs up to the slider's reach and beyond), runs the law in both
// precisions and returns the largest differences, each relative to the terms of its output.
template <class Law>
Worst compare_precisions(const ContactParams& c, double dt, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), log_u(0.0, 1.0);
  const double r = testing::ball_radius, m = 4.0 / 3.0 * M_PI * r * r * r * testing::table1_density;
  LawLanes d, s;
  Lanes<double> sx0, sy0, sz0;  // the springs before the step
  Worst w;
  for (int round = 0; round < 40; ++round) {
    d.size = s.size = LawLanes::capacity;
    for (std::size_t h = 0; h < d.size; ++h) {
      Vec3 n(u(rng), u(rng), u(rng));
      n.normalize();
      const double overlap = r * std::pow(10.0, -4.0 + 2.5 * log_u(rng));
      const Vec3 v = std::pow(10.0, -2.0 + 2.7 * log_u(rng)) * Vec3(u(rng), u(rng), u(rng)).normalized();
      const Vec3 spring = overlap * 2.0 * log_u(rng) * Vec3(u(rng), u(rng), u(rng));
      const bool wall = h % 2;
      d.set_input(h, Plain3(n), overlap, Plain3(v), wall ? m : m / 2, wall ? r : r / 2, Plain3(spring));
      sx0[h] = spring.x(); sy0[h] = spring.y(); sz0[h] = spring.z();
      s.set_input(h, Plain3(n), overlap, Plain3(v), wall ? m : m / 2, wall ? r : r / 2, Plain3(spring));
    }
    d.run<Law>(c, dt);
    s.run<SinglePrecision<Law>>(c, dt);
    for (std::size_t h = 0; h < d.size; ++h) {
      // Each output against the size of the terms it is summed from: where the dashpot nearly
      // cancels the spring, float's rounding of either term is what the force can carry.
      const Stiffness<double> k = Law::stiffness(c, d.overlap[h], d.m_eff[h], d.r_eff[h]);
      const double v = std::hypot(d.vx[h], d.vy[h], d.vz[h]), s_old = std::hypot(sx0[h], sy0[h], sz0[h]);
      const double spring_reach = s_old + v * dt;
      const double force_scale = k.kn * d.overlap[h] + (k.eta_n + k.eta_t) * v + k.kt * spring_reach;
      const double spring_scale = spring_reach + force_scale / k.kt;
      const double loss_scale = force_scale * v * dt + k.kt * spring_scale * spring_scale;
      if (d.clamped[h] != s.clamped[h]) ++w.clamp_flips;
      w.force = std::max(w.force, std::hypot(s.fx[h] - d.fx[h], s.fy[h] - d.fy[h], s.fz[h] - d.fz[h]) / force_scale);
      w.spring = std::max(w.spring, std::hypot(s.sx[h] - d.sx[h], s.sy[h] - d.sy[h], s.sz[h] - d.sz[h]) / spring_scale);
      w.loss = std::max(w.loss, std::abs(s.dissipated[h] - d.dissipated[h]) / loss_scale);
    }
  }
  return w;
}

template <class Law>
void check_agreement(double dt) {
  for (double zeta : {0.0, 0.45, 1.0}) {
    const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, zeta);
    const Worst w = compare_precisions<Law>(c, dt, 11);
    // float's unit rounding is 6e-8; the law chains about twenty operations. Measured: forces
    // 5e-7 (Hertz) and 1e-6 (linear), springs 3e-7 and 7e-7, losses 2.5e-8 of their terms.
    EXPECT_LT(w.force, 3e-6) << "zeta " << zeta << " dt " << dt;
    EXPECT_LT(w.spring, 2e-6) << "zeta " << zeta << " dt " << dt;
    EXPECT_LT(w.loss, 2e-7) << "zeta " << zeta << " dt " << dt;
    EXPECT_GT(w.force, 1e-8) << "the single-precision law rounds as float does";
    // A clamp decided differently needs a force within rounding of zero: rare.
    EXPECT_LE(w.clamp_flips, 2) << "zeta " << zeta << " dt " << dt;
  }
}

TEST(SinglePrecision, HertzMindlinAgreesWithDoubleToFloatRounding) {
  check_agreement<HertzMindlin>(1e-5);
  check_agreement<HertzMindlin>(1e-6);
}

TEST(SinglePrecision, LinearVoigtAgreesWithDoubleToFloatRounding) {
  check_agreement<LinearVoigt>(2.4e-6);
  check_agreement<LinearVoigt>(2.4e-7);
}

}  // namespace
}  // namespace millopt::dem
