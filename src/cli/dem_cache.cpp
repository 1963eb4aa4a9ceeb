#include "cli/dem_cache.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dem/numerical_failure.h"
#include "io/atomic_file.h"
#include "io/scene_json.h"
#include "io/summary_json.h"
#include "mill/mill_run.h"

namespace millopt::cli {

SpecificImpactEnergy simulate_or_reuse(const mill::MillScene& scene, const std::string& runs_dir) {
  SpecificImpactEnergy e;
  e.scene_hash = io::scene_hash(scene);
  const std::string dir = runs_dir + "/" + e.scene_hash;
  const std::string summary = dir + "/summary.json";
  if (std::filesystem::exists(summary)) {
    try {
      std::ifstream in(summary);
      const auto j = nlohmann::json::parse(in);
      if (j.contains("specific_impact_energy") && j.at("scene") == io::scene_to_json(scene)) {
        e.mean = j.at("specific_impact_energy").get<double>();
        e.stderr_ = j.at("specific_impact_energy_stderr").get<double>();
        e.reused = true;
        return e;
      }
    } catch (const nlohmann::json::exception&) {
      // A damaged cache entry is simply simulated again.
    }
  }
  io::prepare_output_directory(dir);
  try {
    const mill::MillResult r = mill::run_mill(scene);
    io::write_file_atomically(summary, io::summary_json(scene, r).dump(2) + "\n");
    e.mean = r.specific_impact_energy.mean;
    e.stderr_ = r.specific_impact_energy.stderr_;
  } catch (const dem::NumericalFailure& f) {
    io::write_file_atomically(dir + "/failure.json", io::failure_json(scene, f.report()).dump(2) + "\n");
    throw;
  }
  return e;
}

}  // namespace millopt::cli
