#pragma once
// Mill scene files: JSON in (validated, with file and path in every error), resolved JSON out.
#include <nlohmann/json.hpp>
#include <string>

#include "io/json_node.h"
#include "mill/mill_scene.h"

namespace millopt::io {

struct SceneOptions {
  // Accept an explicit time step beyond the stability limit (the CLI's --allow-unstable).
  bool allow_unstable = false;
};

// Reads a scene from a JSON object (the whole file, or a scene inside a study or calibration).
// Every key is checked; unknown keys, wrong types and out-of-range values are InputErrors.
// run.time_step "auto" is resolved here; an explicit step beyond the scene's stability limit is
// an InputError naming the limit and the suggested step, unless options.allow_unstable.
mill::MillScene read_scene(const JsonNode& node, const SceneOptions& options = {});
mill::MillScene load_scene_file(const std::string& file, const SceneOptions& options = {});

// Parts of a scene shared with study files, which describe a family of scenes.
dem::ElasticMaterial read_material(const JsonNode& n, const dem::ElasticMaterial& fallback);
double read_friction(const JsonNode& n, double fallback);
mill::Rocking read_rocking(const JsonNode& n);
// fins.profile and fins.top_width from a fins object, once fins.width is read.
void read_fin_profile(const JsonNode& fins_node, mill::Fins& fins);
void read_contact(const JsonNode& c, mill::MillScene& s);
void read_run(const JsonNode& r, mill::MillScene& s);  // needs s.balls.diameter for the skin bound
dem::LawPrecision read_law_precision(const JsonNode& n);  // "double" or "single"
void apply_time_step_policy(const JsonNode& scene_node, mill::MillScene& s, const SceneOptions& options);

// The fully resolved scene (defaults filled in, fill turned into a count, speed in rpm), in the
// same keys, so that it can be read back as a scene.
nlohmann::json scene_to_json(const mill::MillScene& scene);
// Quantities derived from the scene that users check: critical speed, N/Nc, filling, ball mass.
nlohmann::json scene_derived_json(const mill::MillScene& scene);

}  // namespace millopt::io

namespace millopt::io {
// FNV-1a 64 of a text, as 16 hex digits.
std::string text_hash(const std::string& text);
// A short hash of the resolved scene (of its canonical JSON), naming cached DEM runs.
std::string scene_hash(const mill::MillScene& scene);
}  // namespace millopt::io
