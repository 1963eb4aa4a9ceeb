// The decision summary: the design it recommends (the best posterior mean among the feasible
// designs: not a lucky noisy draw, not an infeasible one), what it says limits the answer (an
// extrapolated optimum, the fidelity, the assumed parameters), the sensitivity's re-rankings
// and the figures' content (the Pareto front ringed, one history series per ball size).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "io/journal.h"
#include "io/record_json.h"
#include "optimizer/design_coding.h"
#include "report/charts.h"
#include "report/decision.h"
#include "report/decision_summary.h"
#include "report/sensitivity.h"

namespace millopt::report {
namespace {

study::Study two_variable_study() {
  study::Study s;
  s.name = "t";
  s.space.volume = 0.001;
  s.space.length_to_diameter = 1;
  s.space.ball_diameter.fixed = 0.01;
  s.space.fin_height.fixed = 0.0;
  s.space.fill = {std::nullopt, 0.2, 0.45, {}};
  s.space.speed_fraction = {std::nullopt, 0.5, 0.95, {}};
  s.grinding = {4e-5, 1e-5, 0.135};
  s.relation.a = 0.0035;
  s.relation.a_stderr = 1e-5;
  s.relation.fitted_min = 4;
  s.relation.fitted_max = 20;
  return s;
}

// Grinding time 1 h at the optimum (coded 0.4, 0.7), rising quadratically.
double truth(const Eigen::VectorXd& u) { return 3600 * (1 + 2 * std::pow(u(0) - 0.4, 2) + 3 * std::pow(u(1) - 0.7, 2)); }

study::Record record(int index, const study::Design& d, double time, double log_noise) {
  study::Record r;
  r.index = index;
  r.design = d;
  r.status = study::Status::ok;
  r.feasible = true;
  r.fidelity = "explore";
  r.proposal.source = "initial";
  r.ball_mass = 1.5;
  r.friction = 0.8;
  study::Measurement m;
  m.specific_impact_energy = {10 / std::sqrt(time / 3600), 0.05};
  m.specific_impact_energy_normal = m.specific_impact_energy;
  m.specific_impact_energy_full = {5 * m.specific_impact_energy.mean, 0.2};
  m.specific_impact_energy_full_once = {4.9 * m.specific_impact_energy.mean, 0.2};
  m.power = {100, 0.5};
  m.powder_mass = 10;
  m.batches = 2;
  r.measured = m;
  study::Prediction p;
  p.objective = p.grinding_time = time;
  p.grinding_time_stderr = time * log_noise;
  p.kp = 0.0035 * m.specific_impact_energy.mean;
  p.specific_energy = 100 * time / 10 / 3.6e3;
  p.throughput = 10 / time * 3600;
  p.objective_log_noise = log_noise;
  r.predicted = p;
  return r;
}

// Records on a grid, 1 % noise; #13, at the optimum but infeasible, reads lowest; #14, far from
// it with a 30 % noise, drew a value below every other.
std::vector<study::Record> grid_records(const study::Study& s) {
  const optimizer::DesignCoding coding(s.space);
  std::vector<study::Record> records;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      Eigen::VectorXd u(2);
      u << 0.1 + 0.27 * i, 0.15 + 0.35 * j;
      records.push_back(record(static_cast<int>(records.size()), coding.decode(u), truth(u), 0.01));
    }
  Eigen::VectorXd best(2), far(2);
  best << 0.4, 0.7;
  far << 0.95, 0.05;
  records.push_back(record(12, coding.decode(best), truth(best) * 1.002, 0.01));
  records.push_back(record(13, coding.decode(best), truth(best) * 0.9, 0.01));
  records.back().feasible = false;
  records.push_back(record(14, coding.decode(far), 0.95 * 3600, 0.3));
  records.push_back(record(15, coding.decode(far), 0.5 * 3600, 0.01));
  records.back().status = study::Status::failed;
  records.back().predicted.reset();
  return records;
}

std::string summary_markdown(const study::Study& s, const std::vector<study::Record>& records, const nlohmann::json& resolved) {
  const Decision d = decide(s, records);
  ReportDocument doc("t");
  add_decision_summary(doc, {&s, &resolved, &records, &d, false, false, ""});
  return doc.markdown(".");
}

TEST(DecisionSummary, PicksTheBestPosteriorMeanAmongTheFeasibleDesigns) {
  const study::Study s = two_variable_study();
  const auto records = grid_records(s);
  const Decision d = decide(s, records);
  ASSERT_TRUE(d.found());
  EXPECT_EQ(d.recommended.index, 12) << "not the infeasible #13, not the lucky #14, not the failed #15";
  for (const auto& x : d.ranking) {
    EXPECT_NE(x.index, 13);
    EXPECT_NE(x.index, 15);
  }
  EXPECT_FALSE(d.confirmed);
  const std::string md = summary_markdown(s, records, {{"resolved", nlohmann::json::object()}});
  EXPECT_NE(md.find("Recommended: #12, 10 mm balls"), std::string::npos) << md;
  EXPECT_NE(md.find("| #12 (recommended) |"), std::string::npos) << md;
  // The interval is the model's, about its mean, not about #12's own noisy value: said.
  EXPECT_NE(md.find(", about the model's mean "), std::string::npos) << md;
}

// Where the study confirms, the answer is the best confirmed design, on its own measurement.
TEST(DecisionSummary, AConfirmedDesignIsTheAnswer) {
  const study::Study s = two_variable_study();
  auto records = grid_records(s);
  for (int k : {5, 12}) {
    study::Record c = records[static_cast<std::size_t>(k)];
    c.index = 16 + (k == 12);
    c.proposal.source = "confirm";
    c.fidelity = "confirm";
    c.predicted->objective = c.predicted->grinding_time = k == 5 ? 3500 : 3550;
    records.push_back(c);
  }
  const Decision d = decide(s, records);
  EXPECT_TRUE(d.confirmed);
  EXPECT_EQ(d.recommended.index, 16);
  EXPECT_EQ(d.exploration.best()->index, 12);
  ASSERT_EQ(d.indistinguishable().size(), 1u) << "1.4 % apart, 2 sd of the difference 2.8 %";
  EXPECT_EQ(d.indistinguishable()[0].index, 17);
  // A confirmed answer's interval is about its own measurement: no model's mean to name.
  const std::string md = summary_markdown(s, records, {{"resolved", nlohmann::json::object()}});
  EXPECT_NE(md.find("Recommended: #16"), std::string::npos) << md;
  EXPECT_EQ(md.find("about the model's mean"), std::string::npos) << md;
}

TEST(DecisionSummary, SaysSoWhenTheOptimumIsExtrapolated) {
  const study::Study s = two_variable_study();
  auto records = grid_records(s);
  const nlohmann::json resolved = {{"resolved", nlohmann::json::object()}};
  std::string md = summary_markdown(s, records, resolved);
  EXPECT_EQ(md.find("EXTRAPOLATED"), std::string::npos);
  EXPECT_NE(md.find("is inside the calibrated range 4-20 J/(kg s)"), std::string::npos) << md;
  records[12].predicted->extrapolated = true;
  md = summary_markdown(s, records, resolved);
  EXPECT_NE(md.find("EXTRAPOLATED: the recommended design's E_W"), std::string::npos) << md;
  EXPECT_NE(md.find("is outside the calibrated range 4-20 J/(kg s)"), std::string::npos) << md;
  EXPECT_NE(md.find("1 of 15 evaluations with a prediction lie outside the calibrated range"), std::string::npos) << md;
}

// The recommended design's grinding time with the calibration's error: the mean relation's
// interval and a new mill's, apart, with what the scatter of mills means for them.
TEST(DecisionSummary, GivesTheCalibrationsTwoIntervalsApart) {
  study::Study s = two_variable_study();
  auto records = grid_records(s);
  const nlohmann::json resolved = {{"resolved", nlohmann::json::object()}};
  EXPECT_EQ(summary_markdown(s, records, resolved).find("The calibration's error"), std::string::npos)
      << "records without intervals (older journals) state none";
  for (auto& r : records)
    if (r.predicted) r.predicted->grinding_time_mean95 = {3420, 3780}, r.predicted->grinding_time_new_mill95 = {2880, 4680};
  s.relation.scatter = 0.05;
  std::string md = summary_markdown(s, records, resolved);
  EXPECT_NE(md.find("the mean relation gives a grinding time of 0.95-1.05 h"), std::string::npos) << md;
  EXPECT_NE(md.find("a new mill 0.80-1.30 h (the lab's mills scatter about the relation"), std::string::npos) << md;
  s.relation.scatter_known = false;
  md = summary_markdown(s, records, resolved);
  EXPECT_NE(md.find("records no scatter of mills"), std::string::npos) << md;
  records[12].predicted->grinding_time_new_mill95[1] = INFINITY;
  md = summary_markdown(s, records, resolved);
  EXPECT_NE(md.find("a new mill from 0.8 h with no upper bound"), std::string::npos) << md;
}

TEST(DecisionSummary, NamesTheFidelityAndTheAssumedParameters) {
  study::Study s = two_variable_study();
  s.confirm = study::Fidelity{};
  s.confirm->name = "confirm";
  const auto records = grid_records(s);
  const nlohmann::json resolved = {
      {"input", {{"mill", {{"fins", {{"count", 3}, {"width", 0.01}}}, {"rocking", {{"amplitude_deg", 30}, {"swings_per_minute", 12}}}}},
                 {"balls", {{"friction", 0.8}}}}},
      {"resolved", {{"scene_at_start_point", {{"run", {{"impact_speed", "normal"}}}}}}}};
  const std::string md = summary_markdown(s, records, resolved);
  EXPECT_NE(md.find("Not confirmed: the study confirms at 'confirm', which has not run yet"), std::string::npos) << md;
  EXPECT_NE(md.find("fin width 10 mm (3 fins; the paper gives no width)"), std::string::npos) << md;
  EXPECT_NE(md.find("rocking amplitude 30 deg at 12 swings per minute"), std::string::npos) << md;
  EXPECT_NE(md.find("uncertain by about 71 %"), std::string::npos) << md;
  EXPECT_NE(md.find("E_W counted with the normal impact speed"), std::string::npos) << md;
  EXPECT_NE(md.find("ball friction 0.8 (the paper reports 0.17 for the balls alone, 0.3-0.8 with gibbsite present, and uses 0.8"),
            std::string::npos) << md;
}

// A recommended design at the edge of the study's ranges is flagged: the best may lie beyond.
// The fixed ball size and fin height are not ranges and are never flagged.
TEST(DecisionSummary, SaysSoWhenTheAnswerIsAtABoundOfTheStudy) {
  const study::Study s = two_variable_study();
  auto records = grid_records(s);
  const nlohmann::json resolved = {{"resolved", nlohmann::json::object()}};
  EXPECT_EQ(summary_markdown(s, records, resolved).find("AT A BOUND"), std::string::npos) << "an inner optimum";
  // The answer moved to the corner of fill and N/Nc, still the lowest grinding time.
  records[12].design.fill = 0.45;
  records[12].design.speed_fraction = 0.95;
  records[12].predicted->objective = records[12].predicted->grinding_time = 0.5 * 3600;
  ASSERT_EQ(decide(s, records).recommended.index, 12);
  std::string md = summary_markdown(s, records, resolved);
  EXPECT_NE(md.find("AT A BOUND: the recommended design's fill J 0.45 at the upper end of 0.2-0.45 and N/Nc 0.95 at the "
                    "upper end of 0.5-0.95 of the study's range"),
            std::string::npos) << md;
  EXPECT_EQ(md.find("ball diameter"), std::string::npos) << "a fixed variable is not a range";
  // Within 2 % of the range from the lower end of fill.
  records[12].design.fill = 0.2 + 0.004;
  records[12].design.speed_fraction = 0.7;
  ASSERT_EQ(decide(s, records).recommended.index, 12);
  md = summary_markdown(s, records, resolved);
  EXPECT_NE(md.find("AT A BOUND: the recommended design's fill J 0.204 at the lower end of 0.2-0.45 of"), std::string::npos) << md;
  EXPECT_EQ(md.find("N/Nc 0.7 at"), std::string::npos) << md;
}

// A proportional calibration's band scales every Kp alike: the ranking cannot change. With the
// other impact speeds the designs keep their order here (full = 5 x normal, full_once = 4.9 x
// normal for all), so the recommended stays first; friction needs runs. A reading that some
// records lack (journaled before it was recorded) needs new runs.
TEST(Sensitivity, RerankingsUnderTheCalibrationBandAndTheOtherImpactSpeed) {
  const study::Study s = two_variable_study();
  auto records = grid_records(s);
  const Decision d = decide(s, records);
  const nlohmann::json resolved = {{"resolved", nlohmann::json::object()}};
  const SummaryInput in{&s, &resolved, &records, &d, false, false, ""};
  auto list = rerankings(in);
  ASSERT_EQ(list.size(), 6u);
  for (int k : {0, 1}) {
    EXPECT_TRUE(list[k].computed);
    EXPECT_EQ(list[k].best, 12);
    EXPECT_TRUE(list[k].robust);
  }
  for (int k : {2, 3}) {
    EXPECT_TRUE(list[k].computed) << list[k].condition;
    EXPECT_EQ(list[k].best, 12);
  }
  EXPECT_NE(list[2].condition.find("with the full impact speed"), std::string::npos) << list[2].condition;
  EXPECT_NE(list[3].condition.find("with the full_once impact speed"), std::string::npos) << list[3].condition;
  EXPECT_FALSE(list[4].computed);
  EXPECT_NE(list[4].note.find("needs new runs: #12"), std::string::npos) << list[4].note;
  auto older = records;
  older[3].measured->specific_impact_energy_full_once = {NAN, NAN};
  const SummaryInput in_older{&s, &resolved, &older, &d, false, false, ""};
  const auto without = rerankings(in_older);
  EXPECT_FALSE(without[3].computed);
  EXPECT_NE(without[3].note.find("1 of the competing designs have no full_once reading"), std::string::npos) << without[3].note;
  // The full reading reverses the order of #12 and its runner-up: no longer first, and far behind.
  const int second = d.ranking[1].index;
  for (auto& r : records)
    if (r.index == 12) r.measured->specific_impact_energy_full.mean *= 0.5;
  list = rerankings(in);
  EXPECT_NE(list[2].best, 12);
  EXPECT_GT(list[2].recommended_rank, 1);
  EXPECT_FALSE(list[2].robust) << "runner-up #" << second;
}

// Robust means first, or behind the first by at most 2 standard deviations of the difference:
// #12 put 1.0 % and 1.7 % below its best competitor in full-speed E_W is 2.0 % and 3.4 % slower
// (t ~ E_W^-2), with 1.1 % for the difference's standard deviation (0.2 on 50 J/(kg s) each).
TEST(Sensitivity, RobustWithinTwoStandardDeviationsOfTheFirst) {
  const study::Study s = two_variable_study();
  auto records = grid_records(s);
  const Decision d = decide(s, records);
  const nlohmann::json resolved = {{"resolved", nlohmann::json::object()}};
  const SummaryInput in{&s, &resolved, &records, &d, false, false, ""};
  double best_other = 0;
  for (std::size_t k = 1; k < d.ranking.size() && k < 10; ++k)
    for (const auto& r : records)
      if (r.index == d.ranking[k].index) best_other = std::max(best_other, r.measured->specific_impact_energy_full.mean);
  for (const double below : {0.010, 0.017}) {
    for (auto& r : records)
      if (r.index == 12) r.measured->specific_impact_energy_full.mean = best_other * (1 - below);
    const Reranking x = rerankings(in)[2];
    ASSERT_TRUE(x.computed);
    EXPECT_EQ(x.recommended_rank, 2);
    EXPECT_NEAR(x.log_difference / x.log_difference_sd, below == 0.010 ? 1.8 : 3.0, 0.2);
    EXPECT_EQ(x.robust, below == 0.010) << below;
  }
}

// A linear calibration whose slope is uncertain beyond its size: at the lower edge of the band
// Kp falls with E_W, so the design with the most E_W, the recommended one, comes last.
TEST(Sensitivity, TheCalibrationBandCanReverseALinearRanking) {
  study::Study s = two_variable_study();
  s.relation.form = grinding::KpForm::linear;
  s.relation.a = 0.0035;
  s.relation.b = 0.01;
  s.relation.set_covariance(std::pow(0.002, 2), 0, 0);
  auto records = grid_records(s);
  const Decision d = decide(s, records);
  const nlohmann::json resolved = {{"resolved", nlohmann::json::object()}};
  const auto list = rerankings({&s, &resolved, &records, &d, false, false, ""});
  ASSERT_TRUE(list[0].computed);
  EXPECT_GT(list[0].recommended_rank, 5) << "lower edge";
  EXPECT_FALSE(list[0].robust);
  EXPECT_EQ(list[1].recommended_rank, 1) << "upper edge";
  EXPECT_TRUE(list[1].robust);
  EXPECT_NE(list[2].note.find("needs the calibration refitted"), std::string::npos) << list[2].note;
}

// The friction conditions read the runs --run-sensitivity makes (DIR/sensitivity/friction-<record>/,
// one sweep per competitor): at 0.9 the recommended #12 grinds 1.5 x slower and loses its place;
// at 0.7 nothing changes. With one competitor's runs missing the condition is not computed.
TEST(Sensitivity, FrictionConditionsReadTheirRuns) {
  const study::Study s = two_variable_study();
  const auto records = grid_records(s);
  const Decision d = decide(s, records);
  const std::string dir = testing::TempDir() + "/friction-runs";
  std::filesystem::remove_all(dir);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string run = dir + "/sensitivity/friction-" + std::to_string(d.ranking[k].index);
    std::filesystem::create_directories(run);
    io::Journal journal(run + "/journal.jsonl", "h");
    for (const double mu : {0.7, 0.9}) {
      study::Record r = *std::find_if(records.begin(), records.end(), [&](const auto& x) { return x.index == d.ranking[k].index; });
      r.friction = mu;
      if (r.index == 12 && mu == 0.9) r.predicted->objective *= 1.5;
      journal.append(nlohmann::json(r));
    }
  }
  const nlohmann::json resolved = {{"resolved", nlohmann::json::object()}};
  auto list = rerankings({&s, &resolved, &records, &d, false, false, dir});
  ASSERT_EQ(list.size(), 6u);
  EXPECT_TRUE(list[4].computed) << list[4].note;
  EXPECT_EQ(list[4].best, 12);
  EXPECT_TRUE(list[4].robust);
  EXPECT_TRUE(list[5].computed) << list[5].note;
  EXPECT_NE(list[5].best, 12);
  EXPECT_FALSE(list[5].robust) << "50 % slower at friction 0.9";
  std::filesystem::remove_all(dir + "/sensitivity/friction-" + std::to_string(d.ranking[2].index));
  list = rerankings({&s, &resolved, &records, &d, false, false, dir});
  EXPECT_FALSE(list[4].computed);
  EXPECT_NE(list[4].note.find("needs new runs"), std::string::npos);
}

