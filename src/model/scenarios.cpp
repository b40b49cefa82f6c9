#include "frictionlab/scenarios.hpp"

#include "frictionlab/parameter_table.hpp"

namespace frictionlab {

// The numbers come from the model's own scales (docs/model.md, "Scenarios"):
// the loop stiffness K = Ka Ksv A Ps / xs_max = 2.1e6 N/m gives a holding band
// FSJ/K = 0.48 mm, the no-load speed is GQ xs_max / A = 0.6 m/s, and with
// incompressible oil the slip is overdamped (Ceq / 2 sqrt(K M) = 12 at 1 kg),
// so a slowly pulled jack sticks again only through the oil's compliance.
const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = {
      {"figure3-step", "the paper's Figure 3: a 0.2 m step at 5 ms, 0.6 s (the defaults)", {}},
      {"sine-tracking",
       "5 mm at 2 Hz from t = 0 for 1 s: the jack sticks at every reversal and breaks away about 50 ms later",
       {{"command_shape", "sine"},
        {"command_time_s", "0"},
        {"command_offset_m", "0"},
        {"command_amplitude_m", "0.005"},
        {"command_frequency_Hz", "2"},
        {"t_end_s", "1"}}},
      {"low-speed-ramp",
       "a 2 mm/s ramp (1/300 of the no-load speed) to 1.5 mm with 1e9 Pa oil: stick-slip every 56 ms, then held",
       {{"command_shape", "ramp"},
        {"command_time_s", "0.005"},
        {"command_rate_m_per_s", "0.002"},
        {"command_step_m", "0.0015"},
        {"bulk_modulus_Pa", "1e9"},
        {"t_end_s", "1"}}},
      {"hold-under-load",
       "holding x = 0 while the load rises at 2 kN/s from 50 ms to 2 FSJ, 1e9 Pa oil: friction alone holds to "
       "0.55 s, then the jack creeps back in stick-slip steps until the load stops rising",
       {{"command_shape", "step"},
        {"command_step_m", "0"},
        {"load_shape", "ramp"},
        {"load_time_s", "0.05"},
        {"load_rate_N_per_s", "2000"},
        {"load_amplitude_N", "2000"},
        {"bulk_modulus_Pa", "1e9"},
        {"t_end_s", "1.5"}}},
      {"chirp",
       "1 mm from 0.5 Hz to 20 Hz over 2 s, the bench's frequency response: friction eats most of the amplitude",
       {{"command_shape", "chirp"},
        {"command_time_s", "0"},
        {"command_offset_m", "0"},
        {"command_amplitude_m", "0.001"},
        {"command_frequency_Hz", "0.5"},
        {"command_frequency_end_Hz", "20"},
        {"t_end_s", "2"}}},
  };
  return all;
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  for (const Scenario& s : scenarios()) names.push_back(s.name);
  return names;
}

const Scenario& find_scenario(const std::string& name) {
  std::string known;
  for (const Scenario& s : scenarios()) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InputError("--scenario: '" + name + "' is unknown; allowed: " + known);
}

void apply_scenario(ActuatorParameters& p, const Scenario& scenario) {
  for (const auto& [name, value] : scenario.settings) set_parameter(p, name, value);
}

ActuatorParameters scenario_parameters(const std::string& name) { return scenario_parameters(name, {}, {}); }

ActuatorParameters scenario_parameters(const std::string& name, const ActuatorParameters& base,
                                       const std::vector<std::pair<std::string, std::string>>& overrides) {
  ActuatorParameters p = base;
  apply_scenario(p, find_scenario(name));
  for (const auto& [parameter, value] : overrides) set_parameter(p, parameter, value);
  return p;
}

}  // namespace frictionlab
