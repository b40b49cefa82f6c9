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
#include "frictionlab/options.hpp"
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

}  // namespace

int sweep_command(int argc, char** argv) {
  Arguments args(argc, argv, 1);
  std::string out_path = "results/sweep.csv";
  RunOptions settings, parameters;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << kHelp << "\n" << methods_help();
      return 0;
    }
    if (is_option(option, "--set")) {
      parameters.push_back(split_assignment(args.value_of(option)));
    } else if (is_option(option, "--out")) {
      out_path = args.value_of(option);
    } else {
      const std::string name = setting_name(option);
      if (!is_sweep_setting(name))
        throw InputError("sweep: unknown option '" + option.substr(0, option.find('=')) +
                         "'; see 'frictionlab sweep --help'");
      settings.emplace_back(name, args.value_of(option));
    }
  }
  const SweepConfig config = sweep_config_from_options(
      settings, parameters, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));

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