// Two points of a friction sweep differ in nothing else: the label must say so.
// The Kp figure's bands are the predictions' intervals: for the power law symmetric in ln Kp (the
// band's ends multiply to Kp^2), and a new mill's band, wider, only where mills scatter.
TEST(Charts, KpBandsAreThePredictionsIntervals) {
  grinding::KpRelation r;
  r.form = grinding::KpForm::power_law;
  r.a = 1e-3, r.b = 0.8;
  r.set_covariance(0.04, -0.01, 0.004);
  r.fitted_min = 5, r.fitted_max = 20;
  io::PlotSpec spec = kp_plot(r, {}, {}, false);
  ASSERT_EQ(spec.series.size(), 2u) << "no scatter: no prediction band";
  const io::Series& band = spec.series[0];
  const io::Series& fit = spec.series[1];
  ASSERT_EQ(band.x.size(), fit.x.size());
  for (std::size_t k = 0; k < band.x.size(); k += 10) {
    EXPECT_NEAR(band.y[k] * band.y_high[k], fit.y[k] * fit.y[k], 1e-9 * fit.y[k] * fit.y[k]) << "at E_W " << band.x[k];
    EXPECT_LT(band.y[k], fit.y[k]);
  }
  r.scatter = 0.1;
  r.degrees_of_freedom = 4;
  spec = kp_plot(r, {}, {}, false);
  ASSERT_EQ(spec.series.size(), 3u);
  const io::Series& new_mill = spec.series[0];
  const io::Series& mean = spec.series[1];
  for (std::size_t k = 0; k < mean.x.size(); k += 10) {
    EXPECT_LT(new_mill.y[k], mean.y[k]) << "at E_W " << mean.x[k];
    EXPECT_GT(new_mill.y_high[k], mean.y_high[k]) << "at E_W " << mean.x[k];
  }
}

