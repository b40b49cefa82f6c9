// The parameters of a run's system by name, as JSON (numbers as numbers, at
// the 10 digits describe() shows): what the summaries print. Private to the
// library (a user of the public headers does not inherit nlohmann_json).
#pragma once

#include <nlohmann/json.hpp>

#include "frictionlab/run.hpp"

namespace frictionlab {

nlohmann::json parameters_json(const RunSpec& spec);

}  // namespace frictionlab
