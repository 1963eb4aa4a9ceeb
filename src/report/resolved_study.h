#pragma once
// A study as its run directory's study.resolved.json holds it, for the report: the design space
// (an optimisation's variables, or a sweep's fixed design), the objective and constraints, the
// fidelity names, the grinding target and the calibration as the run used it (the calibration
// file may have changed since). Enough for the report's decisions and models, not for a run.
#include <nlohmann/json.hpp>
#include <string>

#include "study/study.h"

namespace millopt::report {

study::Study study_of_resolved(const nlohmann::json& resolved);

// The study sweeps the friction (so none is assumed).
bool friction_swept(const nlohmann::json& resolved);

// The calibration file a run used, found from here: its resolved path is relative to the folder
// the run was started in, which a report need not share. Tried as it is, then from each folder
// above the working directory and above the run directory `dir`; the first that exists, made
// absolute, or "" where none does.
std::string find_calibration_file(const std::string& file, const std::string& dir);

// The study's name as given (input.name); the folder's name when the study has none.
std::string study_name(const nlohmann::json& resolved, const std::string& dir);

}  // namespace millopt::report
