// The record's JSON mapping (journal, MPI messages, reports) for the grinding time's intervals:
// an unbounded end survives the round trip, and a record from a journal written before the
// intervals neither gains nor invents them; the same for the E_W definitions recorded later.
#include <gtest/gtest.h>

#include <cmath>

#include "io/record_json.h"

namespace millopt::study {
namespace {

Record predicted_record() {
  Record r;
  r.index = 3;
  r.status = Status::ok;
  r.measured = Measurement{};
  Prediction p;
  p.grinding_time = 1000;
  p.grinding_time_stderr = 20;
  p.grinding_time_mean95 = {960, 1041};
  p.grinding_time_new_mill95 = {700, INFINITY};
  r.predicted = p;
  return r;
}

TEST(RecordJson, GrindingTimeIntervalsReadBackWithAnUnboundedEnd) {
  const nlohmann::json j = predicted_record();
  ASSERT_TRUE(j["grinding_time_new_mill95"][1].is_null()) << j.dump();  // JSON has no infinity
  const Record back = nlohmann::json::parse(j.dump()).get<Record>();
  ASSERT_TRUE(back.predicted);
  EXPECT_EQ(back.predicted->grinding_time_mean95[0], 960);
  EXPECT_EQ(back.predicted->grinding_time_mean95[1], 1041);
  EXPECT_EQ(back.predicted->grinding_time_new_mill95[0], 700);
  EXPECT_TRUE(std::isinf(back.predicted->grinding_time_new_mill95[1]));
}

TEST(RecordJson, ARecordFromBeforeTheIntervalsKeepsThemUnknown) {
  nlohmann::json j = predicted_record();
  j.erase("grinding_time_mean95");
  j.erase("grinding_time_new_mill95");
  const Record old = j.get<Record>();
  ASSERT_TRUE(old.predicted);
  EXPECT_TRUE(std::isnan(old.predicted->grinding_time_mean95[0]));
  EXPECT_TRUE(std::isnan(old.predicted->grinding_time_new_mill95[1]));
  const nlohmann::json again = old;  // rewritten (a merged journal): still without them
  EXPECT_FALSE(again.contains("grinding_time_mean95"));
  EXPECT_FALSE(again.contains("grinding_time_new_mill95"));
}

// Every E_W definition and the normal dissipation travel with the record (journal, MPI); a record
// from a journal written before full_once and the dissipation were recorded keeps them unknown.
TEST(RecordJson, EveryImpactEnergyDefinitionReadsBackAndOlderRecordsKeepTheNewOnesUnknown) {
  Record r = predicted_record();
  r.measured->specific_impact_energy = {13.3, 0.11};
  r.measured->specific_impact_energy_normal = {13.3, 0.11};
  r.measured->specific_impact_energy_full = {55.7, 0.39};
  r.measured->specific_impact_energy_full_once = {54.5, 0.38};
  r.measured->specific_dissipation_normal = {8.48, 0.07};
  const Record back = nlohmann::json::parse(nlohmann::json(r).dump()).get<Record>();
  ASSERT_TRUE(back.measured);
  EXPECT_EQ(back.measured->specific_impact_energy_full.mean, 55.7);
  EXPECT_EQ(back.measured->specific_impact_energy_full_once.mean, 54.5);
  EXPECT_EQ(back.measured->specific_impact_energy_full_once.stderr_, 0.38);
  EXPECT_EQ(back.measured->specific_dissipation_normal.mean, 8.48);
  EXPECT_EQ(back.measured->specific_dissipation_normal.stderr_, 0.07);
  nlohmann::json j = r;
  for (const char* key : {"specific_impact_energy_full_once", "specific_impact_energy_full_once_stderr",
                          "specific_dissipation_normal", "specific_dissipation_normal_stderr"})
    j.erase(key);
  const Record old = j.get<Record>();
  EXPECT_TRUE(std::isnan(old.measured->specific_impact_energy_full_once.mean));
  EXPECT_TRUE(std::isnan(old.measured->specific_dissipation_normal.mean));
  EXPECT_EQ(old.measured->specific_impact_energy_full.mean, 55.7);
  const nlohmann::json again = old;
  EXPECT_FALSE(again.contains("specific_impact_energy_full_once"));
  EXPECT_FALSE(again.contains("specific_dissipation_normal"));
}

}  // namespace
}  // namespace millopt::study
