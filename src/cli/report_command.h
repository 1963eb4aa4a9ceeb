#pragma once
#include <CLI/CLI.hpp>

namespace millopt::cli {
// `millopt report DIR`
void add_report_command(CLI::App& app);
}  // namespace millopt::cli
