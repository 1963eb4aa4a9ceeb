#pragma once
// The pot as a boundary of the DEM step: shell, end plates and fins, handled analytically in the
// pot frame (no mesh). Instantiated per scene with or without fins and rocking, so a smooth
// tumbling pot runs none of the fin or swing arithmetic.
//
// Each ball has fixed history slots: 0 shell, 1 end plate -z, 2 end plate +z, 3.. the fins.
// Every contact also adds the power the pot delivers to the charge, F_on_ball . v_wall, split into
// the tumbling part (Omega axis x r) and the swing part (theta' e_x x r), in per-thread tallies.
#include <algorithm>
#include <cmath>
#include <vector>

#include "dem/particles.h"
#include "dem/surface_batch.h"
#include "dem/wall_contact.h"
#include "mill/pot_geometry.h"
#include "mill/pot_motion.h"

namespace millopt::mill {

using dem::ContactKind;
using dem::SurfaceContact;

struct alignas(64) PowerTally {  // per thread, on its own cache line
  double tumbling = 0.0;  // sum over steps of F . v_wall [W steps]
  double swing = 0.0;
  double dissipated = 0.0;  // by ball-wall and ball-fin contacts [J]
};

template <bool HasFins, bool HasRocking>
class PotWalls {
 public:
  static constexpr int first_fin_slot = 3;

  PotWalls(const PotGeometry& pot, const PotMotion& motion, const dem::ContactParams& ball_wall, std::size_t balls,
           int threads)
      : pot_(pot), motion_(motion), params_(ball_wall), power_(threads), near_(threads) {
    history_.resize(balls, first_fin_slot + (HasFins ? pot.fins.count : 0));
    for (int k = 0; k < (HasFins ? pot.fins.count : 0); ++k) {
      fin_cos_.push_back(std::cos(pot.fin_angle(k)));
      fin_sin_.push_back(std::sin(pot.fin_angle(k)));
    }
  }

  void begin_force_evaluation(double time) { pose_ = motion_.template pose<HasRocking>(time); }
  // Replaces the motion, e.g. to start the pot turning once the charge has settled.
  void start_motion(const PotMotion& motion) { motion_ = motion; }
  void permute(const std::vector<std::uint32_t>& order) { history_.permute(order); }
  const char* escape_cause() const {
    return "ball left the pot (its centre crossed a wall or entered a fin): contact too soft for the impact speed, "
           "or the time step too large";
  }
  const PotPose& pose() const { return pose_; }

  // Tallies summed in thread order, then cleared: power in W x steps, dissipation in J.
  PowerTally take_power() {
    PowerTally sum;
    for (auto& t : power_) {
      sum.tumbling += t.tumbling;
      sum.swing += t.swing;
      sum.dissipated += t.dissipated;
      t = PowerTally{};
    }
    return sum;
  }

