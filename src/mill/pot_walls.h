#pragma once
// The pot as a boundary of the DEM step: shell, end plates and fins, handled analytically in the
// pot frame (no mesh). Instantiated per scene with or without fins and rocking, so a smooth
// tumbling pot runs none of the fin or swing arithmetic.
//
// Most balls touch nothing. Vectorised passes over a thread's range (pot_screen.h) screen the
// balls within `screen_reach` of a surface (and those with a contact), and the screen is kept
// until the balls and the pot may have closed by `screen_reach`: the engine's bound on the balls'
// travel (dem/ball_travel.h) plus the fastest pot point's speed times the time since. A ball
// outside the screen can neither touch nor hold a contact, so a kept screen changes no result
// (tests/mill/pot_walls_test.cpp).
//
// At each step a vectorised pass sorts the screened balls. Those on the shell (most of the
// contacts) get their contact geometry computed in lanes, straight into the law's batch; the few
// that may touch an end plate or a fin, or have a spring to release, go through the scalar
// contact code after them. Each ball's forces add up in the order shell, plates, fins.
//
// Each ball has fixed history slots: 0 shell, 1 end plate -z, 2 end plate +z, 3.. the fins.
// Every contact also adds the power the pot delivers to the charge, F_on_ball . v_wall, split into
// the tumbling part (Omega axis x r) and the swing part (theta' e_x x r), in per-thread tallies.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "dem/ball_travel.h"
#include "dem/particles.h"
#include "dem/surface_batch.h"
#include "dem/wall_contact.h"
#include "mill/pot_geometry.h"
#include "mill/pot_motion.h"
#include "mill/pot_screen.h"

namespace millopt::mill {

using dem::ContactKind;
using dem::SurfaceContact;

struct alignas(64) PowerTally {  // per thread, on its own cache line
  double tumbling = 0.0;  // sum over steps of F . v_wall [W steps]
  double swing = 0.0;
  double dissipated = 0.0;  // by ball-wall and ball-fin contacts [J]
  double dissipated_normal = 0.0;  // its normal part [J]
};

// The screen's reach for a charge of balls of radius r: screen_reach_radii x r (bench/mill_bench).
inline constexpr double screen_reach_radii = 0.1;

template <bool HasFins, bool HasRocking>
class PotWalls {
 public:
  static constexpr int first_fin_slot = 3;

  // screen_reach [m]: see above; 0 screens at every evaluation.
  PotWalls(const PotGeometry& pot, const PotMotion& motion, const dem::ContactParams& ball_wall, std::size_t balls,
           int threads, double screen_reach)
      : pot_(pot), fin_prism_(fin_prism(pot.fins, pot.radius(), fin_half_length(pot))),
        motion_(motion), params_(ball_wall), screen_reach_(screen_reach), screen_(pot), power_(threads), near_(threads) {
    if (!(screen_reach >= 0.0) || !std::isfinite(screen_reach))
      throw std::invalid_argument("pot screen reach must be >= 0 and finite, in m");
    history_.resize(balls, first_fin_slot + (HasFins ? pot.fins.count : 0));
  }

  void begin_force_evaluation(double time, const dem::BallTravel& travel) {
    history_.now = travel.step;
    pose_ = motion_.template pose<HasRocking>(time);
    const double balls = travel.reset ? INFINITY : travel.since_reset - screened_travel_;
    const double walls = wall_speed_bound() * std::abs(time - screened_time_);
    rescreen_ = !(balls + walls < 0.99 * screen_reach_);  // a NaN rescreens (and fails the step)
    if (rescreen_) {
      screened_time_ = time;
      screened_travel_ = travel.reset ? 0.0 : travel.since_reset;
    }
  }
  // Replaces the motion, e.g. to start the pot turning once the charge has settled.
  void start_motion(const PotMotion& motion) {
    motion_ = motion;
    screened_time_ = -INFINITY;  // the next evaluation rescreens
  }
  void permute(const std::vector<std::uint32_t>& order) { history_.permute(order); }
  const char* escape_cause() const {
    return "ball left the pot (its centre crossed a wall or entered a fin): contact too soft for the impact speed, "
           "or the time step too large";
  }
  const PotPose& pose() const { return pose_; }

