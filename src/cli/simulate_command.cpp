#include <iostream>
#include <memory>
#include <optional>

#include "arguments.hpp"
#include "commands.hpp"
#include "frictionlab/io.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/run.hpp"
#include "frictionlab/scenarios.hpp"

namespace frictionlab::cli {
namespace {

const char* kHelp =
    "usage: frictionlab simulate [options]\n"
    "\n"
    "Runs one simulation on the built-in defaults (docs/model.md), changed by --config and --set.\n"
    "\n"
    "  --system actuator|oscillator   the system (default actuator)\n"
    "  --model second-order|first-order\n"
    "                                 actuator jack model (default second-order)\n"
    "  --method NAME                  friction strategy (default borello-fixed); see below\n"
    "  --step-s SECONDS               fixed step of fixed-step methods (default 1e-5)\n"
    "  --rtol R                       relative tolerance of adaptive methods (default 1e-8)\n"
    "  --atol A                       absolute tolerance of adaptive methods, as a fraction of each\n"
    "                                 state's typical size (default 1e-10)\n"
    "  --max-events N, --event-window-s W\n"
    "                                 stop as chattering/Zeno after more than N mode changes within\n"
    "                                 W s of simulated time (default 1000 in 1e-3 s)\n"
    "  --dq-jacobian                  event-ida: difference-quotient Jacobian instead of the analytic one\n"
    "  --max-steps N                  adaptive methods: internal steps allowed between two outputs\n"
    "                                 or events (default 200000)\n"
    "  --scenario NAME                actuator inputs from a named scenario (below), applied first\n"
    "  --set NAME=VALUE               set a parameter (repeatable; 'frictionlab parameters' lists them)\n"
    "  --config FILE                  TOML file of NAME = VALUE lines, applied before --set\n"
    "  --out FILE.csv                 trajectory on the output grid\n"
    "  --stats FILE.json              run summary (printed to stdout when not given)\n"
    "  --dt-out SECONDS               output grid spacing (default 1e-4; 0 = every step);\n"
    "                                 the grid always includes t_end_s\n"
    "  --help                         this text\n"
    "  and each method's own parameters (below)\n";

}  // namespace

int simulate_command(int argc, char** argv) {
  Arguments args(argc, argv, 1);
  RunSpec spec;
  std::vector<std::string> assignments;
  std::optional<std::string> config, out_path, stats_path;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << kHelp << "\n" << methods_help() << "\n" << scenarios_help();
      return 0;
    }
    if (is_option(option, "--system")) {
      spec.system = parse_system_kind(args.value_of(option));
    } else if (is_option(option, "--model")) {
      spec.model = parse_jack_model(args.value_of(option));
    } else if (is_option(option, "--method")) {
      spec.method = args.value_of(option);
    } else if (is_option(option, "--step-s")) {
      const std::string text = args.value_of(option);
      spec.settings.step_s = parse_number("--step-s", text);
      if (!(spec.settings.step_s > 0.0) || !std::isfinite(spec.settings.step_s))
        throw InputError("--step-s = " + text + " is out of range; allowed: > 0, finite");
    } else if (const MethodParameter* own = method_parameter_option(option)) {
      spec.settings.method_parameters[own->name] = parse_number(own->option, args.value_of(option));
    } else if (is_option(option, "--rtol")) {
      spec.settings.rtol = parse_number("--rtol", args.value_of(option));
    } else if (is_option(option, "--atol")) {
      spec.settings.atol = parse_number("--atol", args.value_of(option));
    } else if (is_option(option, "--max-events")) {
      spec.settings.max_events = parse_count("--max-events", args.value_of(option), 1, 1000000000);
    } else if (is_option(option, "--event-window-s")) {
      spec.settings.event_window_s = parse_number("--event-window-s", args.value_of(option));
    } else if (is_option(option, "--max-steps")) {
      spec.settings.max_steps = parse_count("--max-steps", args.value_of(option), 1, 1000000000);
    } else if (option == "--dq-jacobian") {
      spec.settings.analytic_jacobian = false;
    } else if (is_option(option, "--dt-out")) {
      spec.dt_out_s = parse_number("--dt-out", args.value_of(option));
      if (!(spec.dt_out_s >= 0.0) || !std::isfinite(spec.dt_out_s))
        throw InputError("--dt-out is out of range; allowed: >= 0 (0 = every step), finite");
    } else if (is_option(option, "--set")) {
      assignments.push_back(args.value_of(option));
    } else if (is_option(option, "--scenario")) {
      spec.scenario = find_scenario(args.value_of(option)).name;
    } else if (is_option(option, "--config")) {
      config = args.value_of(option);
    } else if (is_option(option, "--out")) {
      out_path = args.value_of(option);
    } else if (is_option(option, "--stats")) {
      stats_path = args.value_of(option);
    } else {
      throw InputError("simulate: unknown option '" + option + "'; see 'frictionlab simulate --help'");
    }
  }
  if (!spec.scenario.empty()) {
    if (spec.system != SystemKind::actuator)
      throw InputError("--scenario " + spec.scenario + ": scenarios set the actuator's inputs; --system is " +
                       (spec.system == SystemKind::oscillator ? "oscillator" : "other"));
    apply_scenario(spec.actuator, find_scenario(spec.scenario));
  }
  if (config) apply_config_file(spec, *config);
  for (const auto& assignment : assignments) {
    auto [name, value] = split_assignment(assignment);
    set_parameter(spec, name, value);
  }

  const auto system = make_system(spec);
  const auto strategy = make_strategy(spec.method, spec.settings);
  // Opened before the run, so an unwritable path fails before any work.
  std::unique_ptr<AtomicFile> csv, json;
  if (out_path) csv = std::make_unique<AtomicFile>(*out_path, "--out");
  if (stats_path) json = std::make_unique<AtomicFile>(*stats_path, "--stats");
  if (csv && json) require_distinct({csv.get(), json.get()});

  const RunOutcome outcome = execute(spec, *system, *strategy);
  for (const auto& warning : outcome.result.warnings) std::cerr << "frictionlab: warning: " << warning << "\n";

  const auto summary = summary_json(spec, *system, outcome);
  std::vector<AtomicFile*> outputs;
  if (csv) {
    write_trajectory_csv(csv->stream(), outcome.trajectory);
    outputs.push_back(csv.get());
  }
  if (json) {
    json->stream() << summary.dump(2) << "\n";
    outputs.push_back(json.get());
  }
  commit_all(outputs);  // both or neither
  if (!json) std::cout << summary.dump(2) << "\n";
  return 0;
}

int parameters_command(int argc, char** argv) {
  Arguments args(argc, argv, 1);
  SystemKind system = SystemKind::actuator;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << "usage: frictionlab parameters [--system actuator|oscillator]\n"
                   "Lists every parameter name with its default and allowed range.\n";
      return 0;
    }
    if (is_option(option, "--system"))
      system = parse_system_kind(args.value_of(option));
    else
      throw InputError("parameters: unknown option '" + option + "'");
  }
  const auto infos = system == SystemKind::actuator ? describe(ActuatorParameters{}) : describe(OscillatorParameters{});
  for (const auto& info : infos) std::cout << info.name << " = " << info.current << "    # " << info.allowed << "\n";
  return 0;
}

}  // namespace frictionlab::cli