  // Adds the pot's forces and torques on balls [lo, hi) to their force arrays; `escaped` gets the
  // first ball that has left the pot, unless it holds one already.
  template <class Law, class Sink>
  void add_forces(std::size_t lo, std::size_t hi, dem::Particles& p, double dt, int thread, Sink& sink,
                  std::size_t& escaped) {
    // Most balls touch nothing. Vectorised passes flag the balls that may touch the shell, an end
    // plate or a fin, and those with a contact to release; only they go through the contact code.
    // The passes write one flag a ball and nothing else (the pot-frame centres are recomputed for
    // the flagged balls only). Each test is the contact code's own, widened by `margin` so that
    // rounding cannot hide a contact from it.
    NearBalls& near = near_[thread];
    near.resize(hi - lo);
    const Mat3& Q = pose_.orientation;  // pot to world: the centre in the pot frame is Q^T x
    const double q00 = Q(0, 0), q10 = Q(1, 0), q20 = Q(2, 0), q01 = Q(0, 1), q11 = Q(1, 1), q21 = Q(2, 1);
    const double q02 = Q(0, 2), q12 = Q(1, 2), q22 = Q(2, 2);
    const double R = pot_.radius(), margin = 1e-9 * R;
    // A periodic slice has no end plates: no centre is near them.
    const double half_length = pot_.periodic ? INFINITY : 0.5 * pot_.length;
    const double *__restrict x = p.x.data() + lo, *__restrict y = p.y.data() + lo, *__restrict z = p.z.data() + lo;
    const double* __restrict radius = p.radius.data() + lo;
    const std::uint8_t* __restrict contacts = history_.contacts.data() + lo;
    std::uint8_t* __restrict flag = near.flag.data();
    const std::size_t n = hi - lo;
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const double u = q00 * x[k] + q10 * y[k] + q20 * z[k], v = q01 * x[k] + q11 * y[k] + q21 * z[k];
      const double w = q02 * x[k] + q12 * y[k] + q22 * z[k];
      const double clear = R - radius[k] - margin;
      // Bitwise, not short-circuit: no branch in the loop.
      const bool near_wall = (clear <= 0.0) | (u * u + v * v >= clear * clear) |
                             (std::abs(w) >= half_length - radius[k] - margin);
      flag[k] = static_cast<std::uint8_t>(near_wall | (contacts[k] != 0));
    }
    if constexpr (HasFins) {
      // A fin is a box from R - height outwards, width wide: a ball can touch it only within r of
      // its inner face and of its sides (the tests of add_contacts, one pass per fin).
      const double inner = R - pot_.fins.height, side = 0.5 * pot_.fins.width;
      for (std::size_t f = 0; f < fin_cos_.size(); ++f) {
        // The fin's radial (u) and tangential (s) directions in the world frame.
        const double cs = fin_cos_[f], sn = fin_sin_[f];
        const double ux = cs * q00 + sn * q01, uy = cs * q10 + sn * q11, uz = cs * q20 + sn * q21;
        const double sx = cs * q01 - sn * q00, sy = cs * q11 - sn * q10, sz = cs * q21 - sn * q20;
#pragma omp simd
        for (std::size_t k = 0; k < n; ++k) {
          const double r = radius[k] + margin, u = ux * x[k] + uy * y[k] + uz * z[k], s = sx * x[k] + sy * y[k] + sz * z[k];
          flag[k] |= static_cast<std::uint8_t>((u > inner - r) & (std::abs(s) < side + r));
        }
      }
    }
    std::uint32_t* __restrict index = near.index.data();
    std::size_t candidates = 0;
    for (std::size_t k = 0; k < n; ++k) {  // compaction without a branch
      index[candidates] = static_cast<std::uint32_t>(k);
      candidates += flag[k];
    }
    const std::size_t slots = static_cast<std::size_t>(history_.slots_per_ball);
    dem::SurfaceBatch batch;  // on this thread's stack
    for (std::size_t m = 0; m < candidates; ++m) {
      const std::size_t k = index[m], i = lo + k;
      if (!batch.has_room(slots)) flush<Law>(batch, p, dt, thread, sink);
      if (!add_contacts(i, Q.transpose() * Vec3(x[k], y[k], z[k]), p, batch) && escaped == dem::no_particle) escaped = i;
    }
    flush<Law>(batch, p, dt, thread, sink);
  }

 private:
  // The batch's forces onto the balls, and the power the pot delivers: F . v_wall, split into
  // the tumbling part (Omega axis x r) and the swing part (theta' e_x x r).
  template <class Law, class Sink>
  void flush(dem::SurfaceBatch& batch, dem::Particles& p, double dt, int thread, Sink& sink) {
    PowerTally& power = power_[thread];
    const Vec3 spin = pose_.spin_rate * pose_.axis, swing = pose_.swing_rate * Vec3::UnitX();
    batch.flush<Law>(params_, dt, p, history_, thread, sink, [&](const Vec3& f, const Vec3& point, double loss) {
      power.tumbling += f.dot(spin.cross(point));
      power.dissipated += loss;
      if constexpr (HasRocking) power.swing += f.dot(swing.cross(point));
    });
  }