  // For a checkpoint: the motion, the contact history and the power tallies. The screen is not
  // kept: the first evaluation after a load screens afresh (as after any reset of the engine's
  // travel count), which changes no result.
  void save(dem::StateWriter& w) const {
    w.value(motion_.spin_rate());
    w.value(motion_.rocking());
    w.value(motion_.start_time());
    history_.save(w);
    w.array(power_);
  }
  void load(dem::StateReader& r) {
    const double spin = r.value<double>();
    const Rocking rocking = r.value<Rocking>();
    motion_ = PotMotion(spin, rocking, r.value<double>());
    history_.load(r);
    const std::size_t threads = power_.size();
    r.array(power_);
    if (power_.size() != threads) throw dem::StateMismatch("saved pot tallies of another thread count");
    screened_time_ = -INFINITY;
  }

  // Tallies summed in thread order, then cleared: power in W x steps, dissipation in J.
  PowerTally take_power() {
    PowerTally sum;
    for (auto& t : power_) {
      sum.tumbling += t.tumbling;
      sum.swing += t.swing;
      sum.dissipated += t.dissipated;
      sum.dissipated_normal += t.dissipated_normal;
      t = PowerTally{};
    }
    return sum;
  }

  // Adds the pot's forces and torques on balls [lo, hi) to their force arrays; `escaped` gets the
  // first ball that has left the pot, unless it holds one already.
  template <class Law, class Sink>
  void add_forces(std::size_t lo, std::size_t hi, dem::Particles& p, double dt, int thread, Sink& sink,
                  std::size_t& escaped) {
    ScreenedBalls& near = near_[thread];
    const double exact = 1e-9 * pot_.radius();  // only rounding
    if (rescreen_ || near.lo != lo || near.hi != hi)
      screen_.screen(p, lo, hi, pose_.orientation, history_.contacts.data(), screen_reach_ + exact, near);
    // Of the screened balls: those on the shell, which a vectorised pass adds, and those that
    // may touch an end plate or a fin or have a spring to release, which go through the scalar
    // contact code after them (so each ball's forces add up in the order shell, plates, fins).
    screen_.sort(p, pose_.orientation, exact, near);
    const std::uint8_t* __restrict sort = near.flag.data();
    const std::uint8_t* __restrict contacts = history_.contacts.data() + lo;
    const std::size_t slots = static_cast<std::size_t>(history_.slots_per_ball);
    const std::uint8_t* __restrict touching = history_.touching.data() + lo * slots;
    std::size_t on_shell = 0, beyond = 0;
    for (std::size_t m = 0; m < near.screened; ++m) {  // without a branch
      const std::uint32_t k = near.index[m];
      const unsigned shell = sort[m] & 1u, shell_touching = touching[k * slots];
      // A spring to release: the shell's, or another surface's.
      const unsigned release = (contacts[k] != shell_touching) | (shell_touching & ~shell);
      near.on_shell[on_shell] = k;
      near.beyond[beyond] = static_cast<std::uint32_t>(m);
      on_shell += shell;
      beyond += (sort[m] >> 1) | release;
    }
    dem::SurfaceBatch batch;  // on this thread's stack
    for (std::size_t done = 0; done < on_shell;) {
      const std::size_t count = std::min(on_shell - done, dem::SurfaceBatch::capacity - batch.law.size);
      const std::size_t out = add_shell_contacts(lo, near.on_shell.data() + done, count, p, batch);
      if (out < count && escaped == dem::no_particle) escaped = lo + near.on_shell[done + out];
      done += count;
      if (batch.law.size == dem::SurfaceBatch::capacity) flush<Law>(batch, p, dt, thread, sink);
    }
    const PotFrame f(pose_.orientation);
    // The fins' profile picked once, outside the loop: the box's loop holds no prism code.
    const auto each_beyond = [&](auto prism) {
      for (std::size_t b = 0; b < beyond; ++b) {
        const std::size_t m = near.beyond[b], i = lo + near.index[m];
        if (!batch.has_room(slots)) flush<Law>(batch, p, dt, thread, sink);
        const Vec3 c(f.u(p.x[i], p.y[i], p.z[i]), f.v(p.x[i], p.y[i], p.z[i]), f.w(p.x[i], p.y[i], p.z[i]));
        if (!add_contacts_beyond_shell<decltype(prism)::value>(i, c, (sort[m] & 1) != 0, p, batch) &&
            escaped == dem::no_particle)
          escaped = i;
      }
    };
    if constexpr (HasFins) {
      if (!pot_.fins.is_box()) each_beyond(std::true_type{});
      else each_beyond(std::false_type{});
    } else {
      each_beyond(std::false_type{});
    }
    flush<Law>(batch, p, dt, thread, sink);
  }

