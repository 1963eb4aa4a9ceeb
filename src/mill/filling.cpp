#include "mill/filling.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace millopt::mill {

namespace {
double ball_volume(double d) { return std::numbers::pi / 6.0 * d * d * d; }
}  // namespace

int ball_count_for_fill(const PotGeometry& pot, double ball_diameter, double fill, double porosity) {
  return static_cast<int>(std::lround(fill * pot.free_volume() * (1.0 - porosity) / ball_volume(ball_diameter)));
}

double fill_of_ball_count(const PotGeometry& pot, double ball_diameter, int count, double porosity) {
  return count * ball_volume(ball_diameter) / ((1.0 - porosity) * pot.free_volume());
}

namespace {

struct Site { dem::Vec3 x; double key; };

// Sites of a lattice whose nearest neighbours are `spacing` apart, clear of shell, end plates and
// fins by `clearance`: simple cubic, or body-centred cubic (30 % more sites) when `dense`.
std::vector<Site> lattice_sites(const PotGeometry& pot, double spacing, double clearance, bool dense) {
  const double R = pot.radius(), half = 0.5 * pot.length;
  const double a = dense ? spacing * 2.0 / std::sqrt(3.0) : spacing;  // BCC: neighbours at sqrt(3)/2 a
  std::vector<Site> sites;
  const int n_xy = static_cast<int>(std::floor(2 * (R - clearance) / a)) + 1;
  const int n_z = static_cast<int>(std::floor(2 * (half - clearance) / a)) + 1;
  const double x0 = -(n_xy - 1) * a / 2, z0 = -(n_z - 1) * a / 2;
  for (int sub = 0; sub < (dense ? 2 : 1); ++sub)
    for (int iz = 0; iz < n_z; ++iz)
      for (int iy = 0; iy < n_xy; ++iy)
        for (int ix = 0; ix < n_xy; ++ix) {
          const double o = 0.5 * a * sub;
          const dem::Vec3 c(x0 + ix * a + o, x0 + iy * a + o, z0 + iz * a + o);
          if (std::hypot(c.x(), c.y()) > R - clearance || std::abs(c.z()) > half - clearance) continue;
          bool clear = true;
          if (pot.fins.present()) {
            for (int k = 0; k < pot.fins.count && clear; ++k) {
              const double ang = pot.fin_angle(k);
              const double radial = std::cos(ang) * c.x() + std::sin(ang) * c.y();
              const double tangential = -std::sin(ang) * c.x() + std::cos(ang) * c.y();
              const double du = std::max(0.0, (R - pot.fins.height) - radial);
              const double ds = std::max(0.0, std::abs(tangential) - 0.5 * pot.fins.width);
              clear = std::hypot(du, ds) > clearance;
            }
          }
          if (clear) sites.push_back({c, 0.0});
        }
  return sites;
}

}  // namespace

std::vector<dem::Vec3> place_balls(const PotGeometry& pot, double d, int count, std::uint32_t seed) {
  const double r = 0.5 * d;
  const double spacing = 1.04 * d, jitter = 0.015 * d, clearance = r + jitter + 0.005 * d;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<Site> sites = lattice_sites(pot, spacing, clearance, false);
  if (static_cast<int>(sites.size()) < count) sites = lattice_sites(pot, spacing, clearance, true);
  if (static_cast<int>(sites.size()) < count)
    throw ChargeDoesNotFit(std::to_string(count) + " balls of " + std::to_string(d * 1e3) + " mm do not fit: the pot holds " +
                           std::to_string(sites.size()) + " at the starting lattice spacing");
  // Lowest first; a random key breaks ties between sites of one lattice row.
  for (auto& s : sites) {
    s.x += dem::Vec3(u(rng), u(rng), u(rng));
    s.key = s.x.y();
  }
  std::stable_sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) { return a.key < b.key; });
  std::vector<dem::Vec3> out;
  out.reserve(count);
  for (int k = 0; k < count; ++k) out.push_back(sites[k].x);
  return out;
}

}  // namespace millopt::mill