  // Adds ball i's contacts with the pot (centre c in the pot frame) to the batch, and forgets the
  // springs of surfaces it has left; false when the ball has left the pot.
  bool add_contacts(std::size_t i, const Vec3& c, const dem::Particles& p, dem::SurfaceBatch& batch) {
    const Mat3& Q = pose_.orientation;
    const double r = p.radius[i], R = pot_.radius(), half_length = 0.5 * pot_.length;
    const std::size_t base = i * static_cast<std::size_t>(history_.slots_per_ball);
    const bool had_contacts = history_.contacts[i] != 0;  // else there is nothing to release
    auto release = [&](std::size_t slot) {
      if (had_contacts) history_.release(i, slot);
    };
    bool inside = true;
    auto apply = [&](const SurfaceContact& pot_contact, std::size_t slot, ContactKind kind) {
      const SurfaceContact w{Q * pot_contact.normal, pot_contact.overlap, Q * pot_contact.point};
      if (pot_contact.overlap > r) inside = false;
      batch.add(i, w, p, pose_.angular_velocity.cross(w.point), history_, slot, kind);
    };

    SurfaceContact sc;
    // Shell.
    if (dem::cylinder_inside_contact(c, r, R, sc)) apply(sc, base, ContactKind::ball_wall);
    else release(base);
    // End plates (none in a periodic slice).
    if (!pot_.periodic && dem::plane_contact(c, r, Vec3::UnitZ(), -half_length, sc)) apply(sc, base + 1, ContactKind::ball_wall);
    else release(base + 1);
    if (!pot_.periodic && dem::plane_contact(c, r, -Vec3::UnitZ(), -half_length, sc)) apply(sc, base + 2, ContactKind::ball_wall);
    else release(base + 2);
    // Fins: boxes in each fin's own frame (u radial, s tangential, z axial), reaching into the
    // shell so that only their inner face, sides, edges and corners can be touched.
    if constexpr (HasFins) {
      const double hw = 0.5 * pot_.fins.width;
      const double fin_end = pot_.periodic ? 1e9 : half_length;  // a periodic slice's fins never end
      const Vec3 lo(R - pot_.fins.height, -hw, -fin_end), hi(R + pot_.fins.width, hw, fin_end);
      for (int k = 0; k < static_cast<int>(fin_cos_.size()); ++k) {
        const std::size_t slot = base + first_fin_slot + k;
        const double cs = fin_cos_[k], sn = fin_sin_[k];
        const double u = cs * c.x() + sn * c.y(), s = -sn * c.x() + cs * c.y();
        // Beyond r of the fin's inner face or of its sides box_contact finds nothing either.
        const bool beside = u > lo.x() - r && std::abs(s) < hw + r;
        if (beside && dem::box_contact(Vec3(u, s, c.z()), r, lo, hi, sc)) {
          // Back to the pot frame: rotate by the fin angle.
          const Vec3 n(cs * sc.normal.x() - sn * sc.normal.y(), sn * sc.normal.x() + cs * sc.normal.y(), sc.normal.z());
          const Vec3 q(cs * sc.point.x() - sn * sc.point.y(), sn * sc.point.x() + cs * sc.point.y(), sc.point.z());
          apply(SurfaceContact{n, sc.overlap, q}, slot, ContactKind::ball_fin);
        } else {
          release(slot);
        }
      }
    }
    return inside;
  }

  const PotGeometry pot_;
  PotMotion motion_;
  const dem::ContactParams params_;
  dem::WallHistory history_;
  std::vector<double> fin_cos_, fin_sin_;
  std::vector<PowerTally> power_;
  // Per thread: which balls of its range may touch the pot.
  struct NearBalls {
    std::vector<std::uint8_t> flag;
    std::vector<std::uint32_t> index;  // of the flagged balls, relative to the range's start
    void resize(std::size_t n) {
      if (flag.size() >= n) return;
      flag.resize(n);
      index.resize(n);
    }
  };
  std::vector<NearBalls> near_;
  PotPose pose_{Mat3::Identity(), Vec3::Zero(), Vec3::UnitZ(), 0.0, 0.0};
};

}  // namespace millopt::mill
