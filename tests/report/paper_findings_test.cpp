// The paper's findings against a sweep: each kind of claim on small curves whose verdict is
// known (shown beyond 2 standard deviations, the opposite, neither), and every shipped sweep of
// the paper's figures has its findings (a renamed study would silently lose its section).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "report/paper_findings.h"

namespace millopt::report {
namespace {

// One curve along `axis` (speed_fraction 0.8), E_W given with a common error.
std::vector<SweepPoint> curve(const std::string& axis, const std::vector<double>& x, const std::vector<double>& ew, double error,
                              const std::string& speed = "0.8") {
  std::vector<SweepPoint> points;
  for (std::size_t k = 0; k < x.size(); ++k) {
    char label[32];
    std::snprintf(label, sizeof label, "%.4g", x[k]);
    points.push_back({{{axis, label}, {"speed_fraction", speed}}, x[k], ew[k], error});
  }
  return points;
}

Finding claim(Claim c, const std::string& axis) {
  Finding f;
  f.claim = c;
  f.axis = axis;
  f.curve = {{"speed_fraction", "0.8"}};
  return f;
}

TEST(PaperFindings, ARiseIsReproducedReversedOrLostInTheNoise) {
  const Finding f = claim(Claim::rises, "friction");
  EXPECT_EQ(assess(f, curve("friction", {0.15, 0.5, 0.8}, {1, 5, 10}, 0.1)).verdict, Verdict::reproduced);
  EXPECT_EQ(assess(f, curve("friction", {0.15, 0.5, 0.8}, {10, 5, 1}, 0.1)).verdict, Verdict::not_reproduced);
  EXPECT_EQ(assess(f, curve("friction", {0.15, 0.5, 0.8}, {10, 10.1, 10.2}, 0.1)).verdict, Verdict::within_noise);
  // Up overall, but a significant step down on the way: not the paper's monotone trend.
  const Assessment a = assess(f, curve("friction", {0.15, 0.5, 0.8}, {5, 3, 10}, 0.1));
  EXPECT_EQ(a.verdict, Verdict::not_reproduced);
  EXPECT_NE(a.ours.find("falls from mu 0.15 to mu 0.5"), std::string::npos) << a.ours;
  // Large ratios in whole numbers, not in powers of ten.
  const Assessment big = assess(f, curve("friction", {0.15, 0.8}, {1, 1 + 99.7 * std::sqrt(2.0) * 0.1}, 0.1));
  EXPECT_NE(big.ours.find("first to last +1410 % (100 sd in the paper's direction)"), std::string::npos) << big.ours;
}

TEST(PaperFindings, FlatMaximumAndAboveTheFirst) {
  const Finding flat = claim(Claim::flat, "friction");
  EXPECT_EQ(assess(flat, curve("friction", {0.15, 0.5, 0.8}, {10, 10.5, 9.6}, 0.1)).verdict, Verdict::reproduced);
  EXPECT_EQ(assess(flat, curve("friction", {0.15, 0.5, 0.8}, {7, 10, 13}, 0.1)).verdict, Verdict::not_reproduced);
  EXPECT_EQ(assess(flat, curve("friction", {0.15, 0.5, 0.8}, {8.6, 10, 11.4}, 1.0)).verdict, Verdict::within_noise);
  Finding top = claim(Claim::maximum_at, "fin_height");
  top.value = 0.005;
  EXPECT_EQ(assess(top, curve("fin_height", {0, 0.005, 0.01}, {10, 13, 12}, 0.1)).verdict, Verdict::reproduced);
  EXPECT_EQ(assess(top, curve("fin_height", {0, 0.005, 0.01}, {10, 12, 13}, 0.1)).verdict, Verdict::not_reproduced);
  EXPECT_EQ(assess(top, curve("fin_height", {0, 0.005, 0.01}, {10, 12.9, 13}, 0.1)).verdict, Verdict::within_noise);
  EXPECT_EQ(assess(top, curve("fin_height", {0, 0.005, 0.01}, {10, 13, 12.9}, 0.1)).verdict, Verdict::within_noise)
      << "the largest, but not by 2 standard deviations";
  const Finding fins = claim(Claim::above_first, "fin_height");
  EXPECT_EQ(assess(fins, curve("fin_height", {0, 0.005, 0.04}, {7, 8.5, 10.6}, 0.1)).verdict, Verdict::reproduced);
  EXPECT_EQ(assess(fins, curve("fin_height", {0, 0.005, 0.04}, {7, 6, 10.6}, 0.1)).verdict, Verdict::not_reproduced);
}

TEST(PaperFindings, TwoCurvesCompared) {
  auto points = curve("friction", {0.15, 0.8}, {10, 14}, 0.1, "1");
  const auto low = curve("friction", {0.15, 0.8}, {10, 10.5}, 0.1, "0.8");
  points.insert(points.end(), low.begin(), low.end());
  Finding wider = claim(Claim::spread_larger, "friction");
  wider.curve = {{"speed_fraction", "1"}};
  EXPECT_EQ(assess(wider, points).verdict, Verdict::reproduced);
  wider.curve = {{"speed_fraction", "0.8"}};
  EXPECT_EQ(assess(wider, points).verdict, Verdict::not_reproduced);
  Finding same = claim(Claim::equal_between, "friction");
  same.value = 0.15;
  same.versus = {{"speed_fraction", "1"}};
  EXPECT_EQ(assess(same, points).verdict, Verdict::reproduced);
  same.value = 0.8;
  EXPECT_EQ(assess(same, points).verdict, Verdict::not_reproduced);
  // Differences smaller than 2 standard deviations: neither.
  auto close = curve("friction", {0.15, 0.8}, {10, 10.6}, 0.1, "1");
  const auto other = curve("friction", {0.15, 0.8}, {10, 10.5}, 0.1, "0.8");
  close.insert(close.end(), other.begin(), other.end());
  wider.curve = {{"speed_fraction", "1"}};
  EXPECT_EQ(assess(wider, close).verdict, Verdict::within_noise);
  auto apart = curve("friction", {0.15}, {10}, 0.5, "0.8");
  const auto more = curve("friction", {0.15}, {11.5}, 0.5, "1");
  apart.insert(apart.end(), more.begin(), more.end());
  same.value = 0.15;
  EXPECT_EQ(assess(same, apart).verdict, Verdict::within_noise) << "15 % apart, 4 % beyond the tolerance, 0.6 sd";
}

TEST(PaperFindings, EveryShippedSweepOfThePapersFiguresHasItsFindings) {
  int sweeps = 0;
  for (const auto& e : std::filesystem::directory_iterator(MILLOPT_STUDIES_DIR "/sweeps")) {
    const nlohmann::json study = nlohmann::json::parse(std::ifstream(e.path()));
    const std::string name = study.at("name");
    if (name.rfind("paper-", 0) != 0) continue;
    ++sweeps;
    EXPECT_FALSE(paper_findings(name).empty()) << e.path() << ": " << name;
  }
  EXPECT_GE(sweeps, 5);
  EXPECT_TRUE(paper_findings("quickstart-lab-mill").empty());
}

}  // namespace
}  // namespace millopt::report
