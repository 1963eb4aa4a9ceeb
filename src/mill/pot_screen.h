#pragma once
// The pot's screen (pot_walls.h): which balls of a thread's range may touch the shell, an end
// plate or a fin, and, at each step, how the screened balls touch it now. Vectorised passes that
// write one flag a ball and nothing else; each test is the contact code's own, widened by a
// margin, so a ball the screen leaves out cannot touch (tests/mill/pot_walls_test.cpp).
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/particles.h"
#include "dem/vec3.h"
#include "dem/wall_geometry.h"
#include "mill/pot_geometry.h"

namespace millopt::mill {

using dem::Mat3;

// The pot-frame centre of a ball: Q^T x, spelled out so that every pass computes it alike.
struct PotFrame {
  double q00, q10, q20, q01, q11, q21, q02, q12, q22;
  explicit PotFrame(const Mat3& Q)
      : q00(Q(0, 0)), q10(Q(1, 0)), q20(Q(2, 0)), q01(Q(0, 1)), q11(Q(1, 1)), q21(Q(2, 1)), q02(Q(0, 2)),
        q12(Q(1, 2)), q22(Q(2, 2)) {}
  double u(double x, double y, double z) const { return q00 * x + q10 * y + q20 * z; }
  double v(double x, double y, double z) const { return q01 * x + q11 * y + q21 * z; }
  double w(double x, double y, double z) const { return q02 * x + q12 * y + q22 * z; }
};

// A fin is a box from R - height outwards, width wide (every profile lies within it): a ball can
// touch it only within r of its inner face and of its sides (the tests of
// PotWalls::add_contacts_beyond_shell), here in world coordinates and widened by `margin`.
struct FinFrame {
  double ux, uy, uz, sx, sy, sz, inner, side;  // the fin's radial (u) and tangential (s) directions
  FinFrame(const PotFrame& f, double cs, double sn, const Fins& fins, double R, double margin)
      : ux(cs * f.q00 + sn * f.q01), uy(cs * f.q10 + sn * f.q11), uz(cs * f.q20 + sn * f.q21),
        sx(cs * f.q01 - sn * f.q00), sy(cs * f.q11 - sn * f.q10), sz(cs * f.q21 - sn * f.q20),
        inner(R - fins.height - margin), side(0.5 * fins.width + margin) {}
  bool near(double x, double y, double z, double r) const {
    const double u = ux * x + uy * y + uz * z, s = sx * x + sy * y + sz * z;
    return (u > inner - r) & (std::abs(s) < side + r);
  }
};

// Per thread: which balls of its range [lo, hi) the last screen kept, and how they touch the
// pot now (indices relative to lo).
struct ScreenedBalls {
  std::size_t lo = 0, hi = 0, screened = 0;
  std::vector<std::uint8_t> flag;
  std::vector<std::uint32_t> index;            // `screened` of them
  std::vector<std::uint32_t> on_shell, beyond;  // balls; positions in `index`
  std::vector<double> x, y, z, radius;          // of the screened balls, in the order of `index`
  void resize(std::size_t n) {
    if (flag.size() >= n) return;
    flag.resize(n);
    index.resize(n);
    on_shell.resize(n);
    beyond.resize(n);
  }
  void resize_screened() {  // after a screen
    if (x.size() >= screened) return;
    for (auto* v : {&x, &y, &z, &radius}) v->resize(screened);
  }
};

template <bool HasFins>
class PotScreen {
 public:
  explicit PotScreen(const PotGeometry& pot) : pot_(pot) {
    for (int k = 0; k < (HasFins ? pot.fins.count : 0); ++k) {
      fin_cos_.push_back(std::cos(pot.fin_angle(k)));
      fin_sin_.push_back(std::sin(pot.fin_angle(k)));
    }
  }

  // The fins' directions in the pot frame (none without fins), which the contact code shares.
  const std::vector<double>& fin_cos() const { return fin_cos_; }
  const std::vector<double>& fin_sin() const { return fin_sin_; }

  // Screens balls [lo, hi) into `near`: those within `margin` of touching the shell, an end
  // plate or a fin, or with a contact to release (`contacts`, indexed by ball, nonzero).
  void screen(const dem::Particles& p, std::size_t lo, std::size_t hi, const Mat3& orientation,
              const std::uint8_t* contacts, double margin, ScreenedBalls& near) const {
    near.resize(hi - lo);
    near.lo = lo;
    near.hi = hi;
    flag_near(p, lo, hi - lo, orientation, contacts, margin, near.flag.data());
    near.screened = 0;
    for (std::size_t k = 0; k < hi - lo; ++k) {  // compaction without a branch
      near.index[near.screened] = static_cast<std::uint32_t>(k);
      near.screened += near.flag[k];
    }
    near.resize_screened();
  }

