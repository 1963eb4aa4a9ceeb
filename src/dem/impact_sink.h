#pragma once
// What the step tells its observer about collisions. A collision is the onset of a contact (the
// step in which a pair, or a ball and a surface, first overlap); the observer decides what to
// tally. Calls come from inside the parallel stages with the logical thread index, so a sink keeps
// one tally per thread and reduces them in thread order (deterministic, no atomics).
#include <cstdint>

namespace millopt::dem {

enum class ContactKind : std::uint8_t { ball_ball = 0, ball_wall = 1, ball_fin = 2 };
inline constexpr int contact_kind_count = 3;
inline const char* contact_kind_name(ContactKind k) {
  constexpr const char* names[] = {"ball_ball", "ball_wall", "ball_fin"};
  return names[static_cast<int>(k)];
}

// A sink that ignores everything; the step compiles its calls away.
struct NullImpactSink {
  void on_impact(int /*thread*/, ContactKind, double /*impact_mass*/, double /*normal_speed*/, double /*speed*/) {}
};

}  // namespace millopt::dem
