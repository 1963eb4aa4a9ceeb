#pragma once
// What the step tells its observer about collisions. A collision is the onset of a contact (the
// step in which a pair, or a ball and a surface, first overlap); the observer decides what to
// tally. Calls come from inside the parallel stages with the logical thread index, so a sink keeps
// one tally per thread and reduces them in thread order (deterministic, no atomics).
//
// With each onset comes the number of steps since the same pair (or the same ball and surface
// slot) last came apart, so that a sink can tell a re-contact of one collision from a new one
// (mill/impact_ledger.h). The step marks where they came apart with a 32-bit stamp of the step
// count (never 0, which means "not known to have touched"): 4 bytes a pair instead of 8, and the
// wrap after 4e9 steps (hours of simulated time at microsecond steps) can at worst take one old
// parting for a recent one.
#include <cstdint>

namespace millopt::dem {

enum class ContactKind : std::uint8_t { ball_ball = 0, ball_wall = 1, ball_fin = 2 };
inline constexpr int contact_kind_count = 3;
inline const char* contact_kind_name(ContactKind k) {
  constexpr const char* names[] = {"ball_ball", "ball_wall", "ball_fin"};
  return names[static_cast<int>(k)];
}

// Steps since the last parting when none is known: the pair has not touched since the list (or
// the history) last held it, or came apart before a rebuild dropped it from the list.
inline constexpr std::uint32_t long_apart = UINT32_MAX;
// The stamp of step `step`, never 0.
inline std::uint32_t step_stamp(long step) {
  const auto s = static_cast<std::uint32_t>(step);
  return s != 0 ? s : 1;
}
// Steps from the parting stamped `parted` (0: none known) to the step stamped `now`.
inline std::uint32_t steps_apart(std::uint32_t parted, std::uint32_t now) { return parted != 0 ? now - parted : long_apart; }

// A sink that ignores everything; the step compiles its calls away.
struct NullImpactSink {
  void on_impact(int /*thread*/, ContactKind, double /*impact_mass*/, double /*normal_speed*/, double /*speed*/,
                 std::uint32_t /*steps_apart*/) {}
};

}  // namespace millopt::dem
