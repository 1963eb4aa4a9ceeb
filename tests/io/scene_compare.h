#pragma once
// Every field of two resolved scenes, compared by name: for the round trips of a scene through a
// file (io::scene_to_json, then io::read_scene) and through the exact codec that carries a scene
// to an MPI rank (io::scene_wire_json, scene_from_wire). Written out field by field, apart from
// either codec, so that a field one of them drops shows here. Used by
// tests/io/scene_round_trip_test.cpp and the loader fuzz target (tests/fuzz/loader_fuzz.cpp).
#include <cmath>
#include <sstream>
#include <string>

#include "mill/mill_scene.h"

namespace millopt::test {

enum class RoundTrip {
  exact,  // the wire codec: every field, bit for bit
  // A scene file: the same scene for a run, in the user's units. The swing frequency and
  // amplitude go through swings per minute and degrees (within 4 units of rounding); the fields a
  // file does not carry are left out: run.time_step_auto ("auto" is written as the step it
  // resolved to), the convergence table's time_step_factor, predicted_relative_error and
  // periodic_slice_diameters (read with run.target_relative_error, written as what they set),
  // batch_revolutions (not a scene key) and pot.periodic (set by the run for a slice).
  file,
};

// The names of the fields that differ, with both values ("" when none).
inline std::string scene_differences(const mill::MillScene& a, const mill::MillScene& b, RoundTrip how) {
  std::ostringstream out;
  out.precision(17);
  const auto same = [&](const char* name, auto x, auto y) {
    if (!(x == y)) out << name << ": " << x << " -> " << y << "; ";
  };
  const auto close = [&](const char* name, double x, double y) {
    if (how == RoundTrip::exact) return same(name, x, y);
    if (!(std::abs(x - y) <= 4 * 2.220446049250313e-16 * std::abs(x))) out << name << ": " << x << " -> " << y << "; ";
  };
  const bool exact = how == RoundTrip::exact;
  same("mill.diameter", a.pot.diameter, b.pot.diameter);
  same("mill.length", a.pot.length, b.pot.length);
  same("mill.fins.count", a.pot.fins.count, b.pot.fins.count);
  same("mill.fins.height", a.pot.fins.height, b.pot.fins.height);
  same("mill.fins.width", a.pot.fins.width, b.pot.fins.width);
  same("mill.fins.profile", static_cast<int>(a.pot.fins.profile), static_cast<int>(b.pot.fins.profile));
  same("mill.fins.top_width", a.pot.fins.top_width, b.pot.fins.top_width);
  if (exact) same("pot.periodic", a.pot.periodic, b.pot.periodic);
  same("mill.speed.rpm", a.speed_rpm, b.speed_rpm);
  same("mill.rocking (present)", a.rocking.has_value(), b.rocking.has_value());
  if (a.rocking && b.rocking) {
    close("mill.rocking.frequency", a.rocking->frequency, b.rocking->frequency);
    close("mill.rocking.amplitude", a.rocking->amplitude, b.rocking->amplitude);
  }
  same("balls.diameter", a.balls.diameter, b.balls.diameter);
  same("balls.count", a.balls.count, b.balls.count);
  same("balls.density", a.balls.density, b.balls.density);
  same("balls.youngs_modulus", a.balls.material.youngs_modulus, b.balls.material.youngs_modulus);
  same("balls.poisson_ratio", a.balls.material.poisson_ratio, b.balls.material.poisson_ratio);
  same("balls.friction", a.balls.friction, b.balls.friction);
  same("balls.bed_porosity", a.balls.bed_porosity, b.balls.bed_porosity);
  same("wall.youngs_modulus", a.wall.material.youngs_modulus, b.wall.material.youngs_modulus);
  same("wall.poisson_ratio", a.wall.material.poisson_ratio, b.wall.material.poisson_ratio);
  same("wall.friction", a.wall.friction, b.wall.friction);
  same("powder.mass", a.powder_mass, b.powder_mass);
  same("contact.model", static_cast<int>(a.law), static_cast<int>(b.law));
  same("contact.damping_ratio", a.damping_ratio, b.damping_ratio);
  const mill::RunSettings &r = a.run, &s = b.run;
  same("run.time_step", r.time_step, s.time_step);
  if (exact) same("run.time_step_auto", r.time_step_auto, s.time_step_auto);
  if (exact) same("run.time_step_factor", r.time_step_factor, s.time_step_factor);
  same("run.settle_time", r.settle_time, s.settle_time);
  same("run.warmup_revolutions", r.warmup_revolutions, s.warmup_revolutions);
  same("run.sample_revolutions", r.sample_revolutions, s.sample_revolutions);
  same("run.batches_per_revolution", r.batches_per_revolution, s.batches_per_revolution);
  same("run.seed", r.seed, s.seed);
  same("run.threads", r.threads, s.threads);
  same("run.impact_speed", static_cast<int>(r.impact_speed), static_cast<int>(s.impact_speed));
  same("run.collision_hold_time", r.collision_hold_time, s.collision_hold_time);
  same("run.collision_min_normal_speed", r.collision_min_normal_speed, s.collision_min_normal_speed);
  same("run.law_precision", static_cast<int>(r.law_precision), static_cast<int>(s.law_precision));
  same("run.neighbour_skin", r.neighbour_skin, s.neighbour_skin);
  same("run.periodic_slice", r.periodic_slice, s.periodic_slice);
  same("run.end_correction", r.end_correction, s.end_correction);
  if (exact) {
    same("run.batch_revolutions", r.batch_revolutions, s.batch_revolutions);
    same("run.predicted_relative_error", r.predicted_relative_error, s.predicted_relative_error);
    same("run.periodic_slice_diameters", r.periodic_slice_diameters, s.periodic_slice_diameters);
  }
  same("output.snapshot_times (count)", a.snapshot_times.size(), b.snapshot_times.size());
  for (std::size_t k = 0; k < std::min(a.snapshot_times.size(), b.snapshot_times.size()); ++k)
    same("output.snapshot_times[k]", a.snapshot_times[k], b.snapshot_times[k]);
  return out.str();
}

}  // namespace millopt::test
