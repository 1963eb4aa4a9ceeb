#pragma once
// The rungs of a convergence table (mill/convergence.h) in convergence.json: written by
// `millopt convergence`, read back by run.target_relative_error. One place for the key names.
#include <nlohmann/json.hpp>
#include <vector>

#include "io/json_node.h"
#include "mill/convergence.h"

namespace millopt::io {

nlohmann::json rungs_json(const std::vector<mill::Rung>& rungs);
// The rungs of `rungs` (the "rungs" array of a convergence.json); a malformed rung is an
// InputError naming it.
std::vector<mill::Rung> read_rungs(const JsonNode& rungs);

}  // namespace millopt::io
