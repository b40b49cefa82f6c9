// One run described by named options, as the command line's `simulate` and the
// Python module's `simulate()` both take them: one parser, so both accept the
// same names, apply the same defaults and give the same errors.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "frictionlab/run.hpp"

namespace frictionlab {

// (name, value as text), in the order given.
using RunOptions = std::vector<std::pair<std::string, std::string>>;

// settings: system, model, method, step_s, rtol, atol, max_events,
// event_window_s, max_steps, dq_jacobian ("true"/"false"), dt_out, scenario,
// config (a TOML file of parameters), or a method's own parameter by its name
// (e.g. karnopp_band_m_per_s). parameters: the system's parameters by the
// names --set takes. The scenario applies first, then the config file, then
// the parameters; every value is checked (InputError naming the field and the
// allowed range, as the command line names it).
RunSpec run_spec_from_options(const RunOptions& settings, const RunOptions& parameters);

// Whether name is one of the settings above (a method's own parameter included).
bool is_run_setting(const std::string& name);

}  // namespace frictionlab