  // For the screened balls m: bit 0 of near.flag[m]: ball index[m] touches the shell; bit 1: it
  // may touch an end plate or a fin. The shell test is cylinder_inside_contact's; the others are
  // widened by `margin`.
  void sort(const dem::Particles& p, const Mat3& orientation, double margin, ScreenedBalls& near) const {
    copy_screened(p, near);
    const PotFrame f(orientation);
    const double R = pot_.radius(), half_length = plate_half_length();
    const std::size_t n = near.screened;
    const double *__restrict x = near.x.data(), *__restrict y = near.y.data(), *__restrict z = near.z.data();
    const double* __restrict radius = near.radius.data();
    std::uint8_t* __restrict flag = near.flag.data();
#pragma omp simd
    for (std::size_t m = 0; m < n; ++m) {
      const double u = f.u(x[m], y[m], z[m]), v = f.v(x[m], y[m], z[m]), w = f.w(x[m], y[m], z[m]);
      const bool shell = dem::cylinder_inside_touches(u * u + v * v, radius[m], R);
      const bool plate = std::abs(w) >= half_length - radius[m] - margin;
      flag[m] = static_cast<std::uint8_t>(shell | (plate << 1));
    }
    mark_fins(f, x, y, z, radius, n, margin, 2, flag);
  }

 private:
  // The end plates' distance from the middle [m]; a periodic slice has none, so that no centre
  // is near them.
  double plate_half_length() const { return pot_.periodic ? INFINITY : 0.5 * pot_.length; }

  // flag[k] = whether ball lo + k (k < n) is within `margin` of touching a surface, or has a
  // contact to release.
  void flag_near(const dem::Particles& p, std::size_t lo, std::size_t n, const Mat3& orientation,
                 const std::uint8_t* __restrict contacts_of_all, double margin, std::uint8_t* __restrict flag) const {
    const PotFrame f(orientation);
    const double R = pot_.radius(), half_length = plate_half_length();
    const double *__restrict x = p.x.data() + lo, *__restrict y = p.y.data() + lo, *__restrict z = p.z.data() + lo;
    const double* __restrict radius = p.radius.data() + lo;
    const std::uint8_t* __restrict contacts = contacts_of_all + lo;
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const double u = f.u(x[k], y[k], z[k]), v = f.v(x[k], y[k], z[k]), w = f.w(x[k], y[k], z[k]);
      const double clear = R - radius[k] - margin;
      // Bitwise, not short-circuit: no branch in the loop.
      const bool near_wall = (clear <= 0.0) | (u * u + v * v >= clear * clear) |
                             (std::abs(w) >= half_length - radius[k] - margin);
      flag[k] = static_cast<std::uint8_t>(near_wall | (contacts[k] != 0));
    }
    mark_fins(f, x, y, z, radius, n, margin, 1, flag);
  }

  // flag[k] |= bit for each ball k < n (centres x, y, z, radii) within `margin` of a fin's reach.
  void mark_fins(const PotFrame& f, const double* __restrict x, const double* __restrict y,
                 const double* __restrict z, const double* __restrict radius, std::size_t n, double margin,
                 std::uint8_t bit, std::uint8_t* __restrict flag) const {
    if constexpr (HasFins) {
      for (std::size_t fin = 0; fin < fin_cos_.size(); ++fin) {
        const FinFrame g(f, fin_cos_[fin], fin_sin_[fin], pot_.fins, pot_.radius(), margin);
#pragma omp simd
        for (std::size_t k = 0; k < n; ++k) flag[k] |= static_cast<std::uint8_t>(g.near(x[k], y[k], z[k], radius[k]) * bit);
      }
    }
  }

  // The screened balls' centres and radii into contiguous arrays, in scalar loads: the passes
  // over them then read plain vectors (gathers cost more than they save on some cores).
  [[gnu::optimize("no-tree-vectorize")]] static void copy_screened(const dem::Particles& p, ScreenedBalls& near) {
    const std::size_t n = near.screened;
    const double *__restrict x = p.x.data() + near.lo, *__restrict y = p.y.data() + near.lo,
                 *__restrict z = p.z.data() + near.lo, *__restrict radius = p.radius.data() + near.lo;
    double *__restrict cx = near.x.data(), *__restrict cy = near.y.data(), *__restrict cz = near.z.data(),
           *__restrict cr = near.radius.data();
    const std::uint32_t* __restrict index = near.index.data();
    for (std::size_t m = 0; m < n; ++m) {
      const std::uint32_t k = index[m];
      cx[m] = x[k]; cy[m] = y[k]; cz[m] = z[k]; cr[m] = radius[k];
    }
  }

  const PotGeometry pot_;
  std::vector<double> fin_cos_, fin_sin_;
};

}  // namespace millopt::mill
