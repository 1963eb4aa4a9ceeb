// The journal: append-only lines, a torn last line dropped, another study's journal refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/journal.h"

namespace millopt::io {
namespace {

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string(name) + std::to_string(::getpid()))).string();
}

TEST(Journal, AppendsReopensAndDropsATornLine) {
  const std::string path = temp_path("journal-");
  std::filesystem::remove(path);
  {
    Journal j(path, "abc");
    j.append({{"index", 0}, {"value", 1.5}});
    j.append({{"index", 1}, {"value", 2.5}});
  }
  std::ofstream(path, std::ios::app) << "{\"index\": 2, \"val";  // power cut mid-write
  {
    Journal j(path, "abc");
    EXPECT_TRUE(j.dropped_torn_line());
    ASSERT_EQ(j.records().size(), 2u);
    EXPECT_EQ(j.records()[1]["value"], 2.5);
    j.append({{"index", 2}, {"value", 3.5}});
  }
  Journal j(path, "abc");
  EXPECT_FALSE(j.dropped_torn_line());
  EXPECT_EQ(j.records().size(), 3u);
  EXPECT_THROW(Journal(path, "other"), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace millopt::io
