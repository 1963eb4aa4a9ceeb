#pragma once
// summary.json of one mill run: the measured quantities with their standard errors, the run's
// cost, the resolved scene and the provenance (version, compiler, flags, threads, seed).
#include <nlohmann/json.hpp>

#include "dem/numerical_failure.h"
#include "mill/mill_run.h"
#include "mill/mill_scene.h"
#include "mill/stability.h"

namespace millopt::io {

nlohmann::json provenance_json(int threads, std::uint32_t seed);
nlohmann::json stability_json(const mill::MillScene& scene, const mill::StabilityReport& report);
// Collisions per second by contact kind over `seconds` sampled.
nlohmann::json collision_rate_json(const mill::ImpactTotals& totals, double seconds);
nlohmann::json summary_json(const mill::MillScene& scene, const mill::MillResult& result);
nlohmann::json failure_json(const mill::MillScene& scene, const dem::FailureReport& failure);

}  // namespace millopt::io
