#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>

#include "arguments.hpp"
#include "commands.hpp"
#include "frictionlab/io.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/run.hpp"
#include "frictionlab/options.hpp"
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
  RunOptions settings, parameters;
  std::optional<std::string> out_path, stats_path;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << kHelp << "\n" << methods_help() << "\n" << scenarios_help();
      return 0;
    }
    if (is_option(option, "--set")) {
      parameters.push_back(split_assignment(args.value_of(option)));
    } else if (is_option(option, "--out")) {
      out_path = args.value_of(option);
    } else if (is_option(option, "--stats")) {
      stats_path = args.value_of(option);
    } else if (option == "--dq-jacobian") {
      settings.emplace_back("dq_jacobian", "true");
    } else if (const MethodParameter* own = method_parameter_option(option)) {
      settings.emplace_back(own->name, args.value_of(option));
    } else {
      // --step-s VALUE (or --step-s=VALUE) is the setting step_s; run_spec_from_options knows them all.
      std::string name = option.rfind("--", 0) == 0 ? option.substr(2, option.find('=') - 2) : "";
      std::replace(name.begin(), name.end(), '-', '_');
      if (name.empty() || !is_run_setting(name) || name == "dq_jacobian")
        throw InputError("simulate: unknown option '" + option.substr(0, option.find('=')) +
                         "'; see 'frictionlab simulate --help'");
      settings.emplace_back(name, args.value_of(option));
    }
  }
  const RunSpec spec = run_spec_from_options(settings, parameters);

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
