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

// Visits, in a fixed order (sub-lattice, z, y, x), the sites of a lattice whose nearest
// neighbours are `spacing` apart and that clear shell, end plates and fins by `clearance`:
// simple cubic, or body-centred cubic (30 % more sites) when `dense`. visit(c, row) gets the site
// and its lattice row (sub-lattice and y index; rows rise with the index within a sub-lattice) and
// returns false to stop. Nothing is stored: a large pot with a small charge costs no memory.
template <class Visit>
void for_each_lattice_site(const PotGeometry& pot, double spacing, double clearance, bool dense, Visit&& visit) {
  const double R = pot.radius(), half = 0.5 * pot.length;
  const double a = dense ? spacing * 2.0 / std::sqrt(3.0) : spacing;  // BCC: neighbours at sqrt(3)/2 a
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
            // Each fin's box: every profile lies within it (pot_geometry.h).
            for (int k = 0; k < pot.fins.count && clear; ++k) {
              const double ang = pot.fin_angle(k);
              const double radial = std::cos(ang) * c.x() + std::sin(ang) * c.y();
              const double tangential = -std::sin(ang) * c.x() + std::cos(ang) * c.y();
              const double du = std::max(0.0, (R - pot.fins.height) - radial);
              const double ds = std::max(0.0, std::abs(tangential) - 0.5 * pot.fins.width);
              clear = std::hypot(du, ds) > clearance;
            }
          }
          if (clear && !visit(c, static_cast<long>(sub) * n_xy + iy)) return;
        }
}

struct Lattice { double spacing, jitter, clearance; };
Lattice lattice_for(double d) { return {1.04 * d, 0.015 * d, 0.5 * d + 0.015 * d + 0.005 * d}; }

// Sites of the lattice, counted up to `limit` (the count stops there).
long count_sites(const PotGeometry& pot, const Lattice& l, bool dense, long limit) {
  long n = 0;
  for_each_lattice_site(pot, l.spacing, l.clearance, dense, [&](const dem::Vec3&, long) { return ++n < limit; });
  return n;
}

// The lattice a charge takes: simple cubic where it holds `count`, else body-centred cubic;
// `sites` counted up to `count`.
struct ChargeFit { bool dense; long sites; };
ChargeFit fit_charge(const PotGeometry& pot, const Lattice& l, int count) {
  const long simple = count_sites(pot, l, false, count);
  if (simple >= count) return {false, simple};
  return {true, count_sites(pot, l, true, count)};
}

}  // namespace

std::vector<dem::Vec3> place_balls(const PotGeometry& pot, double d, int count, std::uint32_t seed) {
  const Lattice l = lattice_for(d);
  const auto [dense, available] = fit_charge(pot, l, count);
  if (available < count) throw ChargeDoesNotFit(charge_does_not_fit(d, count, available));
  // The lowest `count` sites by jittered height are taken. Sites of rows more than two jitters
  // above the row where the count is reached cannot be among them, so only the rows up to there
  // are kept; every site still draws its jitter, in the same order, so the choice is the one the
  // whole lattice would give.
  std::vector<std::pair<double, long>> rows;  // (height, sites) per lattice row
  for_each_lattice_site(pot, l.spacing, l.clearance, dense, [&](const dem::Vec3& c, long row) {
    if (row >= static_cast<long>(rows.size())) rows.resize(row + 1, {0.0, 0});
    rows[row] = {c.y(), rows[row].second + 1};
    return true;
  });
  std::vector<std::pair<double, long>> by_height;
  for (const auto& r : rows)
    if (r.second > 0) by_height.push_back(r);
  std::sort(by_height.begin(), by_height.end());
  double cutoff = by_height.back().first;
  for (long total = 0; const auto& [y, n] : by_height)
    if ((total += n) >= count) {
      cutoff = y;
      break;
    }
  cutoff += 2.0 * l.jitter + 1e-9 * d;

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-l.jitter, l.jitter);
  std::vector<Site> sites;
  for_each_lattice_site(pot, l.spacing, l.clearance, dense, [&](const dem::Vec3& c, long) {
    const dem::Vec3 x = c + dem::Vec3(u(rng), u(rng), u(rng));
    if (c.y() <= cutoff) sites.push_back({x, x.y()});
    return true;
  });
  // Lowest first; the jitter breaks ties between sites of one lattice row.
  std::stable_sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) { return a.key < b.key; });
  std::vector<dem::Vec3> out;
  out.reserve(count);
  for (int k = 0; k < count; ++k) out.push_back(sites[k].x);
  return out;
}

bool charge_fits(const PotGeometry& pot, double d, int count, long& sites) {
  sites = fit_charge(pot, lattice_for(d), count).sites;
  return sites >= count;
}

std::string charge_does_not_fit(double d, int count, long sites) {
  return std::to_string(count) + " balls of " + std::to_string(d * 1e3) + " mm do not fit: the pot holds " +
         std::to_string(sites) + " at the starting lattice spacing";
}

}  // namespace millopt::mill
