#include "frictionlab/run.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "frictionlab/io.hpp"
#include "frictionlab/parameter_table.hpp"
#include "io/summaries.hpp"

namespace frictionlab {

SystemKind parse_system_kind(const std::string& text) {
  if (text == "actuator") return SystemKind::actuator;
  if (text == "oscillator") return SystemKind::oscillator;
  throw InputError("--system: '" + text + "' is unknown; allowed: actuator, oscillator");
}

const char* system_name(SystemKind system) { return system == SystemKind::actuator ? "actuator" : "oscillator"; }

void set_parameter(RunSpec& spec, const std::string& name, const std::string& text) {
  if (spec.system == SystemKind::actuator)
    set_parameter(spec.actuator, name, text);
  else
    set_parameter(spec.oscillator, name, text);
}

void apply_config_file(RunSpec& spec, const std::string& path) {
  for (const auto& [name, value] : read_config(path)) {
    if (const double* number = std::get_if<double>(&value)) {
      if (spec.system == SystemKind::actuator)
        set_parameter(spec.actuator, name, *number);
      else
        set_parameter(spec.oscillator, name, *number);
    } else {
      set_parameter(spec, name, std::get<std::string>(value));
    }
  }
}

std::unique_ptr<FrictionSystem> make_system(const RunSpec& spec) {
  if (spec.system == SystemKind::oscillator) return std::make_unique<Oscillator>(spec.oscillator);
  return std::make_unique<Actuator>(spec.actuator, spec.model);
}

void check_output_size(const RunSpec& spec, double t_end_s) {
  if (!(spec.dt_out_s >= 0.0) || !std::isfinite(spec.dt_out_s))
    throw InputError("--dt-out: must be >= 0 (0 = every step) and finite");
  if (!(spec.max_output_rows >= 1.0))
    throw InputError("--max-output-rows is out of range; allowed: >= 1");
  if (spec.dt_out_s == 0.0) return;  // every step: bounded by the step count
  const double rows = std::floor(t_end_s / spec.dt_out_s) + 2.0;
  if (!(rows <= spec.max_output_rows)) {
    std::ostringstream s;
    s << "--dt-out = " << spec.dt_out_s << " gives " << rows << " output rows over t_end_s = " << t_end_s
      << " s; allowed: at most --max-output-rows = " << spec.max_output_rows
      << " (raise it, or choose a coarser --dt-out)";
    throw InputError(s.str());
  }
}

namespace {

// Writes each sample as a CSV row when it comes and keeps only the events.
class StreamingObserver : public Observer {
 public:
  StreamingObserver(std::vector<double> times, std::ostream* csv) : times_(std::move(times)), csv_(csv) {}
  const std::vector<double>& output_times() const override { return times_; }
  void begin(const StateLayout& layout) override {
    kept.layout = layout;
    if (csv_) write_trajectory_csv_header(*csv_, layout);
  }
  void record(const Sample& sample) override {
    if (csv_) write_trajectory_csv_row(*csv_, kept.layout, sample.t_s, sample.state, sample.velocity_m_per_s,
                                       sample.mode, sample.friction_N);
  }
  void on_event(const ModeEvent& event) override { kept.events.push_back(event); }
  TrajectoryRecorder kept;  // events and layout

