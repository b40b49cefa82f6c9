#include <filesystem>
#include <iostream>
#include <optional>

#include "arguments.hpp"
#include "commands.hpp"
#include "frictionlab/io.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/progress.hpp"
#include "frictionlab/scenario_runs.hpp"

namespace frictionlab::cli {
namespace {

const char* kHelp =
    "usage: frictionlab scenarios [options]\n"
    "\n"
    "Runs every method on every named scenario (below) and writes DIR/scenarios.csv (one row per\n"
    "output time: scenario, method, t_s, command_m, load_N, x_m, v_m_per_s, mode, friction_N) and\n"
    "DIR/scenarios.json (per run: statistics, events, stick-slip transitions and lost motion at each\n"
    "command reversal), both or neither. notebooks/scenarios.ipynb draws them.\n"
    "\n"
    "  --out DIR                 output folder (default results/scenarios; created if missing)\n"
    "  --scenarios LIST          default all\n"
    "  --methods LIST            default all\n"
    "  --model second-order|first-order\n"
    "  --step-s SECONDS          fixed step of fixed-step methods (default 1e-5)\n"
    "  --rtol R, --atol A        tolerances of adaptive methods (default 1e-8, 1e-10)\n"
    "  --set NAME=VALUE          override a parameter in every scenario (repeatable);\n"
    "                            --config FILE.toml sets the base before the scenarios\n"
    "  --dt-out SECONDS          output grid (default 1e-4)\n"
    "  --help                    this text\n";

}  // namespace

int scenarios_command(int argc, char** argv) {
  Arguments args(argc, argv, 1);
  ScenarioRunsSpec spec;
  std::string out_dir = "results/scenarios";
  std::optional<std::string> config;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << kHelp << "\n" << scenarios_help() << "\n" << methods_help();
      return 0;
    }
    if (is_option(option, "--out")) {
      out_dir = args.value_of(option);
    } else if (is_option(option, "--scenarios")) {
      spec.scenarios.clear();
      for (const auto& name : split_list(args.value_of(option))) spec.scenarios.push_back(find_scenario(name).name);
    } else if (is_option(option, "--methods")) {
      spec.methods = split_list(args.value_of(option));
    } else if (is_option(option, "--model")) {
      spec.model = parse_jack_model(args.value_of(option));
    } else if (is_option(option, "--step-s")) {
      const std::string text = args.value_of(option);
      spec.settings.step_s = parse_number("--step-s", text);
      if (!(spec.settings.step_s > 0.0) || !std::isfinite(spec.settings.step_s))
        throw InputError("--step-s = " + text + " is out of range; allowed: > 0, finite");
    } else if (is_option(option, "--rtol")) {
      spec.settings.rtol = parse_number("--rtol", args.value_of(option));
    } else if (is_option(option, "--atol")) {
      spec.settings.atol = parse_number("--atol", args.value_of(option));
    } else if (is_option(option, "--set")) {
      spec.overrides.push_back(split_assignment(args.value_of(option)));
    } else if (is_option(option, "--config")) {
      config = args.value_of(option);
    } else if (is_option(option, "--dt-out")) {
      spec.dt_out_s = parse_number("--dt-out", args.value_of(option));
      if (!(spec.dt_out_s > 0.0) || !std::isfinite(spec.dt_out_s))
        throw InputError("--dt-out is out of range; allowed: > 0, finite");
    } else {
      throw InputError("scenarios: unknown option '" + option + "'; see 'frictionlab scenarios --help'");
    }
  }
  if (config) {
    RunSpec base;
    apply_config_file(base, *config);
    spec.base = base.actuator;
  }
  const std::size_t total = plan_scenario_runs(spec).size();  // every run validated before any work

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError("--out: cannot create '" + out_dir + "': " + ec.message());
  AtomicFile csv(out_dir + "/scenarios.csv", "--out");
  AtomicFile json(out_dir + "/scenarios.json", "--out");

  Progress progress("scenarios", static_cast<long>(total));
  long failed = 0;
  const auto runs = run_scenarios(spec, [&](const ScenarioRun& run) {
    progress.step(run.spec.scenario + " " + run.spec.method);
    if (!run.failure.empty()) {
      ++failed;
      std::cerr << "frictionlab: " << run.spec.scenario << " x " << run.spec.method << ": " << run.failure << "\n";
    }
  });
  progress.finish();
  write_scenarios_csv(csv.stream(), runs);
  json.stream() << scenarios_json(spec, runs).dump(2) << "\n";
  commit_all({&csv, &json});  // both or neither
  std::cout << "scenarios: " << runs.size() << " runs (" << failed << " failed) on " << spec.scenarios.size()
            << " scenarios; wrote " << out_dir << "/scenarios.csv and scenarios.json\n";
  return failed ? 1 : 0;
}

}  // namespace frictionlab::cli