 private:
  // No point of the pot moves faster than this [m/s]: Omega R about the pot axis, plus for a
  // rocking pot |theta'| at most A 2 pi f times the farthest point's distance from the swing axis.
  double wall_speed_bound() const {
    const double R = pot_.radius();
    double v = std::abs(motion_.spin_rate()) * R;
    if constexpr (HasRocking) {
      const Rocking& r = motion_.rocking();
      v += std::abs(r.amplitude * 2.0 * std::numbers::pi * r.frequency) * std::hypot(R, 0.5 * pot_.length);
    }
    return v;
  }

  // The shell contacts of balls lo + ball[j], j < count, which all touch it (PotScreen::sort), into
  // the batch's next lanes: their kinematics in scalar loads (gathers cost more than they save on
  // some cores), then the geometry vectorised. Returns the first j whose centre has crossed the
  // shell, or count.
  std::size_t add_shell_contacts(std::size_t lo, const std::uint32_t* __restrict ball, std::size_t count,
                                 const dem::Particles& p, dem::SurfaceBatch& batch) const {
    const std::size_t first = batch.law.size, slots = static_cast<std::size_t>(history_.slots_per_ball);
    dem::LawLanes& law = batch.law;
    alignas(64) dem::Lanes<double> cx, cy, cz, wx, wy, wz;  // centre; ball spin
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t i = lo + ball[j], h = first + j, s = i * slots;
      batch.ball[h] = static_cast<std::uint32_t>(i);
      batch.slot[h] = s;
      batch.kind[h] = ContactKind::ball_wall;
      cx[j] = p.x[i]; cy[j] = p.y[i]; cz[j] = p.z[i];
      wx[j] = p.wx[i]; wy[j] = p.wy[i]; wz[j] = p.wz[i];
      law.vx[h] = p.vx[i]; law.vy[h] = p.vy[i]; law.vz[h] = p.vz[i];
      law.m_eff[h] = p.mass[i]; law.r_eff[h] = p.radius[i];
      law.sx[h] = history_.spring[3 * s]; law.sy[h] = history_.spring[3 * s + 1]; law.sz[h] = history_.spring[3 * s + 2];
    }
    const PotFrame f(pose_.orientation);
    const double R = pot_.radius();
    const Vec3& om = pose_.angular_velocity;
    const double ox = om.x(), oy = om.y(), oz = om.z();
    double *__restrict nx = law.nx.data() + first, *__restrict ny = law.ny.data() + first, *__restrict nz = law.nz.data() + first;
    double *__restrict lvx = law.vx.data() + first, *__restrict lvy = law.vy.data() + first, *__restrict lvz = law.vz.data() + first;
    double* __restrict overlap = law.overlap.data() + first;
    const double* __restrict radius = law.r_eff.data() + first;
    double *__restrict px = batch.px.data() + first, *__restrict py = batch.py.data() + first, *__restrict pz = batch.pz.data() + first;
    double *__restrict vn = batch.normal_speed.data() + first, *__restrict v2 = batch.speed2.data() + first;
    alignas(64) dem::Lanes<std::uint8_t> out;
    std::uint8_t any_out = 0;
#pragma omp simd reduction(| : any_out)
    for (std::size_t j = 0; j < count; ++j) {
      const double u = f.u(cx[j], cy[j], cz[j]), v = f.v(cx[j], cy[j], cz[j]), w = f.w(cx[j], cy[j], cz[j]);
      const double rho = std::sqrt(u * u + v * v), eu = u / rho, ev = v / rho, r = radius[j];
      // cylinder_inside_contact in the pot frame: normal -e, point R e at the centre's height;
      // then into the world frame (Q times the pot-frame vector).
      const double n_x = -(f.q00 * eu + f.q01 * ev), n_y = -(f.q10 * eu + f.q11 * ev), n_z = -(f.q20 * eu + f.q21 * ev);
      const double ru = R * eu, rv = R * ev;
      const double qx = f.q00 * ru + f.q01 * rv + f.q02 * w, qy = f.q10 * ru + f.q11 * rv + f.q12 * w,
                   qz = f.q20 * ru + f.q21 * rv + f.q22 * w;
      // Relative velocity at the contact: v - r w x n - (pot spin x point).
      const double gx = lvx[j] - r * (wy[j] * n_z - wz[j] * n_y) - (oy * qz - oz * qy);
      const double gy = lvy[j] - r * (wz[j] * n_x - wx[j] * n_z) - (oz * qx - ox * qz);
      const double gz = lvz[j] - r * (wx[j] * n_y - wy[j] * n_x) - (ox * qy - oy * qx);
      const double depth = rho + r - R;
      // Should the rounding of rho differ from that of the test on rho^2, a grazing ball gets 0,
      // not -1 ulp (Hertz takes its square root). A NaN passes through.
      nx[j] = n_x; ny[j] = n_y; nz[j] = n_z; overlap[j] = std::max(depth, 0.0);
      lvx[j] = gx; lvy[j] = gy; lvz[j] = gz;
      px[j] = qx; py[j] = qy; pz[j] = qz;
      vn[j] = gx * n_x + gy * n_y + gz * n_z;
      v2[j] = gx * gx + gy * gy + gz * gz;
      out[j] = depth > r;
      any_out |= out[j];
    }
    law.size = first + count;
    if (!any_out) return count;
    std::size_t j = 0;
    while (!out[j]) ++j;
    return j;
  }

