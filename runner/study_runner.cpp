#include "study_runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "backend.h"
#include "checkpoint.h"
#include "runner/exit_codes.h"
#include "cost_model.h"
#include "interrupt.h"
#include "io/atomic_file.h"
#include "io/calibration_json.h"
#include "io/input_error.h"
#include "io/journal.h"
#include "io/json_node.h"
#include "io/record_json.h"
#include "io/scene_json.h"
#include "io/study_json.h"
#include "io/summary_json.h"
#include "mill/stability.h"
#include "mpi_backend.h"
#include "optimizer/surrogate.h"
#include "outputs.h"
#include "plan.h"

namespace millopt::runner {

namespace {

using millopt::exit_invalid_input;
using millopt::exit_numerical_failure;
using millopt::exit_ok;
using nlohmann::json;

std::string hours(double seconds) {
  char s[32];
  if (seconds < 120) std::snprintf(s, sizeof s, "%.0f s", seconds);
  else if (seconds < 7200) std::snprintf(s, sizeof s, "%.1f min", seconds / 60);
  else std::snprintf(s, sizeof s, "%.2f h", seconds / 3600);
  return s;
}

// One updating line on a terminal, plain log lines otherwise.
void print_progress(const std::string& line) {
  static const bool tty = ::isatty(1) != 0;
  if (tty) std::printf("\r\033[K%s", line.c_str());
  else std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

// The study as the optimiser's own part of study.resolved.json.
json optimisation_json(const study::Study& st) {
  const auto& sp = st.space;
  const auto var = [](const study::Variable& v) {
    if (v.fixed) return json(*v.fixed);
    if (!v.values.empty()) return json{{"values", v.values}};
    return json{{"min", v.min}, {"max", v.max}};
  };
  json vars = {{"ball_diameter", var(sp.ball_diameter)}, {"fin_height", var(sp.fin_height)}, {"fill", var(sp.fill)},
               {"speed_fraction", var(sp.speed_fraction)}};
  const auto& o = st.optimizer;
  json opt = {{"algorithm", o.algorithm}, {"max_evaluations", o.max_evaluations}, {"seed", o.seed}};
  if (o.is_surrogate())
    opt.update({{"initial_designs", optimizer::initial_design_size(st)}, {"batch_size", o.batch_size},
                {"acquisition", o.acquisition}, {"cost_aware", o.cost_aware}, {"stop_improvement", o.stop_improvement}});
  else
    opt.update({{"local_algorithm", o.local_algorithm}, {"x_tolerance_relative", o.x_tolerance_relative}});
  const auto fidelity = [&](const study::Fidelity& f) {
    return json{{"name", f.name}, {"slice_diameters", f.slice_diameters}, {"relative_error", f.relative_error},
                {"scene_at_start_point", io::scene_to_json(study::scene_at(st, sp.design_of(sp.start(), sp.ball_diameter_choices().front()), f))}};
  };
  json out = {{"variables", vars}, {"free_variables", sp.free_names()}, {"objective", study::objective_name(st.objective)},
              {"objective_unit", study::objective_unit(st.objective)}, {"max_power", st.max_power},
              {"max_ball_mass", st.max_ball_mass}, {"optimizer", opt}, {"explore", fidelity(st.explore)}};
  if (st.confirm) out["confirm"] = fidelity(*st.confirm), out["confirm_designs"] = st.confirm_designs;
  out["scene_at_start_point"] = out["explore"]["scene_at_start_point"];
  return out;
}

json sweep_json(const study::Study& st) {
  const auto first = study::scene_of_point(st.space, st.fixed, *st.sweep, st.sweep->points().front());
  return {{"kind", "sweep"}, {"sweep", sweep_axes_json(*st.sweep)}, {"fixed", st.fixed},
          {"points", st.sweep->points().size()}, {"scene_at_first_point", io::scene_to_json(first.scene)}};
}

json resolved_study_json(const study::Study& st, const json& input, json specific, std::uint32_t seed) {
  const auto& sp = st.space;
  specific.update({{"pot_diameter", sp.pot_diameter()}, {"pot_length", sp.pot_length()}, {"volume", sp.volume},
                   {"critical_speed_rpm", mill::critical_speed_rpm(sp.pot_diameter())},
                   {"grinding", {{"initial_d50", st.grinding.initial_d50}, {"target_d50", st.grinding.target_d50},
                                 {"limit_ratio", st.grinding.limit_ratio}}},
                   {"calibration", {{"file", st.calibration_file}, {"illustrative", st.calibration_illustrative},
                                    {"relation", io::kp_relation_json(st.relation)},
                                    {"definition_known", st.calibration_definition_known}}}});
  if (!st.calibration_mismatches.empty())
    specific["calibration"]["mismatch"] = io::calibration_mismatch_note(st.calibration_file, st.calibration_mismatches);
  return {{"input", input}, {"resolved", specific}, {"provenance", io::provenance_json(sp.base.run.threads, seed)}};
}

// The resolved scene of a design at a fidelity (time step set).
mill::MillScene resolved_scene(const study::Study& st, const study::Design& d, const study::Fidelity& f) {
  mill::MillScene s = study::scene_at(st, d, f);
  mill::resolve_auto_time_step(s);
  return s;
}

// The middle of the ranges with ball size `d`.
study::Design middle_design(const study::Study& st, double d) {
  study::Design m = st.space.design_of(st.space.start(), d);
  if (std::isnan(m.ball_diameter)) m.ball_diameter = d;
  return m;
}

// The ball sizes a study uses: its listed, fixed or swept values; for a continuous range its ends
// and middle.
std::vector<double> ball_sizes(const study::Study& st) {
  if (st.sweep) {
    std::set<double> sizes;
    for (const auto& p : st.sweep->points())
      sizes.insert(study::scene_of_point(st.space, st.fixed, *st.sweep, p).design.ball_diameter);
    return {sizes.begin(), sizes.end()};
  }
  const auto& b = st.space.ball_diameter;
  if (b.is_free()) return {b.min, std::sqrt(b.min * b.max), b.max};
  return st.space.ball_diameter_choices();
}

// The cost of the study before it runs: each ball size probed (or priced at given_rate, when
// that is > 0), every evaluation priced.
struct Estimate {
  json document;
  double wall_seconds = 0;
};

Estimate estimate_cost(const study::Study& st, CostModel& cost, optimizer::Proposer* proposer, int parallel,
                       int workers, int threads, double given_rate) {
  json sizes = json::array();
  std::vector<double> explore_cost, confirm_cost;
  for (double d : ball_sizes(st)) {
    const study::Design m = middle_design(st, d);
    mill::MillScene probe_scene;
    if (st.sweep) {  // the first point with these balls
      for (const auto& p : st.sweep->points()) {
        const auto ps = study::scene_of_point(st.space, st.fixed, *st.sweep, p);
        if (ps.design.ball_diameter == d) {
          probe_scene = ps.scene;
          break;
        }
      }
    } else {
      probe_scene = study::scene_at(st, m, st.explore);
    }
    mill::MillScene s = probe_scene;
    mill::resolve_auto_time_step(s);
    Probe probe{given_rate, 1.0};
    if (given_rate <= 0) try {
        probe = CostModel::probe(probe_scene);
      } catch (const std::exception& e) {
        std::printf("estimate: the probe of the %.1f mm design failed (%s)\n", d * 1e3, e.what());
        continue;
      }
    cost.set_probe(d, probe);
    json row = {{"ball_diameter", d}, {"particle_steps_per_second", probe.rate}, {"work_factor", probe.work_factor}};
    if (!st.sweep) {
      const double work = predicted_work(s), sec = cost.predicted_seconds(s);
      explore_cost.push_back(sec);
      // The balls directly: work over revolutions would miscount a rocking mill, which samples whole swings.
      row.update({{"balls_simulated", simulated_balls(s)},
                  {"time_step", s.run.time_step}, {"explore_seconds", sec}, {"explore_work", work}});
      if (st.confirm) {
        const mill::MillScene c = resolved_scene(st, m, *st.confirm);
        confirm_cost.push_back(cost.predicted_seconds(c));
        row["confirm_seconds"] = confirm_cost.back();
      }
    }
    sizes.push_back(row);
  }
  const auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x / static_cast<double>(v.size());
    return v.empty() ? 0.0 : s;
  };
  json parts = json::object();
  std::vector<double> queue, confirm_queue;  // each evaluation's price, in the runner's order
  int lag = std::max(1, st.optimizer.batch_size);
  if (st.sweep) {
    for (const auto& p : st.sweep->points()) {
      mill::MillScene s = study::scene_of_point(st.space, st.fixed, *st.sweep, p).scene;
      mill::resolve_auto_time_step(s);
      queue.push_back(cost.predicted_seconds(s));
    }
    parts["points"] = queue.size();
    lag = static_cast<int>(queue.size());  // a sweep's points do not wait for one another
  } else {
    const int budget = proposer ? proposer->budget() : st.optimizer.max_evaluations;
    double initial = 0;
    int n0 = 0;
    if (st.optimizer.is_surrogate() && proposer) {  // the initial design is known: price it design by design
      n0 = std::min(budget, optimizer::initial_design_size(st));
      for (int k = 0; k < n0; ++k) {
        const auto p = proposer->propose(k, {}, {});
        if (p) {
          queue.push_back(cost.predicted_seconds(resolved_scene(st, p->design, st.explore)));
          initial += queue.back();
        }
      }
    }
    const double per = n0 > 0 ? initial / n0 : mean(explore_cost);
    queue.resize(static_cast<std::size_t>(budget), per);  // the later evaluations
    parts = {{"initial_designs", n0}, {"initial_design_seconds", initial}, {"later_evaluations", budget - n0},
             {"seconds_per_later_evaluation", per}};
    if (st.confirm) {
      confirm_queue.assign(static_cast<std::size_t>(st.confirm_designs), mean(confirm_cost));
      parts.update({{"confirm_evaluations", st.confirm_designs}, {"confirm_seconds", mean(confirm_cost) * st.confirm_designs}});
    }
  }
  const int evaluations = static_cast<int>(queue.size() + confirm_queue.size());
  const double cpu = std::accumulate(queue.begin(), queue.end(), 0.0) +
                     std::accumulate(confirm_queue.begin(), confirm_queue.end(), 0.0);
  Estimate e;
  // Scheduled, not divided: unequal evaluations and the optimiser's batches leave workers idle.
  e.wall_seconds = makespan(queue, confirm_queue, parallel, lag);
  e.document = {{"study", st.name}, {"workers", workers}, {"threads", threads}, {"parallel_evaluations", parallel},
                {"per_ball_size", sizes}, {"evaluations", evaluations}, {"evaluation_seconds", cpu},
                {"wall_seconds", e.wall_seconds}, {"parts", parts},
                {"rates", given_rate > 0 ? "given with --rate" : "probed on this machine"},
                {"note", "the later evaluations are priced like the mean of the initial design; the surrogate's choices may differ"}};
  for (const auto& r : sizes) {
    std::printf("estimate: %.1f mm balls: %.3g particle-steps/s", r["ball_diameter"].get<double>() * 1e3,
                r["particle_steps_per_second"].get<double>());
    if (r.value("work_factor", 1.0) != 1.0)
      std::printf(", the settling it needs adds %.0f %%", 100 * (r["work_factor"].get<double>() - 1));
    if (r.contains("explore_seconds"))
      std::printf(", %.3g particle-steps, %s an evaluation (%s)", r["explore_work"].get<double>(),
                  hours(r["explore_seconds"]).c_str(), st.explore.name.c_str());
    if (r.contains("confirm_seconds")) std::printf(", %s confirming", hours(r["confirm_seconds"]).c_str());
    std::printf("\n");
  }
  std::printf("estimate: %d evaluations, %s of evaluation time, %s wall time with %d at once (%d worker%s x %d thread%s)\n",
              evaluations, hours(cpu).c_str(), hours(e.wall_seconds).c_str(), parallel, workers, workers == 1 ? "" : "s",
              threads, threads == 1 ? "" : "s");
  return e;
}

std::vector<study::Record> typed(const std::vector<json>& records) {
  std::vector<study::Record> out;
  for (const auto& j : records) out.push_back(j.get<study::Record>());
  return out;
}

std::string outcome_text(const study::Study& st, const study::Record& r) {
  char s[256];
  if (r.status == study::Status::failed) return "failed: " + r.reason;
  if (r.status == study::Status::no_prediction) {
    std::snprintf(s, sizeof s, "E_W %.4g J/(kg s), no prediction: ", r.measured->specific_impact_energy.mean);
    return s + r.reason;
  }
  // The objective in the units the reports use, the grinding time beside the other objectives.
  const auto& p = *r.predicted;
  if (st.objective == study::ObjectiveKind::throughput)
    std::snprintf(s, sizeof s, "throughput %.4g kg/h (grinding time %.4g h)", p.throughput, p.grinding_time / 3600);
  else if (st.objective == study::ObjectiveKind::specific_energy)
    std::snprintf(s, sizeof s, "specific energy %.4g kWh/t (grinding time %.4g h)", p.specific_energy, p.grinding_time / 3600);
  else if (st.objective == study::ObjectiveKind::pareto)
    std::snprintf(s, sizeof s, "grinding time %.4g h, specific energy %.4g kWh/t", p.grinding_time / 3600, p.specific_energy);
  else
    std::snprintf(s, sizeof s, "grinding time %.4g h", p.grinding_time / 3600);
  return std::string(s) + (r.feasible ? "" : " (infeasible)");
}

}  // namespace

int run_study(const RunOptions& o) {
  const bool sweep = o.command == "sweep";
  study::Study st;
  json input;
  std::string identity;
  try {
    const io::JsonNode root = io::JsonNode::load_file(o.study_file);
    st = io::read_study(root);
    input = root.raw();
    std::ifstream cal(st.calibration_file);
    std::stringstream cal_text;
    cal_text << cal.rdbuf();
    // Not the checkpoint interval: a resume may change it.
    nlohmann::json id = root.raw();
    id.erase("checkpoint_interval");
    identity = id.dump() + cal_text.str();
  } catch (const io::InputError& e) {
    std::cerr << "millopt " << o.command << ": invalid study: " << e.what() << '\n';
    return exit_invalid_input;
  }
  if (sweep != st.sweep.has_value()) {
    std::cerr << "millopt " << o.command << ": " << o.study_file
              << (sweep ? ": /sweep: missing: an optimisation study (run it with millopt optimize)\n"
                        : ": /sweep: present: a sweep study (run it with millopt sweep)\n");
    return exit_invalid_input;
  }
  // The calibration must have measured E_W as this study does (docs/calibration.md).
  if (!st.calibration_definition_known)
    std::cerr << "warning: " << st.calibration_file << " records no E_W definition (written before millopt recorded one): "
              << "cannot check that it measured E_W as this study does\n";
  for (const auto& n : st.calibration_notes) std::cerr << "note: " << n << '\n';
  if (!st.calibration_mismatches.empty()) {
    std::cerr << (o.allow_calibration_mismatch ? "warning: " : "millopt " + o.command + ": ") << o.study_file
              << ": measures another E_W than its calibration " << st.calibration_file << ":\n";
    for (const auto& line : st.calibration_mismatches) std::cerr << "  " << line << '\n';
    if (!o.allow_calibration_mismatch) {
      std::cerr << "pass --allow-calibration-mismatch to run anyway (every output then says so)\n";
      return exit_invalid_input;
    }
  }
  if (o.threads > 0) st.space.base.run.threads = o.threads;
  const int threads = st.space.base.run.threads;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Mpi& mpi = Mpi::session();
  const int workers = mpi.ranks() > 1 ? mpi.ranks() - 1 : o.workers > 0 ? o.workers : std::max(1, cores / threads);
  // The journal's identity: the study and its calibration. Not the threads or the workers: a
  // study may be resumed on another machine (each record keeps the threads it ran with).
  const std::string hash = io::text_hash(identity);

  // The design loop's parts: the proposer and the plan.
  optimizer::ProposalContext context;
  context.study = &st;
  context.predicted_work = [&st](const study::Design& d) { return predicted_work(resolved_scene(st, d, st.explore)); };
  if (st.max_ball_mass > 0)
    context.admissible = [&st](const study::Design& d) {
      const mill::MillScene s = st.space.scene_of(d);
      return s.balls.count * M_PI / 6 * std::pow(d.ball_diameter, 3) * s.balls.density <= st.max_ball_mass;
    };
  std::unique_ptr<optimizer::Proposer> proposer = sweep ? nullptr : optimizer::make_proposer(context);
  const int lag = proposer ? proposer->lag() : workers;
  const int parallel = std::min(workers, sweep ? workers : lag);

  CostModel cost;
  if (o.estimate) {
    const Estimate e = estimate_cost(st, cost, proposer.get(), parallel, workers, threads, o.rate);
    io::prepare_output_directory(o.out);
    io::write_file_atomically(o.out + "/estimate.json", e.document.dump(2) + "\n");
    std::printf("wrote %s/estimate.json (no journal: nothing was run)\n", o.out.c_str());
    return exit_ok;
  }

  const std::string journal_path = o.out + "/journal.jsonl";
  if (std::filesystem::exists(journal_path) && !o.resume) {
    std::cerr << "millopt " << o.command << ": " << journal_path
              << " exists: pass --resume to continue that study, or choose another --out\n";
    return exit_invalid_input;
  }
  io::prepare_output_directory(o.out);
  std::unique_ptr<io::Journal> journal;
  try {
    journal = std::make_unique<io::Journal>(journal_path, hash);
  } catch (const std::runtime_error& e) {
    std::cerr << "millopt " << o.command << ": " << e.what() << '\n';
    return exit_invalid_input;
  }
  if (journal->dropped_torn_line()) std::printf("journal: dropped a torn last line (interrupted write)\n");
  std::map<int, study::Record> done;
  for (auto& r : typed(journal->records())) done[r.index] = std::move(r);
  {
    std::set<int> journaled;
    for (const auto& [k, r] : done) journaled.insert(k);
    remove_stale_checkpoints(o.out, journaled);
  }

  auto plan = sweep ? sweep_plan(st) : optimisation_plan(st, std::move(proposer), done);
  std::printf("millopt %s %s: study \"%s\" (%s), %s, at most %d evaluations, %d at once (%d worker%s x %d thread%s)%s\n",
              o.command.c_str(), o.study_file.c_str(), st.name.c_str(), hash.c_str(),
              sweep ? "sweep" : st.optimizer.algorithm.c_str(), plan->budget(), parallel, workers, workers == 1 ? "" : "s",
              threads, threads == 1 ? "" : "s", st.calibration_illustrative ? " (ILLUSTRATIVE calibration)" : "");
  if (!sweep && workers > lag)
    std::printf("note: optimizer.batch_size %d keeps at most %d of the %d workers busy\n", lag, lag, workers);
  if (!done.empty()) {
    std::set<int> other_threads;
    for (const auto& [k, r] : done)
      if (r.threads != threads && r.threads > 0) other_threads.insert(r.threads);
    std::printf("resuming: %zu evaluations in the journal\n", done.size());
    for (int t : other_threads)
      std::printf("note: some journaled evaluations ran with %d thread(s), this run uses %d: their trajectories differ "
                  "(their statistics agree within the errors)\n", t, threads);
  }
  // What the previous run had in flight when it was stopped (in_flight.json, kept up to date
  // below): lost, and planned again now.
  try {
    std::ifstream f(o.out + "/in_flight.json");
    const json lost = f ? json::parse(f) : json::array();
    std::string list;
    for (const auto& e : lost)
      if (!done.count(e.at("index").get<int>()))
        list += (list.empty() ? "" : ", ") + std::to_string(e.at("index").get<int>()) + " (" + e.at("where").get<std::string>() + ")";
    if (!list.empty()) std::printf("the previous run stopped with evaluations in flight, lost and run again now: %s\n", list.c_str());
  } catch (const std::exception&) {
  }
  io::write_file_atomically(o.out + "/study.resolved.json",
                            resolved_study_json(st, input, sweep ? sweep_json(st) : optimisation_json(st),
                                                sweep ? st.space.base.run.seed : st.optimizer.seed)
                                    .dump(2) + "\n");
  // The rates: those --estimate probed, then those the journal's evaluations measured.
  if (std::filesystem::exists(o.out + "/estimate.json")) {
    try {
      std::ifstream in(o.out + "/estimate.json");
      for (const auto& r : json::parse(in).at("per_ball_size"))
        cost.set_probe(r.at("ball_diameter").get<double>(),
                       {r.at("particle_steps_per_second").get<double>(), r.value("work_factor", 1.0)});
      std::printf("rates from %s/estimate.json; the ETA follows the evaluations' own as they finish\n", o.out.c_str());
    } catch (const std::exception&) {
      std::printf("note: %s/estimate.json does not read as an estimate: ignored\n", o.out.c_str());
    }
  }
  for (const auto& [k, r] : done) cost.observe(r);
  std::fflush(stdout);

  std::unique_ptr<Backend> backend = mpi.ranks() > 1 ? mpi_backend(mpi) : local_workers(workers);
  std::map<int, study::Design> planned;  // every index planned so far: done or in flight
  for (const auto& [k, r] : done) planned[k] = r.design;
  std::map<int, EvaluationTask> in_flight;
  int next = 0;
  bool ended = false;
  int code = exit_ok;
  const auto start = std::chrono::steady_clock::now();
  int computed = 0;
  const auto journal_record = [&](study::Record r) {
    if (r.status != study::Status::failed || r.measured) predict(st, r);
    journal->append(json(r));
    std::error_code ec;
    std::filesystem::remove(checkpoint_path(o.out, r.index), ec);
    cost.observe(r);
    done[r.index] = r;
    ++computed;
    // ETA: the evaluations left, priced like the mean of those done so far at today's rates.
    double per_explore = 0, per_confirm = 0;
    int n_explore = 0, n_confirm = 0;
    for (const auto& [k, d] : done) {
      if (d.proposal.source == "confirm") ++n_confirm;
      else ++n_explore;
      try {
        per_explore += cost.predicted_seconds(resolved_scene(st, d.design, st.explore));
        if (st.confirm) per_confirm += cost.predicted_seconds(resolved_scene(st, d.design, *st.confirm));
      } catch (const std::exception&) {
      }
    }
    const double n = static_cast<double>(done.size());
    const int left_explore = std::max(0, plan->exploration_budget() - n_explore);
    const int left_confirm = st.confirm && !sweep ? std::max(0, st.confirm_designs - n_confirm) : 0;
    const double eta = (left_explore * per_explore / n + left_confirm * per_confirm / n) / std::max(1, parallel);
    const auto& d = r.design;
    char line[700];
    std::snprintf(line, sizeof line, "evaluation %d [%s] (%d of at most %d): d %.1f mm, fin %.1f mm, J %.3f, N/Nc %.3f -> %s; %s; ETA %s",
                  r.index, r.fidelity.c_str(), static_cast<int>(done.size()), plan->budget(), d.ball_diameter * 1e3,
                  d.fin_height * 1e3, d.fill, d.speed_fraction, outcome_text(st, r).c_str(), hours(r.wall_time).c_str(),
                  ended && in_flight.empty() ? "0 s" : cost.known() ? hours(eta).c_str() : "unknown");
    print_progress(line);
  };
  // The evaluations in flight, on disk: whatever stops this run (a dead rank, SIGKILL, a
  // scheduler's walltime), the next --resume can say which ones were lost. mpirun kills rank 0
  // two milliseconds after its SIGTERM, too soon to say it then.
  const auto write_in_flight = [&] {
    json list = json::array();
    for (const auto& [k, t] : in_flight) list.push_back({{"index", k}, {"design", t.record.design}, {"where", backend->placement(k)}});
    io::write_file_atomically(o.out + "/in_flight.json", list.dump() + "\n");
  };
  try {
    const InterruptScope interrupts;
    for (;;) {
      // Hand out every task that may start.
      while (!ended && !InterruptScope::requested() && static_cast<int>(in_flight.size()) < backend->slots()) {
        while (planned.count(next)) ++next;
        Planned p = plan->next(next, done, planned);
        if (p.kind == Planned::Kind::wait) break;
        if (p.kind == Planned::Kind::end) {
          ended = true;
          break;
        }
        // Each evaluation of an optimisation runs with the study's seed plus its index. Common
        // random numbers (one seed for every design) were measured not to lower the variance of
        // the differences between designs (results/crn-experiment: correlations -0.64 to +0.28),
        // and a seed of its own makes a repeat of a design an independent sample.
        if (!sweep) p.scene.run.seed += static_cast<std::uint32_t>(next);
        study::Record refused;
        auto task = prepare(std::move(p.skeleton), std::move(p.scene), refused);
        planned[next] = task ? task->record.design : refused.design;
        if (!task) {
          journal_record(refused);
          continue;
        }
        task->checkpoint = {checkpoint_path(o.out, next), st.checkpoint_interval, hash};
        if (p.snapshot) {
          std::filesystem::create_directories(o.out + "/points");
          char name[64];
          std::snprintf(name, sizeof name, "/points/%03d-charge.csv", next);
          task->snapshot_path = o.out + name;
        }
        in_flight.emplace(next, *task);
        backend->submit(std::move(*task));
        write_in_flight();
      }
      if (in_flight.empty()) {
        if (ended || InterruptScope::requested()) break;
        throw std::logic_error("the plan waits for records while nothing runs");
      }
      if (auto r = backend->wait(std::chrono::milliseconds(200))) {
        in_flight.erase(r->index);
        journal_record(std::move(*r));
        write_in_flight();
      }
    }
    if (InterruptScope::requested()) code = 130;
  } catch (const EvaluationsLost& e) {
    std::fprintf(stderr, "\nmillopt %s: %s\n", o.command.c_str(), e.what());
    std::fflush(stderr);
    mpi.abandon();
    code = exit_runtime_error;
  }
  if (in_flight.empty()) std::filesystem::remove(o.out + "/in_flight.json");
  if (::isatty(1)) std::printf("\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (code == 130)
    std::printf("interrupted after %zu evaluations; the journal is consistent. Resume with:\n  millopt %s %s --out %s --resume\n",
                done.size(), o.command.c_str(), o.study_file.c_str(), o.out.c_str());
  else if (code != exit_ok)
    std::printf("stopped after %zu evaluations; the journal is consistent. Resume with:\n  millopt %s %s --out %s --resume\n",
                done.size(), o.command.c_str(), o.study_file.c_str(), o.out.c_str());
  std::printf("%d evaluations this run in %s\n", computed, hours(wall).c_str());

  std::vector<study::Record> records;
  for (const auto& [k, r] : done) records.push_back(r);
  const bool complete = code == exit_ok && ended;
  if (sweep) {
    std::vector<std::string> leading;
    for (const auto& a : st.sweep->axes) leading.push_back(study::sweep_variable_name(a.variable));
    io::write_file_atomically(o.out + "/evaluations.csv", evaluations_csv(records, leading));
    io::write_file_atomically(o.out + "/summary.md", sweep_summary(st, records, plan->budget(), o.out));
    io::write_file_atomically(o.out + "/sweep.json", sweep_state_json(st, records.size(), plan->budget()).dump(2) + "\n");
    std::printf("wrote %s/evaluations.csv, summary.md, sweep.json; make the report with: millopt report %s\n", o.out.c_str(),
                o.out.c_str());
    return code;
  }
  const json best = best_json(st, records, complete);
  io::write_file_atomically(o.out + "/evaluations.csv", evaluations_csv(records));
  io::write_file_atomically(o.out + "/best.json", best.dump(2) + "\n");
  io::write_file_atomically(o.out + "/summary.md", optimisation_summary(st, best, complete));
  if (!best.contains("recommended")) {
    std::printf("no feasible design among %zu evaluations\n", records.size());
    return code == exit_ok ? exit_numerical_failure : code;
  }
  const json& b = best["recommended"];
  std::printf("recommended design: ball %.1f mm, fin %.1f mm, J %.3f, N/Nc %.3f: %s %.4g %s (95 %% interval %.4g-%.4g), "
              "grinding time %.4g h, power %.4g W\n  (%s)\nwrote %s/best.json, summary.md, evaluations.csv, journal.jsonl\n",
              b["design"]["ball_diameter"].get<double>() * 1e3, b["design"]["fin_height"].get<double>() * 1e3,
              b["design"]["fill"].get<double>(), b["design"]["speed_fraction"].get<double>(), study::objective_name(st.objective),
              b["objective"].get<double>(), study::objective_unit(st.objective), b["interval95"][0].get<double>(),
              b["interval95"][1].get<double>(), b["grinding_time"].get<double>() / 3600, b["power"].get<double>(),
              b["basis"].get<std::string>().c_str(), o.out.c_str());
  return code;
}

}  // namespace millopt::runner
