#pragma once
#include <CLI/CLI.hpp>

namespace millopt::cli {
// `millopt sweep STUDY.json --out DIR [--resume] [--threads N]`
void add_sweep_command(CLI::App& app);
}  // namespace millopt::cli