 private:
  std::vector<double> times_;
  std::ostream* csv_;
};

}  // namespace

RunOutcome execute_streaming(const RunSpec& spec, const FrictionSystem& system, const Strategy& strategy,
                             std::ostream* csv) {
  check_output_size(spec, system.t_end_s());
  StreamingObserver observer(output_grid(system.t_end_s(), spec.dt_out_s), csv);
  const auto start = std::chrono::steady_clock::now();
  RunResult result = strategy.run(system, observer);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {std::move(result), std::move(observer.kept), wall_s};
}

RunOutcome execute(const RunSpec& spec, const FrictionSystem& system, const Strategy& strategy) {
  check_output_size(spec, system.t_end_s());
  TrajectoryRecorder trajectory(output_grid(system.t_end_s(), spec.dt_out_s));
  const auto start = std::chrono::steady_clock::now();
  RunResult result = strategy.run(system, trajectory);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {std::move(result), std::move(trajectory), wall_s};
}

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

nlohmann::json parameters_json(const RunSpec& spec) {
  nlohmann::json parameters = nlohmann::json::object();
  const auto infos = spec.system == SystemKind::actuator ? describe(spec.actuator) : describe(spec.oscillator);
  for (const auto& info : infos) {
    char* end = nullptr;
    const double number = std::strtod(info.current.c_str(), &end);
    if (end != info.current.c_str() && *end == '\0' && std::isfinite(number))
      parameters[info.name] = number;
    else
      parameters[info.name] = info.current;  // "derived", "inf", a flow law
  }
  return parameters;
}

nlohmann::json accuracy_json(const RunSpec& spec) {
  nlohmann::json accuracy = method_info(spec.method).family == MethodFamily::fixed_step
                                ? nlohmann::json{{"step_s", spec.settings.step_s}}
                                : nlohmann::json{{"rtol", spec.settings.rtol}, {"atol", spec.settings.atol}};
  for (const auto& [name, value] : spec.settings.method_parameters) accuracy[name] = value;
  return accuracy;
}

TrackingMetrics tracking_of(const RunSpec& spec, const std::vector<ModeEvent>& events) {
  std::vector<InputSignal::Reversal> reversals;
  if (spec.system == SystemKind::actuator) reversals = command_signal(spec.actuator).reversals(spec.actuator.t_end_s);
  return tracking_metrics(reversals, events);
}

nlohmann::json summary_json(const RunSpec& spec, const FrictionSystem& system, const RunOutcome& outcome) {
  using nlohmann::json;
  const RunResult& r = outcome.result;
  json events = json::array();
  for (const auto& e : outcome.trajectory.events)
    events.push_back({{"t_s", e.t_s}, {"from", to_string(e.from)}, {"to", to_string(e.to)}, {"cause", e.cause}});
  const SolverStats& s = r.stats;
  json summary = {
      {"system", system.name()},
      {"model", spec.system == SystemKind::actuator ? to_string(spec.model) : "second-order"},
      {"method", spec.method},
      {"step_s", spec.settings.step_s},
      {"rtol", spec.settings.rtol},
      {"atol", spec.settings.atol},
      {"method_parameters", spec.settings.method_parameters},
      {"steps", s.steps},
      {"rhs_evals", s.rhs_evals},
      {"rhs_evals_jacobian", s.rhs_evals_jacobian},
      {"jacobian_evals", s.jacobian_evals},
      {"nonlinear_iterations", s.nonlinear_iterations},
      {"root_evals", s.root_evals},
      {"error_test_failures", s.error_test_failures},
      {"restarts", s.restarts},
      {"event_count", s.events},
      {"final_x_m", r.final_state.at(system.position_index())},
      {"final_v_m_per_s", r.final_velocity_m_per_s},
      {"final_mode", to_string(r.final_mode)},
      {"t_end_s", system.t_end_s()},
      {"wall_s", outcome.wall_s},
      {"events", events},
      {"warnings", r.warnings},
      {"parameters", parameters_json(spec)},
  };
  if (!spec.scenario.empty()) summary["scenario"] = spec.scenario;
  if (spec.system == SystemKind::actuator) {
    const TrackingMetrics tracking = tracking_of(spec, outcome.trajectory.events);
    json reversals = json::array(), lost = json::array();
    for (std::size_t i = 0; i < tracking.reversals.size(); ++i) {
      reversals.push_back(tracking.reversals[i].t_s);
      lost.push_back(std::isfinite(tracking.lost_motion_s[i]) ? json(tracking.lost_motion_s[i]) : json(nullptr));
    }
    summary["tracking"] = {{"stick_slip_transitions", tracking.stick_slip_transitions},
                           {"command_reversals_s", reversals},
                           {"lost_motion_s", lost},
                           {"mean_lost_motion_s", std::isfinite(mean_lost_motion_s(tracking))
                                                      ? json(mean_lost_motion_s(tracking)) : json(nullptr)}};
  }
  return summary;
}

}  // namespace frictionlab
