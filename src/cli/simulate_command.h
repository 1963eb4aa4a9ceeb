#pragma once
#include <CLI/CLI.hpp>

namespace millopt::cli {
// `millopt simulate SCENE.json [--out DIR] [--threads N]`
void add_simulate_command(CLI::App& app);
}  // namespace millopt::cli
