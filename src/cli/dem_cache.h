#pragma once
// DEM runs keyed by the hash of their resolved scene: a run whose DIR/runs/<hash>/summary.json
// exists (and holds the same scene) is reused instead of simulated again.
#include <string>

#include "mill/mill_scene.h"

namespace millopt::cli {

struct SpecificImpactEnergy {
  double mean = 0, stderr_ = 0;  // [J/(kg s)]
  std::string scene_hash;
  bool reused = false;
};

// Runs (or reuses) the scene under `runs_dir`. Throws dem::NumericalFailure after writing the
// diagnosis to that run's summary.json.
SpecificImpactEnergy simulate_or_reuse(const mill::MillScene& scene, const std::string& runs_dir);

}  // namespace millopt::cli
