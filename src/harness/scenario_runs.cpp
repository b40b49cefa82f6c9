#include "frictionlab/scenario_runs.hpp"

#include "frictionlab/solver_error.hpp"
#include "frictionlab/sweep.hpp"  // environment_json
#include "io/summaries.hpp"

namespace frictionlab {

std::vector<RunSpec> plan_scenario_runs(const ScenarioRunsSpec& spec) {
  if (spec.scenarios.empty()) throw InputError("--scenarios: at least one scenario is required");
  if (spec.methods.empty()) throw InputError("--methods: at least one method is required");
  std::vector<RunSpec> plan;
  for (const std::string& scenario : spec.scenarios)
    for (const std::string& method : spec.methods) {
      RunSpec run;
      run.model = spec.model;
      run.actuator = scenario_parameters(scenario, spec.base, spec.overrides);
      run.scenario = scenario;
      run.method = method;
      run.settings = spec.settings;
      run.dt_out_s = spec.dt_out_s;
      make_system(run);  // validates the scenario's parameters with the overrides
      make_strategy(method, run.settings);
      plan.push_back(std::move(run));
    }
  return plan;
}

std::vector<ScenarioRun> run_scenarios(const ScenarioRunsSpec& spec,
                                       const std::function<void(const ScenarioRun&)>& on_run) {
  std::vector<ScenarioRun> runs;
  for (RunSpec& planned : plan_scenario_runs(spec)) {
    ScenarioRun run;
    run.spec = std::move(planned);
    const auto system = make_system(run.spec);
    const auto strategy = make_strategy(run.spec.method, run.spec.settings);
    try {
      run.outcome = execute(run.spec, *system, *strategy);
      run.tracking = tracking_of(run.spec, run.outcome.trajectory.events);
    } catch (const SolverError& e) {
      run.failure = e.what();
    }
    runs.push_back(std::move(run));
    if (on_run) on_run(runs.back());
  }
  return runs;
}

void write_scenarios_csv(std::ostream& out, const std::vector<ScenarioRun>& runs) {
  out.precision(12);
  out << "scenario,method,t_s,command_m,load_N,x_m,v_m_per_s,mode,friction_N\n";
  for (const ScenarioRun& run : runs) {
    if (!run.failure.empty()) continue;
    const ActuatorParameters& p = run.spec.actuator;
    const InputSignal command = command_signal(p), load = load_signal(p);
    const auto& trajectory = run.outcome.trajectory;
    for (const auto& row : trajectory.rows) {
      const double x = row.state[trajectory.layout.position_index];
      out << run.spec.scenario << ',' << run.spec.method << ',' << row.t_s << ',' << command.value_at(row.t_s) << ','
          << load.value_at(row.t_s) + p.load_stiffness_N_per_m * x << ',' << x << ',' << row.velocity_m_per_s << ','
          << to_string(row.mode) << ',' << row.friction_N << '\n';
    }
  }
}

nlohmann::json scenarios_json(const ScenarioRunsSpec& spec, const std::vector<ScenarioRun>& runs) {
  using nlohmann::json;
  json scenarios = json::array();
  for (const std::string& name : spec.scenarios) {
    json settings = json::object();
    const Scenario& s = find_scenario(name);
    for (const auto& [key, value] : s.settings) settings[key] = value;
    scenarios.push_back({{"name", name}, {"summary", s.summary}, {"settings", settings}});
  }
  json overrides = json::object();
  for (const auto& [key, value] : spec.overrides) overrides[key] = value;
  json list = json::array();
  for (const ScenarioRun& run : runs) {
    json entry = {{"scenario", run.spec.scenario}, {"method", run.spec.method},
                  {"status", run.failure.empty() ? "ok" : "solver_failure"}};
    if (!run.failure.empty()) {
      entry["failure"] = run.failure;
    } else {
      const auto system = make_system(run.spec);
      entry["summary"] = summary_json(run.spec, *system, run.outcome);
    }
    list.push_back(entry);
  }
  return {{"environment", environment_json()}, {"model", to_string(spec.model)}, {"scenarios", scenarios},
          {"overrides", overrides}, {"dt_out_s", spec.dt_out_s}, {"runs", list}};
}

}  // namespace frictionlab
