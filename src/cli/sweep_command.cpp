#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <optional>
#include <cmath>

#include "arguments.hpp"
#include "commands.hpp"
#include "frictionlab/io.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/progress.hpp"
#include "frictionlab/run.hpp"
#include "frictionlab/sweep.hpp"

namespace frictionlab::cli {
namespace {

const char* kHelp =
    "usage: frictionlab sweep [options]\n"
    "\n"
    "Accuracy and cost of every friction strategy over system x model x method x mass x oil\n"
    "stiffness x accuracy ladder, each run against a cached event-driven reference. Writes one CSV\n"
    "row per case that applies and a JSON with the environment and the combinations that do not apply.\n"
    "\n"
    "  --config FILE.toml        select subsets and pin parameters (see docs/results.md)\n"
    "  --systems LIST            actuator,oscillator\n"
    "  --scenarios LIST          the actuator's named scenarios (default all; see 'simulate --help')\n"
    "  --models LIST             second-order,first-order\n"
    "  --methods LIST            any of the methods below (default all)\n"
    "  --masses LIST             kg (default 1e-3,1e-2,0.1,1,10,100,1000,1e4)\n"
    "  --bulk-moduli LIST        Pa, inf = incompressible (default 1e8,1e9,1e10,1e11,inf)\n"
    "  --steps LIST              fixed-step ladder, s (default 1e-4,3e-5,1e-5,3e-6,1e-6,3e-7,1e-7,3e-8)\n"
    "  --rtols LIST              adaptive ladder (default 1e-3,1e-4,...,1e-10)\n"
    "  --set NAME=VALUE          pin a parameter of the contract (repeatable)\n"
    "  --repeats N               wall time is the median of N runs (default 3)\n"
    "  --jobs N                  parallel cases (default: the machine's cores)\n"
    "  --cache DIR               reference cache folder (default: none, in memory)\n"
    "  --out FILE.csv            (default results/sweep.csv); FILE.json is written beside it\n"
    "  --PARAMETER-OPTION LIST   an axis of a method's own parameter, e.g. --karnopp-band 1e-4,1e-3\n"
    "  --help                    this text\n";

// A comma list of numbers, each > 0 (inf only where allowed); a bad item is
// named as it was given.
std::vector<double> numbers(const std::string& option, const std::string& text, bool positive = false,
                            bool allow_inf = false) {
  std::vector<double> out;
  for (const auto& item : split_list(text)) {
    const double v = parse_number(option, item);
    if (positive && (!(v > 0.0) || (std::isinf(v) && !allow_inf)))
      throw InputError(option + ": " + item + " is out of range; allowed: > 0" + (allow_inf ? " (inf allowed)" : ", finite"));
    out.push_back(v);
  }
  if (out.empty()) throw InputError(option + ": at least one value is required");
  return out;
}

void check_positive(const std::string& option, const std::vector<double>& values, bool allow_inf = false) {
  for (double v : values)
    if (!(v > 0.0) || (std::isinf(v) && !allow_inf))
      throw InputError(option + ": " + number_text(v) + " is out of range; allowed: > 0" +
                       (allow_inf ? " (inf allowed)" : ", finite"));
}

}  // namespace

int sweep_command(int argc, char** argv) {
  Arguments args(argc, argv, 1);
  SweepConfig config;
  config.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out_path = "results/sweep.csv";
  std::vector<std::pair<std::string, std::string>> flags;
  std::vector<std::string> assignments;
  std::optional<std::string> config_path;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << kHelp << "\n" << methods_help();
      return 0;
    }
    if (is_option(option, "--config"))
      config_path = args.value_of(option);
    else if (is_option(option, "--set"))
      assignments.push_back(args.value_of(option));
    else if (is_option(option, "--out"))
      out_path = args.value_of(option);
    else {
      const std::string name = option.substr(0, option.find('='));
      static const char* known[] = {"--systems", "--scenarios", "--models", "--methods", "--masses", "--bulk-moduli",
                                    "--steps", "--rtols", "--repeats", "--jobs", "--cache"};
      const bool is_known = std::any_of(std::begin(known), std::end(known), [&](const char* k) { return name == k; }) ||
                            method_parameter_option(name) != nullptr;
      if (!is_known) throw InputError("sweep: unknown option '" + name + "'; see 'frictionlab sweep --help'");
      const std::string value = args.value_of(option);
      flags.emplace_back(option, value);
    }
  }
  // The config file first, then the flags, then --set, whatever their order.
  if (config_path) apply_sweep_config_file(config, *config_path);
  for (const auto& [option, value] : flags) {
    if (option == "--systems") {
      config.systems.clear();
      for (const auto& s : split_list(value)) config.systems.push_back(parse_system_kind(s));
    } else if (option == "--scenarios") {
      config.scenarios.clear();
      for (const auto& s : split_list(value)) config.scenarios.push_back(find_scenario(s).name);
      if (config.scenarios.empty()) throw InputError("--scenarios: at least one scenario is required");
    } else if (option == "--models") {
      config.models.clear();
      for (const auto& s : split_list(value)) config.models.push_back(parse_jack_model(s));
    } else if (option == "--methods") {
      config.methods = split_list(value);
    } else if (option == "--masses") {
      config.masses_kg = numbers(option, value, true);
    } else if (option == "--bulk-moduli") {
      config.bulk_moduli_Pa = numbers(option, value, true, true);
    } else if (option == "--steps") {
      config.ladders["step_s"] = numbers(option, value);
    } else if (option == "--rtols") {
      config.ladders["rtol"] = numbers(option, value);
    } else if (const MethodParameter* own = method_parameter_option(option)) {
      config.method_parameter_axes[own->name] = numbers(option, value);
    } else if (option == "--repeats") {
      config.repeats = static_cast<int>(parse_count(option, value, 1, 1000));
    } else if (option == "--jobs") {
      config.jobs = static_cast<int>(parse_count(option, value, 1, kMaxJobs));
    } else if (option == "--cache") {
      config.cache_dir = value;
    } else {
      throw InputError("sweep: unknown option '" + option + "'; see 'frictionlab sweep --help'");
    }
  }
  for (const auto& assignment : assignments) {
    auto [name, value] = split_assignment(assignment);
    // A name of either system's parameters pins it there.
    bool known = false;
    for (const auto& info : describe(config.actuator))
      if (info.name == name) known = true;
    if (known) {
      set_parameter(config.actuator, name, value);
      config.actuator_settings.emplace_back(name, value);
    } else
      set_parameter(config.oscillator, name, value);
  }
  if (config.methods.empty()) throw InputError("--methods: at least one method is required");
  if (config.systems.empty()) throw InputError("--systems: at least one system is required");
  if (config.models.empty()) throw InputError("--models: at least one model is required");
  if (config.scenarios.empty()) throw InputError("--scenarios: at least one scenario is required");
  validate(config.actuator);
  validate(config.oscillator);
  plan_sweep(config);  // every scenario's parameters with the pins, checked before any work
  check_positive("--masses", config.masses_kg);
  check_positive("--bulk-moduli", config.bulk_moduli_Pa, true);
  // Every method, rung and parameter value is checked by the registry before any work.
  for (const auto& name : config.methods) {
    const MethodInfo& m = method_info(name);
    StrategySettings s;
    for (const MethodParameter& p : m.parameters)
      for (double value : axis_of(config, p)) {
        s.method_parameters[p.name] = value;
        make_strategy(name, s);
      }
    for (double rung : ladder_of(config, m)) {
      StrategySettings r = s;
      (m.accuracy.name == "step_s" ? r.step_s : r.rtol) = rung;
      try {
        make_strategy(name, r);
      } catch (const InputError& e) {
        throw InputError(std::string(m.accuracy.name == "step_s" ? "--steps" : "--rtols") + ": " + e.what());
      }
    }
  }

  const std::string json_path = out_path.size() > 4 && out_path.substr(out_path.size() - 4) == ".csv"
                                    ? out_path.substr(0, out_path.size() - 4) + ".json"
                                    : out_path + ".json";
  if (const auto parent = std::filesystem::path(out_path).parent_path(); !parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw InputError("--out: cannot create '" + parent.string() + "': " + ec.message());
  }
  AtomicFile csv(out_path, "--out");
  AtomicFile json(json_path, "--out");
  require_distinct({&csv, &json});
  const std::size_t total = plan_sweep(config).cases.size();
  Progress progress("sweep", static_cast<long>(total));
  const SweepResult result = run_sweep(config, [&](const SweepRow& row) {
    progress.step(row.sweep_case.spec.scenario + " " + row.sweep_case.spec.method + " " + row.sweep_case.accuracy_setting);
  });
  progress.finish();
  write_sweep_csv(csv.stream(), result.rows);
  json.stream() << sweep_json(config, result).dump(2) << "\n";
  commit_all({&csv, &json});  // both or neither
  long ran = 0, not_applicable = 0, excluded = 0;
  for (const auto& r : result.rows) {
    ran += r.status == RunStatus::ok || r.status == RunStatus::unstable;
    not_applicable += r.status == RunStatus::not_applicable;
  }
  for (const auto& e : result.not_applicable) excluded += e.combinations;
  std::cerr << "sweep: " << result.rows.size() << " cases (" << ran << " run, " << not_applicable
            << " not applicable, " << result.rows.size() - ran - not_applicable << " failed; " << excluded
            << " combinations that do not apply listed in the JSON) in " << result.wall_s
            << " s; wrote " << out_path << " and " << json_path << "\n";
  return 0;
}

}  // namespace frictionlab::cli
