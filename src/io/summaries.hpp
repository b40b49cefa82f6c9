// The JSON the program writes (run summaries, Figure 3, sweep, scenarios),
// private to the program and the Python module: the public headers do not
// make a library user depend on nlohmann_json.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/figure3.hpp"
#include "frictionlab/run.hpp"
#include "frictionlab/scenario_runs.hpp"
#include "frictionlab/sweep.hpp"
#include "parameters_json.hpp"

namespace frictionlab {

// The settings that set the method's accuracy ({"step_s"} or {"rtol", "atol"})
// and its own parameters.
nlohmann::json accuracy_json(const RunSpec& spec);
// A run's summary: statistics, events, warnings, parameters, tracking.
nlohmann::json summary_json(const RunSpec& spec, const FrictionSystem& system, const RunOutcome& outcome);
nlohmann::json figure3_json(const Figure3Spec& spec, const std::vector<Figure3Curve>& curves);
nlohmann::json sweep_json(const SweepConfig& config, const SweepResult& result);
// Versions, CPU and build type of this build, for the record.
nlohmann::json environment_json();
// Per run: its status, summary and the scenario's settings.
nlohmann::json scenarios_json(const ScenarioRunsSpec& spec, const std::vector<ScenarioRun>& runs);

}  // namespace frictionlab
