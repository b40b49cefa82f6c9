// Named scenarios: documented groups of the actuator's input parameters
// (docs/model.md, "Scenarios"). A scenario starts from the defaults; --set
// still overrides any of its settings.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "frictionlab/parameters.hpp"

namespace frictionlab {

struct Scenario {
  std::string name;
  std::string summary;  // one line for --help
  // Parameter assignments, by the names --set takes, applied in order.
  std::vector<std::pair<std::string, std::string>> settings;
};

// Every scenario, figure3-step (the defaults) first.
const std::vector<Scenario>& scenarios();
std::vector<std::string> scenario_names();
// Throws InputError naming the known scenarios.
const Scenario& find_scenario(const std::string& name);
// The defaults with the scenario's settings applied.
ActuatorParameters scenario_parameters(const std::string& name);
// base with the scenario's settings, then the user's own assignments again
// (NAME, VALUE as --set takes them) so that they override the scenario's.
ActuatorParameters scenario_parameters(const std::string& name, const ActuatorParameters& base,
                                       const std::vector<std::pair<std::string, std::string>>& overrides);
void apply_scenario(ActuatorParameters& p, const Scenario& scenario);

}  // namespace frictionlab
