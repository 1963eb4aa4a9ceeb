// The report's two renderings: figures embedded as base64 (RFC 4648 test vectors), text escaped
// for HTML and for Markdown tables, missing figures left out of both.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "report/charts.h"
#include "report/report_document.h"

namespace millopt::report {
namespace {

std::string temp_dir_with(const std::string& file, const std::string& bytes) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("millopt-report-" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/" + file, std::ios::binary) << bytes;
  return dir;
}

TEST(ReportDocument, FiguresAreEmbeddedAsBase64) {
  for (const auto& [bytes, encoded] : std::vector<std::pair<std::string, std::string>>{
           {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="}, {"foobar", "Zm9vYmFy"}}) {
    const std::string dir = temp_dir_with("a.png", bytes);
    ReportDocument doc("t");
    doc.figure("a.png", "caption");
    EXPECT_NE(doc.html(dir).find("data:image/png;base64," + encoded + "\""), std::string::npos) << bytes;
    EXPECT_NE(doc.markdown(dir).find("![caption](a.png)"), std::string::npos);
    std::filesystem::remove_all(dir);
  }
}

TEST(ReportDocument, MissingFiguresAreLeftOut) {
  ReportDocument doc("t");
  doc.figure("nowhere.png", "caption");
  EXPECT_EQ(doc.html("/nonexistent").find("<img"), std::string::npos);
  EXPECT_EQ(doc.markdown("/nonexistent").find("nowhere.png"), std::string::npos);
  ReportDocument undrawn("t");  // Figures::draw gives "" without gnuplot: not the directory itself
  undrawn.figure("", "caption");
  EXPECT_EQ(undrawn.html(".").find("<img"), std::string::npos);
  EXPECT_EQ(undrawn.markdown(".").find("caption"), std::string::npos);
}

TEST(ReportDocument, TextIsEscaped) {
  ReportDocument doc("a < b");
  doc.table({"x | y", "z"}, {{"<td>", "1 & 2"}});
  const std::string html = doc.html("."), md = doc.markdown(".");
  EXPECT_NE(html.find("<title>a &lt; b</title>"), std::string::npos);
  EXPECT_NE(html.find("<td>&lt;td&gt;</td><td>1 &amp; 2</td>"), std::string::npos);
  EXPECT_NE(md.find("| x \\| y | z |\n|---|---|\n| <td> | 1 & 2 |"), std::string::npos);
}

TEST(Charts, ValueWithErrorShowsTwoSignificantDigitsOfTheError) {
  EXPECT_EQ(value_pm(13.5951, 0.0271), "13.595 ± 0.027");
  EXPECT_EQ(value_pm(158.66, 0.19), "158.66 ± 0.19");
  EXPECT_EQ(value_pm(11.8, 2.04), "11.8 ± 2.0");
  EXPECT_EQ(value_pm(9.75, 0.0), "9.75 (one batch: no error estimate)");
}

// Worked cases: the error rounded first (0.0996 is 0.10 at two digits, not 0.100), one digit for
// a two-batch error (uncertain by 71 %) unless it leads with a 1, the value to the error's last
// digit, and a shared power of ten for large and small numbers.
TEST(Charts, ValueWithErrorRoundsTheErrorFirstAndKeepsItsDigits) {
  EXPECT_EQ(value_pm(9.96, 0.0996), "9.96 ± 0.10");
  EXPECT_EQ(value_pm(14.1416, 0.0028, 1), "14.142 ± 0.003");
  EXPECT_EQ(value_pm(13.5951, 0.0271, 1), "13.60 ± 0.03");
  EXPECT_EQ(value_pm(9.96, 0.096, 1), "9.96 ± 0.10");
  EXPECT_EQ(value_pm(4.92, 0.18, 1), "4.9 ± 0.2");
  EXPECT_EQ(value_pm(4.92, 0.14, 1), "4.92 ± 0.14") << "a leading 1 keeps two digits";
  EXPECT_EQ(value_pm(0.42776, 0.00074, 1), "0.4278 ± 0.0007");
  EXPECT_EQ(value_pm(13647.17, 720), "13650 ± 720");
  EXPECT_EQ(value_pm(1.234e-7, 4.5e-9), "(1.234 ± 0.045)e-07");
  EXPECT_EQ(value_pm(2.5e6, 3.1e4, 1), "(2.50 ± 0.03)e+06");
  EXPECT_EQ(value_pm(-3.14159, 0.052), "-3.142 ± 0.052");
  EXPECT_EQ(error_digits(2), 1);
  EXPECT_EQ(error_digits(9), 1);
  EXPECT_EQ(error_digits(10), 2);
  EXPECT_EQ(error_digits(0), 2) << "unknown: two";
}

// A 95 % interval to the digits of its own standard deviation (a quarter of its width nearly).
TEST(Charts, IntervalBoundsKeepTheDigitsItsWidthSupports) {
  EXPECT_EQ(interval_text(3.093, 3.748, 1), "3.1-3.7");
  EXPECT_EQ(interval_text(0.4471, 0.4732, 1), "0.447-0.473");
  EXPECT_EQ(interval_text(3.093, 3.748, 2), "3.09-3.75");
  EXPECT_EQ(interval_text(3412, 4447, 2), "3410-4450");
  EXPECT_EQ(interval_text(2.0, 2.5, 1), "2.00-2.50") << "sd 0.13: a leading 1 keeps two digits";
  EXPECT_EQ(interval_text(5, 5, 1), "5-5") << "no width: as given";
}

// Bullets in both renderings, escaped in HTML.
TEST(ReportDocument, BulletsAreListsInBothRenderings) {
  ReportDocument doc("t");
  doc.bullets({"a < b", "c"});
  EXPECT_NE(doc.markdown(".").find("- a < b\n- c\n"), std::string::npos);
  EXPECT_NE(doc.html(".").find("<ul>\n<li>a &lt; b</li>\n<li>c</li>\n</ul>"), std::string::npos);
}

// Each axis of a convergence ladder is its own pair of series, so a slice is never drawn as a
// time step; references and one-sample rungs (no error to draw) are left out.
TEST(Charts, ErrorAgainstWallTimeHasOneSeriesPairPerAxis) {
  std::vector<mill::Rung> rungs(5);
  rungs[0].axis = "sampling", rungs[0].sample_revolutions = 2, rungs[0].wall_time = 10, rungs[0].energy_relative_error = 0.03;
  rungs[1].axis = "sampling", rungs[1].sample_revolutions = 1, rungs[1].wall_time = 5;
  rungs[2].axis = "time_step", rungs[2].sample_revolutions = 2, rungs[2].wall_time = 20;
  rungs[3].axis = "slice", rungs[3].sample_revolutions = 2, rungs[3].wall_time = 3, rungs[3].power_relative_error = 0.02;
  rungs[4].axis = "slice", rungs[4].sample_revolutions = 2, rungs[4].reference = true;
  const io::PlotSpec spec = error_against_wall_time(rungs);
  ASSERT_EQ(spec.series.size(), 6u);
  EXPECT_EQ(spec.series[0].title, "E_W, sampling axis");
  EXPECT_EQ(spec.series[0].x, std::vector<double>{10});
  EXPECT_EQ(spec.series[0].y, std::vector<double>{0.03});
  EXPECT_EQ(spec.series[2].title, "E_W, time-step axis");
  EXPECT_EQ(spec.series[2].x, std::vector<double>{20});
  EXPECT_EQ(spec.series[5].title, "power, slice axis");
  EXPECT_EQ(spec.series[5].x, std::vector<double>{3});
  EXPECT_EQ(spec.series[5].y, std::vector<double>{0.02});
}

}  // namespace
}  // namespace millopt::report
