#include "cli/design_evaluation.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "build_info.h"
#include "cli/exit_codes.h"
#include "dem/numerical_failure.h"
#include "io/atomic_file.h"
#include "io/calibration_json.h"
#include "io/input_error.h"
#include "io/json_node.h"
#include "io/scene_json.h"
#include "io/snapshot_writer.h"
#include "io/summary_json.h"
#include "io/study_json.h"
#include "mill/mill_run.h"
#include "mill/stability.h"

namespace millopt::cli {

nlohmann::json design_json(const optimizer::Design& d) {
  return {{"ball_diameter", d.ball_diameter}, {"fin_height", d.fin_height}, {"fill", d.fill},
          {"speed_fraction", d.speed_fraction}};
}

std::variant<OpenStudy, int> open_study(const std::string& command, const std::string& study_file, const std::string& out,
                                        bool resume, int threads, bool sweep) {
  OpenStudy s;
  std::string identity;
  try {
    const io::JsonNode root = io::JsonNode::load_file(study_file);
    s.study = io::read_study(root);
    s.input = root.raw();
    std::ifstream cal(s.study.calibration_file);
    std::stringstream cal_text;
    cal_text << cal.rdbuf();
    identity = root.raw().dump() + cal_text.str();
  } catch (const io::InputError& e) {
    std::cerr << "millopt " << command << ": invalid study: " << e.what() << '\n';
    return exit_invalid_input;
  }
  if (sweep != s.study.sweep.has_value()) {
    std::cerr << "millopt " << command << ": " << study_file
              << (sweep ? ": /sweep: missing: an optimisation study (run it with millopt optimize)\n"
                        : ": /sweep: present: a sweep study (run it with millopt sweep)\n");
    return exit_invalid_input;
  }
  if (threads > 0) s.study.space.base.run.threads = threads;
  identity += "threads=" + std::to_string(s.study.space.base.run.threads);
  s.hash = io::text_hash(identity);
  const std::string journal_path = out + "/journal.jsonl";
  if (std::filesystem::exists(journal_path) && !resume) {
    std::cerr << "millopt " << command << ": " << journal_path
              << " exists: pass --resume to continue that study, or choose another --out\n";
    return exit_invalid_input;
  }
  io::prepare_output_directory(out);
  try {
    s.journal = std::make_unique<io::Journal>(journal_path, s.hash);
  } catch (const std::runtime_error& e) {
    std::cerr << "millopt " << command << ": " << e.what() << '\n';
    return exit_invalid_input;
  }
  if (s.journal->dropped_torn_line()) std::printf("journal: dropped a torn last line (interrupted write)\n");
  return s;
}

nlohmann::json resolved_study_json(const OpenStudy& s, nlohmann::json specific, std::uint32_t seed) {
  const optimizer::Study& st = s.study;
  const auto& sp = st.space;
  specific.update({{"pot_diameter", sp.pot_diameter()}, {"pot_length", sp.pot_length()}, {"volume", sp.volume},
                   {"critical_speed_rpm", mill::critical_speed_rpm(sp.pot_diameter())},
                   {"grinding", {{"initial_d50", st.grinding.initial_d50}, {"target_d50", st.grinding.target_d50},
                                 {"limit_ratio", st.grinding.limit_ratio}}},
                   {"calibration", {{"file", st.calibration_file}, {"illustrative", st.calibration_illustrative},
                                    {"relation", io::kp_relation_json(st.relation)}}}});
  return {{"input", s.input}, {"resolved", specific}, {"provenance", io::provenance_json(sp.base.run.threads, seed)}};
}

namespace {
std::atomic<int> interrupts{0};
void on_signal(int) {
  if (interrupts.fetch_add(1) > 0) _exit(130);  // second signal: leave now; the journal is whole
}
}  // namespace

InterruptScope::InterruptScope() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
InterruptScope::~InterruptScope() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
bool InterruptScope::requested() { return interrupts.load() > 0; }

namespace {

// Collision rates by kind and the non-empty bins of the energy spectrum, per second sampled.
void add_collisions(nlohmann::json& rec, const mill::MillResult& r) {
  const double T = r.sampled_time;
  std::vector<double> edge, rate;
  for (int b = 1; b < mill::SpectrumBins::count; ++b)
    if (r.totals.spectrum_counts[b] > 0) {
      edge.push_back(mill::SpectrumBins::lower_edge(b));
      rate.push_back(static_cast<double>(r.totals.spectrum_counts[b]) / T);
    }
  rec["collision_rate"] = io::collision_rate_json(r.totals, T);
  rec["collision_rate_total"] = static_cast<double>(r.totals.total_collisions()) / T;
  rec["collision_spectrum"] = {{"lower_edge_J", edge}, {"rate_per_s", rate},
                               {"bins_per_decade", mill::SpectrumBins::per_decade}};
}

}  // namespace

nlohmann::json evaluate_design(const optimizer::Study& study, const optimizer::Design& d, mill::MillScene scene,
                               const std::string& snapshot_path) {
  nlohmann::json rec = {{"design", design_json(d)}, {"balls", scene.balls.count}, {"pot_diameter", scene.pot.diameter},
                        {"pot_length", scene.pot.length}, {"critical_speed_rpm", scene.critical_speed()},
                        {"ball_mass", scene.balls.count * M_PI / 6 * std::pow(d.ball_diameter, 3) * scene.balls.density},
                        {"friction", scene.balls.friction}, {"rocking", scene.rocking.has_value()}};
  const auto t0 = std::chrono::steady_clock::now();
  try {
    mill::resolve_auto_time_step(scene);
    const mill::StabilityReport st = mill::analyse_stability(scene);
    rec["time_step"] = scene.run.time_step;
    rec["stability_limit"] = st.stability_limit;
    rec["steps_per_contact"] = st.steps_per_contact;
    if (st.beyond_limit())
      throw std::invalid_argument("time step " + std::to_string(scene.run.time_step) + " s beyond this design's stability limit " +
                                  std::to_string(st.stability_limit) + " s");
    if (st.too_soft())
      throw std::invalid_argument("balls too soft for this design: expected overlap " +
                                  std::to_string(st.expected_overlap_ratio * 100) + " % of the radius");
    if (scene.balls.count < 1) throw std::invalid_argument("the filling holds no ball");
    if (!snapshot_path.empty()) scene.snapshot_times = {scene.run.warmup_revolutions * scene.revolution_period()};
    const mill::MillResult r = mill::run_mill(scene, [&](const mill::Snapshot& s) {
      if (!snapshot_path.empty()) io::write_file_atomically(snapshot_path, io::snapshot_csv(s, 4, true));
    });
    // What the DEM measured stands whatever the grinding model makes of it.
    rec.update({{"specific_impact_energy", r.specific_impact_energy.mean},
                {"specific_impact_energy_stderr", r.specific_impact_energy.stderr_},
                // Both impact speeds, whichever the study chose for E_W (run.impact_speed).
                {"specific_impact_energy_normal", r.specific_impact_energy_normal.mean},
                {"specific_impact_energy_normal_stderr", r.specific_impact_energy_normal.stderr_},
                {"specific_impact_energy_full", r.specific_impact_energy_full.mean},
                {"specific_impact_energy_full_stderr", r.specific_impact_energy_full.stderr_}, {"power", r.power.mean},
                {"power_stderr", r.power.stderr_}, {"swing_power", r.swing_power.mean},
                {"powder_mass", scene.powder_mass}, {"sampled_time", r.sampled_time},
                {"max_overlap_ratio", r.max_overlap_ratio},
                {"energy_balance_relative_error", r.energy_balance.relative_error()}, {"warnings", r.warnings}});
    add_collisions(rec, r);
    const auto range = study.relation.range_of(r.specific_impact_energy.mean);
    std::optional<optimizer::Objectives> o;
    std::string no_prediction;
    if (range == grinding::KpRelation::Range::far_outside) {
      no_prediction = "E_W = " + std::to_string(r.specific_impact_energy.mean) + " J/(kg s) lies more than " +
                      std::to_string(grinding::far_outside_factor) + "x outside the calibrated range [" +
                      std::to_string(study.relation.fitted_min) + ", " + std::to_string(study.relation.fitted_max) +
                      "]: no Kp or grinding time";
    } else {
      try {
        o = optimizer::objectives_of(study, r.specific_impact_energy.mean, r.specific_impact_energy.stderr_, r.power.mean,
                                     scene.powder_mass);
      } catch (const grinding::UnreachableTarget& e) {
        no_prediction = e.what();
      }
    }
    if (!o) {
      rec.update({{"status", "no_prediction"}, {"reason", no_prediction}, {"feasible", false}});
    } else {
      rec.update({{"status", "ok"}, {"kp", o->kp}, {"kp_stderr", o->kp_stderr}, {"grinding_time", o->grinding_time},
                  {"grinding_time_stderr", o->grinding_time_stderr}, {"specific_energy", o->specific_energy},
                  {"throughput", o->throughput}, {"objective", optimizer::objective_value(study, *o)},
                  {"extrapolated", range != grinding::KpRelation::Range::inside}});
      rec["feasible"] = (study.max_power <= 0 || r.power.mean <= study.max_power) &&
                        (study.max_ball_mass <= 0 || rec["ball_mass"].get<double>() <= study.max_ball_mass);
    }
  } catch (const dem::NumericalFailure& e) {
    rec.update({{"status", "failed"}, {"reason", e.what()}, {"feasible", false}});
  } catch (const std::invalid_argument& e) {  // charge does not fit, unstable step, too soft
    rec.update({{"status", "failed"}, {"reason", e.what()}, {"feasible", false}});
  }
  rec["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A resumed run's points may come from several builds: each record names its own.
  rec["build"] = build_info::git_describe;
  return rec;
}

nlohmann::json JournaledEvaluations::next(const nlohmann::json& key, const std::function<nlohmann::json()>& compute) {
  const int index = next_++;
  if (index < static_cast<int>(journal_.records().size())) {
    const nlohmann::json& r = journal_.records()[index];
    for (const auto& [k, v] : key.items())
      if (!r.contains(k) || r.at(k) != v)
        throw std::runtime_error("the journal does not match this run at evaluation " + std::to_string(index) + " (" + k +
                                 "; was the study or the program changed?)");
    ++replayed_;
    return r;
  }
  if (InterruptScope::requested()) throw Interrupted{};
  nlohmann::json rec = key;
  rec["index"] = index;
  rec.update(compute());
  journal_.append(rec);
  return rec;
}

std::string evaluations_csv(const std::vector<nlohmann::json>& records, const std::vector<std::string>& leading) {
  std::ostringstream c;
  c.precision(10);
  c << "index,status";
  for (const auto& k : leading) c << ",sweep_" << k;
  c << ",ball_diameter_m,fin_height_m,fill,speed_fraction,friction,rocking,balls,time_step_s,"
       "specific_impact_energy_J_per_kg_s,specific_impact_energy_stderr,power_W,power_stderr,kp_per_root_s,kp_stderr,"
       "grinding_time_s,grinding_time_stderr,specific_energy_kWh_per_t,throughput_kg_per_h,collision_rate_per_s,"
       "feasible,wall_time_s\n";
  const auto num = [](const nlohmann::json& r, const char* k) { return r.contains(k) ? r[k].dump() : std::string(); };
  for (const auto& r : records) {
    const auto& d = r["design"];
    c << r["index"] << ',' << r["status"].get<std::string>();
    for (const auto& k : leading) {  // the swept variables, from the record's "point"
      const nlohmann::json v = r.contains("point") && r["point"].contains(k) ? r["point"][k] : nlohmann::json();
      c << ',' << (v.is_string() ? v.get<std::string>() : v.is_null() ? std::string() : v.dump());
    }
    c << ',' << d["ball_diameter"] << ',' << d["fin_height"] << ',' << d["fill"] << ',' << d["speed_fraction"] << ','
      << num(r, "friction") << ',' << num(r, "rocking") << ',' << r["balls"] << ',' << num(r, "time_step") << ','
      << num(r, "specific_impact_energy") << ',' << num(r, "specific_impact_energy_stderr") << ',' << num(r, "power") << ','
      << num(r, "power_stderr") << ',' << num(r, "kp") << ',' << num(r, "kp_stderr") << ',' << num(r, "grinding_time") << ','
      << num(r, "grinding_time_stderr") << ',' << num(r, "specific_energy") << ',' << num(r, "throughput") << ','
      << num(r, "collision_rate_total") << ',' << r["feasible"] << ',' << r["wall_time"] << '\n';
  }
  return c.str();
}

void print_progress(const std::string& line) {
  static const bool tty = ::isatty(1) != 0;
  if (tty) std::printf("\r\033[K%s", line.c_str());
  else std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

}  // namespace millopt::cli