TEST(Charts, DesignLabelNamesTheFrictionWhereASweepVariesIt) {
  study::Record r;
  r.design = {0.01, 0.006, 0.363, 0.725};
  r.friction = 0.3;
  EXPECT_EQ(design_label(r), "10 mm balls, fin 6 mm, J 0.363, 0.725 Nc");
  r.point = {{"speed_fraction", 0.725, ""}, {"friction", 0.3, ""}};
  EXPECT_EQ(design_label(r), "10 mm balls, fin 6 mm, J 0.363, 0.725 Nc, friction 0.3");
  r.rocking = true;
  r.point = {{"motion", 1, "rocking"}};
  EXPECT_EQ(design_label(r), "10 mm balls, fin 6 mm, J 0.363, 0.725 Nc, rocking");
}

TEST(Charts, ParetoFigureRingsTheFrontAndHistoryHasOneSeriesPerBallSize) {
  const study::Study s = two_variable_study();
  auto records = grid_records(s);
  records[3].design.ball_diameter = 0.02;
  records[3].predicted->specific_energy = 1;  // the cheapest: on the front
  const std::vector<int> front = {12, 3};
  const io::PlotSpec p = pareto_plot(records, front);
  const auto ring = std::find_if(p.series.begin(), p.series.end(), [](const auto& x) { return x.title == "non-dominated (Pareto front)"; });
  ASSERT_NE(ring, p.series.end());
  EXPECT_EQ(ring->x.size(), 2u);
  EXPECT_DOUBLE_EQ(ring->x[1], records[3].predicted->grinding_time / 3600);
  ASSERT_EQ(p.labels.size(), 2u);
  EXPECT_EQ(p.labels[1].text, "#3");
  const io::PlotSpec h = history_plot(s, records);
  ASSERT_GE(h.series.size(), 3u);
  EXPECT_EQ(h.series[0].title, "10 mm balls");
  EXPECT_EQ(h.series[1].title, "20 mm balls");
  EXPECT_EQ(h.series[1].x, std::vector<double>{3});
  EXPECT_NEAR(h.series[1].y[0], records[3].predicted->grinding_time / 3600, 1e-12) << "in hours";
  EXPECT_EQ(h.y_label.rfind("grinding time [h]", 0), 0u);
}

}  // namespace
}  // namespace millopt::report