  // The batch's forces onto the balls, and the power the pot delivers: F . v_wall, split into
  // the tumbling part (Omega axis x r) and the swing part (theta' e_x x r).
  template <class Law, class Sink>
  void flush(dem::SurfaceBatch& batch, dem::Particles& p, double dt, int thread, Sink& sink) {
    PowerTally& power = power_[thread];
    const Vec3 spin = pose_.spin_rate * pose_.axis, swing = pose_.swing_rate * Vec3::UnitX();
    batch.flush<Law>(params_, dt, p, history_, thread, sink, [&](const Vec3& f, const Vec3& point, double loss, double normal) {
      power.tumbling += f.dot(spin.cross(point));
      power.dissipated += loss;
      power.dissipated_normal += normal;
      if constexpr (HasRocking) power.swing += f.dot(swing.cross(point));
    });
  }

  // Adds ball i's contacts with the end plates and fins (centre c in the pot frame) to the batch,
  // and forgets the springs of surfaces it has left, the shell's too unless `on_shell`; false
  // when the ball has left the pot. `Prism`: the fins are fin_prism_, else boxes.
  template <bool Prism>
  bool add_contacts_beyond_shell(std::size_t i, const Vec3& c, bool on_shell, const dem::Particles& p,
                                 dem::SurfaceBatch& batch) {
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
    if (!on_shell) release(base);
    // End plates (none in a periodic slice).
    if (!pot_.periodic && dem::plane_contact(c, r, Vec3::UnitZ(), -half_length, sc)) apply(sc, base + 1, ContactKind::ball_wall);
    else release(base + 1);
    if (!pot_.periodic && dem::plane_contact(c, r, -Vec3::UnitZ(), -half_length, sc)) apply(sc, base + 2, ContactKind::ball_wall);
    else release(base + 2);
    // Fins: boxes (or their profile's prisms) in each fin's own frame (u radial, s tangential, z
    // axial), reaching into the shell so that only their inner face, sides, edges and corners
    // can be touched.
    if constexpr (HasFins) {
      const double hw = 0.5 * pot_.fins.width;
      const double fin_end = fin_half_length(pot_);
      const Vec3 lo(R - pot_.fins.height, -hw, -fin_end), hi(R + pot_.fins.width, hw, fin_end);
      const std::vector<double>&fin_cos = screen_.fin_cos(), &fin_sin = screen_.fin_sin();
      for (int k = 0; k < static_cast<int>(fin_cos.size()); ++k) {
        const std::size_t slot = base + first_fin_slot + k;
        const double cs = fin_cos[k], sn = fin_sin[k];
        const double u = cs * c.x() + sn * c.y(), s = -sn * c.x() + cs * c.y();
        // Beyond r of the fin's inner face or of its sides box_contact finds nothing either.
        // Every profile lies within the box, so the same holds for it.
        const bool beside = u > lo.x() - r && std::abs(s) < hw + r;
        if (beside && (Prism ? dem::prism_contact(Vec3(u, s, c.z()), r, fin_prism_, sc)
                             : dem::box_contact(Vec3(u, s, c.z()), r, lo, hi, sc))) {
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

  // How far the fins reach either way along the axis [m]: a periodic slice's never end.
  static double fin_half_length(const PotGeometry& pot) { return pot.periodic ? 1e9 : 0.5 * pot.length; }

  const PotGeometry pot_;
  const dem::RoundedPrism fin_prism_;  // a fin in its frame, for the profiles other than the box
  PotMotion motion_;
  const dem::ContactParams params_;
  const double screen_reach_;
  bool rescreen_ = true;
  double screened_time_ = -INFINITY;  // [s] of the last screen
  double screened_travel_ = 0.0;      // the engine's BallTravel::since_reset then [m]
  const PotScreen<HasFins> screen_;
  dem::WallHistory history_;
  std::vector<PowerTally> power_;
  std::vector<ScreenedBalls> near_;  // per thread
  PotPose pose_{Mat3::Identity(), Vec3::Zero(), Vec3::UnitZ(), 0.0, 0.0};
};

}  // namespace millopt::mill
