#pragma once
// The one JSON mapping of a study record (study/record.h), as the journal, the MPI messages and
// the reports read it. Flat keys, as journals before the typed record had them, so that those
// read back (fields they lack take their defaults). NaN is written as null and read back as NaN.
#include <array>
#include <nlohmann/json.hpp>

#include "study/record.h"

namespace millopt::study {

// A time interval [low, high] as the records write it: JSON has no infinity, so an unbounded end
// (the interval's Kp reaching 0), like an unknown one, is null.
nlohmann::json interval_json(const std::array<double, 2>& interval);

void to_json(nlohmann::json& j, const Record& r);
void from_json(const nlohmann::json& j, Record& r);
void to_json(nlohmann::json& j, const Design& d);
void from_json(const nlohmann::json& j, Design& d);

}  // namespace millopt::study
