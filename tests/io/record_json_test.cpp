// The record's JSON mapping (journal, MPI messages, reports) for the grinding time's intervals:
// an unbounded end survives the round trip, and a record from a journal written before the
// intervals neither gains nor invents them.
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

}  // namespace
}  // namespace millopt::study
