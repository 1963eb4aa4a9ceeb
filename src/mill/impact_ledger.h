#pragma once
// The collision-energy ledger behind paper Eq. 10. Every contact onset is one collision with
// impact energy 1/2 m v^2, m the ball mass (2 m* for a ball-ball pair, which is m for equal
// balls), v the relative speed at the contact point: its normal component or the full relative
// speed, both recorded. A third definition, "full_once", counts the full speed once per
// collision: an onset within the hold time of the same pair's (or ball and surface's) parting,
// or at a normal approach speed below the threshold, continues a collision (or grazes) and is
// not counted again (CollisionRule; docs/physics.md derives both values). All three are always
// recorded. One tally per thread, reduced in thread order when taken.
#include <array>
#include <cmath>
#include <vector>

#include "dem/impact_sink.h"
#include "dem/state_stream.h"

namespace millopt::mill {

enum class ImpactSpeed { normal, full, full_once };
inline const char* impact_speed_name(ImpactSpeed s) {
  return s == ImpactSpeed::full ? "full" : s == ImpactSpeed::full_once ? "full_once" : "normal";
}

// When an onset is a new collision for "full_once": the pair (or ball and surface) has been
// apart for more than hold_steps steps, and approaches at a normal speed of at least
// min_normal_speed. The zero rule counts every approaching onset.
struct CollisionRule {
  long hold_steps = 0;            // [steps]
  double min_normal_speed = 0.0;  // [m/s]
  bool operator==(const CollisionRule&) const = default;
};

// Log-spaced energy bins: 4 per decade from 1e-12 J to 1 J, plus under- and overflow.
struct SpectrumBins {
  static constexpr double lowest = 1e-12;  // [J]
  static constexpr int per_decade = 4;
  static constexpr int decades = 12;
  static constexpr int count = per_decade * decades + 2;  // [0] below lowest, [count-1] above 1 J
  static double lower_edge(int bin) { return lowest * std::pow(10.0, static_cast<double>(bin - 1) / per_decade); }
  static int bin_of(double energy) {
    if (!(energy >= lowest)) return 0;
    const int b = 1 + static_cast<int>(std::floor(std::log10(energy / lowest) * per_decade));
    return b < count - 1 ? b : count - 1;
  }
};

struct ImpactTotals {
  std::array<long, dem::contact_kind_count> collisions{};
  std::array<double, dem::contact_kind_count> energy_normal{};  // [J]
  std::array<double, dem::contact_kind_count> energy_full{};    // [J]
  std::array<long, dem::contact_kind_count> collisions_once{};  // the onsets "full_once" counts
  std::array<double, dem::contact_kind_count> energy_once{};    // [J]
  std::array<long, SpectrumBins::count> spectrum_counts{};
  std::array<double, SpectrumBins::count> spectrum_energy{};   // [J]

  long total_collisions() const { long s = 0; for (long c : collisions) s += c; return s; }
  // The energies by contact kind of one definition [J].
  const std::array<double, dem::contact_kind_count>& energy(ImpactSpeed speed) const {
    return speed == ImpactSpeed::normal ? energy_normal : speed == ImpactSpeed::full ? energy_full : energy_once;
  }
  double total_energy(ImpactSpeed speed) const {
    double s = 0;
    for (double e : energy(speed)) s += e;
    return s;
  }
  long total_collisions_once() const { long s = 0; for (long c : collisions_once) s += c; return s; }
  void add(const ImpactTotals& o) {
    for (int k = 0; k < dem::contact_kind_count; ++k) {
      collisions[k] += o.collisions[k];
      energy_normal[k] += o.energy_normal[k];
      energy_full[k] += o.energy_full[k];
      collisions_once[k] += o.collisions_once[k];
      energy_once[k] += o.energy_once[k];
    }
    for (int b = 0; b < SpectrumBins::count; ++b) {
      spectrum_counts[b] += o.spectrum_counts[b];
      spectrum_energy[b] += o.spectrum_energy[b];
    }
  }
};

class ImpactLedger {
 public:
  // The spectrum bins the energies of `spectrum_speed`'s definition ("full_once": only the
  // onsets it counts).
  ImpactLedger(int threads, ImpactSpeed spectrum_speed, CollisionRule rule = {})
      : tallies_(threads), speed_(spectrum_speed), rule_(rule) {}

  // normal_speed < 0 while approaching (contact_law.h).
  void on_impact(int thread, dem::ContactKind kind, double mass, double normal_speed, double speed, std::uint32_t steps_apart) {
    ImpactTotals& t = tallies_[thread].totals;
    const int k = static_cast<int>(kind);
    const double en = 0.5 * mass * normal_speed * normal_speed, ef = 0.5 * mass * speed * speed;
    ++t.collisions[k];
    t.energy_normal[k] += en;
    t.energy_full[k] += ef;
    const bool counted = static_cast<long>(steps_apart) > rule_.hold_steps && -normal_speed >= rule_.min_normal_speed;
    t.collisions_once[k] += counted;
    t.energy_once[k] += counted ? ef : 0.0;
    if (speed_ == ImpactSpeed::full_once && !counted) return;
    const double e = speed_ == ImpactSpeed::normal ? en : ef;
    const int b = SpectrumBins::bin_of(e);
    ++t.spectrum_counts[b];
    t.spectrum_energy[b] += e;
  }
  const CollisionRule& rule() const { return rule_; }

  // The tallies since the last take, for a checkpoint; load() refuses another thread count.
  void save(dem::StateWriter& w) const {
    w.value(speed_);
    w.value(rule_.hold_steps);
    w.value(rule_.min_normal_speed);
    w.array(tallies_);
  }
  void load(dem::StateReader& r) {
    r.expect(speed_, "impact speed");
    r.expect(rule_.hold_steps, "collision hold time");
    r.expect(rule_.min_normal_speed, "collision threshold speed");
    const std::size_t threads = tallies_.size();
    r.array(tallies_);
    if (tallies_.size() != threads) throw dem::StateMismatch("saved impact tallies of another thread count");
  }

  // Sum of the tallies in thread order since the last take; clears them.
  ImpactTotals take() {
    ImpactTotals sum;
    for (auto& t : tallies_) {
      sum.add(t.totals);
      t.totals = ImpactTotals{};
    }
    return sum;
  }

 private:
  struct alignas(64) Tally { ImpactTotals totals; };
  std::vector<Tally> tallies_;
  ImpactSpeed speed_;
  CollisionRule rule_;
};

}  // namespace millopt::mill
