#pragma once
// Calibration files (the paper's scale-up steps 1-3 as input) and calibration.json (the fitted
// Kp(E_W) relation that sweeps, the optimizer and `predict` read).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "grinding/kinetics.h"
#include "grinding/kp_relation.h"
#include "io/json_node.h"
#include "mill/mill_scene.h"

namespace millopt::io {

struct CalibrationExperiment {
  std::string name;
  mill::MillScene scene;
  std::string scene_source;  // the scene file, or "<inline>"
  grinding::GrindingCurve curve;  // empty when the experiment states Kp directly
  std::optional<grinding::KpFit> stated_kp;  // "kp": {"value", "stderr", "unit"}, converted to s^-0.5
  std::string path;          // JSON path of the experiment, for messages
};

struct CalibrationInput {
  std::string file;
  grinding::KpForm form = grinding::KpForm::proportional;
  double limit_ratio = grinding::paper_limit_ratio;
  bool fit_limit = false;
  bool illustrative = false;  // true: the curves are not measurements, and every report says so
  std::string source;         // citation or description of the data
  std::vector<CalibrationExperiment> experiments;
};

// Reads and checks the whole file (scenes included: inline or a path relative to the file).
// Grinding curves are checked point by point; each defect is an InputError with its path.
CalibrationInput load_calibration_input(const std::string& file);
CalibrationInput read_calibration_input(const JsonNode& root);  // scene paths relative to root.file()

// A fitted calibration, as written to and read from calibration.json.
struct Calibration {
  grinding::KpRelation relation;
  double limit_ratio = grinding::paper_limit_ratio;
  bool illustrative = false;
  std::string source;
  nlohmann::json document;  // the whole file as read or written
};
Calibration load_calibration(const std::string& file);
Calibration read_calibration(const JsonNode& root);

nlohmann::json kp_relation_json(const grinding::KpRelation& r);

}  // namespace millopt::io
