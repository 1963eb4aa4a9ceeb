#include "cli/simulate_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "runner/exit_codes.h"
#include "dem/numerical_failure.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/scene_json.h"
#include "io/snapshot_writer.h"
#include "io/summary_json.h"
#include "mill/filling.h"
#include "mill/mill_run.h"
#include "mill/pot_slice.h"
#include "mill/stability.h"

namespace millopt::cli {

namespace {

struct SimulateOptions {
  std::string scene_file;
  std::string out_dir;
  int threads = 0;
  bool allow_unstable = false;
};

int simulate(const SimulateOptions& o) {
  mill::MillScene scene;
  try {
    scene = io::load_scene_file(o.scene_file, {o.allow_unstable});
  } catch (const io::InputError& e) {
    std::cerr << "millopt simulate: invalid scene: " << e.what() << '\n';
    return exit_invalid_input;
  }
  if (o.threads > 0) scene.run.threads = o.threads;
  const std::string out = o.out_dir.empty()
                              ? "results/runs/" + std::filesystem::path(o.scene_file).stem().string()
                              : o.out_dir;
  const double nc = scene.critical_speed();
  std::printf("millopt simulate %s: D = %.3f m, L = %.3f m, %d balls of %.1f mm, N = %.2f rpm (%.3f Nc, Nc = %.2f rpm)%s%s\n",
              o.scene_file.c_str(), scene.pot.diameter, scene.pot.length, scene.balls.count, scene.balls.diameter * 1e3,
              scene.speed_rpm, scene.speed_rpm / nc, nc, scene.pot.fins.present() ? ", fins" : "",
              scene.rocking ? ", rocking" : "");
  const mill::StabilityReport st = mill::analyse_stability(scene);
  std::printf("time step %.3g s%s: stability limit %.3g s (dense-bed normal %.3g s, spin mode %.3g s; one contact %.3g s), "
              "contact %.3g s = %.1f steps, Rayleigh time %.3g s, largest expected impact %.2f m/s\n",
              scene.run.time_step, scene.run.time_step_auto ? " (auto)" : "", st.stability_limit, st.normal_limit,
              st.spin_limit, st.single_contact_limit,
              st.contact_duration, st.steps_per_contact, st.rayleigh_time, st.max_impact_speed);
  if (scene.run.periodic_slice > 0) {
    const mill::MillScene slice = mill::periodic_slice_of(scene);
    std::printf("periodic slice of %.3f m: %d balls simulated, %s; power scaled by %.4g to the whole pot\n",
                scene.run.periodic_slice, slice.balls.count,
                scene.run.end_correction ? "then the same between end plates (end correction)" : "no end plates",
                static_cast<double>(scene.balls.count) / slice.balls.count);
  }
  if (st.beyond_limit()) std::printf("warning: the time step exceeds the stability limit (--allow-unstable)\n");
  for (const auto& w : st.warnings) std::printf("warning: %s\n", w.c_str());
  std::fflush(stdout);
  std::unique_ptr<io::SnapshotWriter> snapshots;
  mill::MillResult result;
  try {
    io::prepare_output_directory(out);
    mill::SnapshotSink sink;
    if (!scene.snapshot_times.empty()) {
      snapshots = std::make_unique<io::SnapshotWriter>(out + "/snapshots", 0.5 * scene.balls.diameter);
      sink = [&](const mill::Snapshot& s) { snapshots->write(s); };
    }
    result = mill::run_mill(scene, sink);
  } catch (const mill::ChargeDoesNotFit& e) {
    std::cerr << "millopt simulate: invalid scene: " << o.scene_file << ": /balls: " << e.what() << '\n';
    return exit_invalid_input;
  } catch (const dem::NumericalFailure& e) {
    std::cerr << "millopt simulate: " << e.what() << '\n';
    io::write_file_atomically(out + "/summary.json", io::failure_json(scene, e.report()).dump(2) + "\n");
    return exit_numerical_failure;
  }
  io::prepare_output_directory(out);  // again: an hour-long run must not lose its result to a removed directory
  io::write_file_atomically(out + "/summary.json", io::summary_json(scene, result).dump(2) + "\n");
  for (const auto& w : result.warnings) std::printf("warning: %s\n", w.c_str());
  std::printf("E_W   = %.4g +- %.2g J/(kg s)  (%s relative speed)\n", result.specific_impact_energy.mean,
              result.specific_impact_energy.stderr_,
              mill::impact_speed_name(scene.run.impact_speed));
  std::printf("power = %.4g +- %.2g W", result.power.mean, result.power.stderr_);
  if (scene.rocking) std::printf(", swing %.4g +- %.2g W", result.swing_power.mean, result.swing_power.stderr_);
  std::printf("\ncollisions %ld in %.3f s sampled; %ld steps in %.1f s (%.3g particle-steps/s, %d threads)\n",
              result.totals.total_collisions(), result.sampled_time, result.steps, result.stepping_wall_time,
              result.particle_steps_per_second, scene.run.threads);
  std::printf("wrote %s/summary.json\n", out.c_str());
  return exit_ok;
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one mill scene and write DIR/summary.json (E_W, power, collisions)");
  cmd->add_option("scene", o->scene_file, "Scene file (JSON); its keys: docs/reference/scene.md, or millopt schema scene")->required();
  cmd->add_option("--out", o->out_dir, "Output directory (default results/runs/<scene name>)");
  cmd->add_option("--threads", o->threads, "Threads (overrides run.threads; results depend on it bit-wise)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--allow-unstable", o->allow_unstable, "Run a time step beyond the scene's stability limit");
  cmd->callback([o] { throw CLI::RuntimeError(simulate(*o)); });
}

}  // namespace millopt::cli
