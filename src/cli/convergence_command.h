#pragma once
#include <CLI/CLI.hpp>

namespace millopt::cli {
// `millopt convergence SCENE.json [--out DIR] [--threads N]`: error against run time.
void add_convergence_command(CLI::App& app);
}  // namespace millopt::cli
