#pragma once
#include <CLI/CLI.hpp>

namespace millopt::cli {
// `millopt calibrate CAL.json --out DIR`: the paper's scale-up steps 1-3 (Results 5).
void add_calibrate_command(CLI::App& app);
// `millopt predict --calibration FILE (--scene S | --summary S) --initial-d50 D0 --target-d50 DT`
void add_predict_command(CLI::App& app);
}  // namespace millopt::cli
