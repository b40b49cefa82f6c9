#include "frictionlab/run_options.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "frictionlab/parameter_table.hpp"
#include "frictionlab/scenarios.hpp"

namespace frictionlab {
namespace {

// The option as the command line spells it, for messages: step_s -> --step-s.
std::string option_name(std::string name) {
  std::replace(name.begin(), name.end(), '_', '-');
  return "--" + name;
}

const MethodParameter* method_parameter_named(const std::string& name) {
  for (const MethodInfo& m : methods())
    for (const MethodParameter& p : m.parameters)
      if (p.name == name) return &p;
  return nullptr;
}

bool parse_flag(const std::string& field, const std::string& text) {
  if (text == "true" || text == "1" || text.empty()) return true;
  if (text == "false" || text == "0") return false;
  throw InputError(field + ": '" + text + "' is not a flag; allowed: true, false");
}

}  // namespace

bool is_run_setting(const std::string& name) {
  static const std::vector<std::string> names = {"system",    "model",       "method",     "step_s",   "rtol",
                                                 "atol",      "max_events",  "event_window_s", "max_steps",
                                                 "dq_jacobian", "dt_out",    "scenario",   "config"};
  return std::find(names.begin(), names.end(), name) != names.end() || method_parameter_named(name) != nullptr;
}

RunSpec run_spec_from_options(const RunOptions& settings, const RunOptions& parameters) {
  RunSpec spec;
  std::optional<std::string> config;
  for (const auto& [name, value] : settings) {
    const std::string field = option_name(name);
    if (name == "system") {
      spec.system = parse_system_kind(value);
    } else if (name == "model") {
      spec.model = parse_jack_model(value);
    } else if (name == "method") {
      spec.method = value;
    } else if (name == "step_s") {
      spec.settings.step_s = parse_number(field, value);
      if (!(spec.settings.step_s > 0.0) || !std::isfinite(spec.settings.step_s))
        throw InputError(field + " = " + value + " is out of range; allowed: > 0, finite");
    } else if (name == "rtol") {
      spec.settings.rtol = parse_number(field, value);
    } else if (name == "atol") {
      spec.settings.atol = parse_number(field, value);
    } else if (name == "max_events") {
      spec.settings.max_events = parse_count(field, value, 1, 1000000000);
    } else if (name == "event_window_s") {
      spec.settings.event_window_s = parse_number(field, value);
    } else if (name == "max_steps") {
      spec.settings.max_steps = parse_count(field, value, 1, 1000000000);
    } else if (name == "dq_jacobian") {
      spec.settings.analytic_jacobian = !parse_flag(field, value);
    } else if (name == "dt_out") {
      spec.dt_out_s = parse_number(field, value);
      if (!(spec.dt_out_s >= 0.0) || !std::isfinite(spec.dt_out_s))
        throw InputError(field + " is out of range; allowed: >= 0 (0 = every step), finite");
    } else if (name == "scenario") {
      spec.scenario = find_scenario(value).name;
    } else if (name == "config") {
      config = value;
    } else if (const MethodParameter* own = method_parameter_named(name)) {
      spec.settings.method_parameters[own->name] = parse_number(own->option, value);
    } else {
      throw InputError("simulate: unknown option '" + field + "'; see 'frictionlab simulate --help'");
    }
  }
  if (!spec.scenario.empty()) {
    if (spec.system != SystemKind::actuator)
      throw InputError("--scenario " + spec.scenario + ": scenarios set the actuator's inputs; --system is oscillator");
    apply_scenario(spec.actuator, find_scenario(spec.scenario));
  }
  if (config) apply_config_file(spec, *config);
  for (const auto& [name, value] : parameters) set_parameter(spec, name, value);
  return spec;
}

}  // namespace frictionlab
