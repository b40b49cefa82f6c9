#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <optional>
#include <cmath>
#include <cstdio>

#include "arguments.hpp"
#include "commands.hpp"
#include "frictionlab/io.hpp"
#include "frictionlab/options.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/progress.hpp"
#include "frictionlab/run.hpp"
#include "frictionlab/sweep.hpp"
#include "io/summaries.hpp"

namespace frictionlab::cli {
namespace {

void run_sweep_command(SweepConfig config, const std::string& out_path, bool resume) {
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
  // The journal of finished rows: kept when the sweep is interrupted, removed
  // once the outputs are written.
  config.journal_path = out_path + ".partial";
  config.resume = resume;
  const bool journal_found = std::filesystem::exists(config.journal_path);
  if (resume && !journal_found)
    std::cerr << "sweep: --resume: no journal '" << config.journal_path << "' to resume; running every case\n";
  if (!resume && journal_found)
    std::cerr << "sweep: the journal '" << config.journal_path
              << "' of an interrupted sweep is replaced (the same command with --resume would have continued it)\n";
  const std::size_t total = plan_sweep(config).cases.size();
  Progress progress("sweep", static_cast<long>(total));
  const SweepResult result = run_sweep(config, [&](const SweepRow& row) {
    progress.step(row.sweep_case.spec.scenario + " " + row.sweep_case.spec.method + " " + row.sweep_case.accuracy_setting);
  });
  progress.finish();
  write_sweep_csv(csv.stream(), result.rows);
  json.stream() << sweep_json(config, result).dump(2) << "\n";
  commit_all({&csv, &json});  // both or neither
  std::remove(config.journal_path.c_str());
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
}

}  // namespace

void add_sweep_command(CLI::App& root, int& status) {
  auto command = std::make_shared<Command>(
      root, "sweep",
      "Accuracy and cost of every friction strategy over system x scenario x model x method x mass x oil "
      "stiffness x accuracy ladder, each run against a cached event-driven reference. Writes one CSV row per case "
      "that applies and a JSON with the environment and the combinations that do not apply.");
  Command& c = *command;
  c.setting("config", "FILE.toml", "select subsets and pin parameters (see docs/results.md)");
  c.setting("systems", "LIST", "actuator,oscillator", "actuator,oscillator");
  c.setting("scenarios", "LIST", "the actuator's named scenarios (see 'simulate --help')", "all");
  c.setting("models", "LIST", "second-order,first-order", "second-order,first-order");
  c.setting("methods", "LIST", "any of the methods below", "all");
  c.setting("masses", "LIST", "kg", "1e-3,1e-2,0.1,1,10,100,1000,1e4");
  c.setting("bulk_moduli", "LIST", "Pa, inf = incompressible", "1e8,1e9,1e10,1e11,inf");
  c.setting("steps", "LIST", "fixed-step ladder, s", "1e-4,3e-5,1e-5,3e-6,1e-6,3e-7,1e-7,3e-8");
  c.setting("rtols", "LIST", "adaptive ladder", "1e-3,1e-4,...,1e-10");
  c.setting("repeats", "N", "wall time is the median of up to N runs", "3");
  c.setting("repeat_budget_s", "SECONDS", "a case stops repeating once its runs took this long", "0.05");
  c.setting("jobs", "N", "parallel cases", "the machine's cores");
  c.setting("cache", "DIR", "reference cache folder (default: none, in memory)");
  c.setting("max_work_steps", "N", "refuse a fixed-step rung needing more steps on any case", "1e9");
  c.parameter_assignments("pin a parameter of either system (repeatable)");
  auto out_path = std::make_shared<std::string>("results/sweep.csv");
  c.text("--out", *out_path, "FILE.csv", "FILE.json is written beside it")->default_str("results/sweep.csv");
  auto resume = std::make_shared<bool>(false);
  c.flag("--resume", *resume,
         "finish an interrupted sweep: the rows FILE.csv.partial holds (written as cases finish) are not run again");
  c.method_parameters();  // each an axis: a comma list of values
  c.app().footer("\n" + methods_help());
  c.app().callback([command, out_path, resume, &status] {
    command->check_unknown();
    const SweepConfig config = sweep_config_from_options(
        command->settings(), command->parameters(), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    run_sweep_command(config, *out_path, *resume);
    status = 0;
  });
}

}  // namespace frictionlab::cli
