#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <sys/wait.h>

#include "arguments.hpp"
#include "commands.hpp"
#include "frictionlab/figure3.hpp"
#include "frictionlab/io.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/progress.hpp"
#include "frictionlab/solver_error.hpp"

namespace frictionlab::cli {
namespace {

const char* kHelp =
    "usage: frictionlab figure3 [options]\n"
    "\n"
    "Reproduces the paper's Figure 3: a step command on the second-order jack at several masses and\n"
    "on the first-order degraded jack. Writes DIR/figure3.csv (positions), DIR/figure3_traces.csv\n"
    "(speed and mode of every curve), DIR/figure3.json (per-curve summary) and DIR/figure3.png,\n"
    "all or nothing.\n"
    "\n"
    "  --out DIR                 output folder (default results; created if missing)\n"
    "  --masses LIST             comma list of jack masses in kg (default 0.1,1,10,100,1000)\n"
    "  --method NAME             method of the curves of record (default event-cvode)\n"
    "  --rtol R, --atol A        their tolerances (default 1e-10, 1e-10)\n"
    "  --overlay NAME            add the curves of a second method, e.g. borello-fixed\n"
    "  --step-s LIST             comma list of the overlay's fixed steps (default 1e-5), or of its\n"
    "                            tolerances (rtol = atol fraction) for an adaptive overlay method\n"
    "  --set NAME=VALUE          set a parameter (repeatable); --config FILE.toml applies first\n"
    "  --dt-out SECONDS          output grid (default 1e-4)\n"
    "  --no-plot                 skip the PNG (no Python needed)\n"
    "  --help                    this text\n";

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

const char* env_or(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return value && *value ? value : fallback;
}

// The plot script: $FRICTIONLAB_PLOT_SCRIPT, else the one installed beside this
// program (PREFIX/share/frictionlab), else the source tree's (a build tree's program).
std::string plot_script() {
  if (const char* given = std::getenv("FRICTIONLAB_PLOT_SCRIPT"); given && *given) return given;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = self.parent_path().parent_path() / FRICTIONLAB_PLOT_SCRIPT_INSTALLED;
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
  return FRICTIONLAB_PLOT_SCRIPT_DEFAULT;
}

}  // namespace

int figure3_command(int argc, char** argv) {
  Arguments args(argc, argv, 1);
  Figure3Spec spec;
  std::string out_dir = "results";
  std::vector<std::string> assignments;
  std::optional<std::string> config;
  std::vector<std::string> steps = {"1e-5"};
  bool plot = true;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << kHelp;
      return 0;
    }
    if (is_option(option, "--out")) out_dir = args.value_of(option);
    else if (is_option(option, "--masses")) spec.masses_kg = split_list(args.value_of(option));
    else if (is_option(option, "--method")) spec.method = args.value_of(option);
    else if (is_option(option, "--rtol")) spec.settings.rtol = parse_number("--rtol", args.value_of(option));
    else if (is_option(option, "--atol")) spec.settings.atol = parse_number("--atol", args.value_of(option));
    else if (is_option(option, "--overlay")) spec.overlay_method = args.value_of(option);
    else if (is_option(option, "--step-s")) steps = split_list(args.value_of(option));
    else if (is_option(option, "--set")) assignments.push_back(args.value_of(option));
    else if (is_option(option, "--config")) config = args.value_of(option);
    else if (is_option(option, "--dt-out")) spec.dt_out_s = parse_number("--dt-out", args.value_of(option));
    else if (option == "--no-plot") plot = false;
    else throw InputError("figure3: unknown option '" + option + "'; see 'frictionlab figure3 --help'");
  }
  RunSpec base;
  if (config) apply_config_file(base, *config);
  for (const auto& assignment : assignments) {
    auto [name, value] = split_assignment(assignment);
    set_parameter(base, name, value);
  }
  spec.parameters = base.actuator;
  validate(spec.parameters);
  check_figure3_inputs(spec.parameters);
  if (spec.masses_kg.empty()) throw InputError("--masses: at least one mass is required");
  for (const auto& mass : spec.masses_kg)
    if (!(parse_number("--masses", mass) > 0.0))
      throw InputError("--masses: '" + mass + "' is out of range; allowed: > 0 (the first-order curve is added anyway)");
  for (const auto& step : steps) {
    const double h = parse_number("--step-s", step);
    if (!(h > 0.0) || !std::isfinite(h)) throw InputError("--step-s: '" + step + "' is out of range; allowed: > 0");
    spec.overlay_steps_s.push_back(h);
  }
  if (!(spec.dt_out_s > 0.0) || !std::isfinite(spec.dt_out_s))
    throw InputError("--dt-out is out of range; allowed: > 0, finite");
  // The methods are checked before the output folder is made.
  make_strategy(spec.method, spec.settings);
  if (!spec.overlay_method.empty()) make_strategy(spec.overlay_method, spec.settings);

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError("--out: cannot create '" + out_dir + "': " + ec.message());
  AtomicFile csv(out_dir + "/figure3.csv", "--out");
  AtomicFile traces(out_dir + "/figure3_traces.csv", "--out");
  AtomicFile json(out_dir + "/figure3.json", "--out");
  std::unique_ptr<AtomicFile> png;
  if (plot) png = std::make_unique<AtomicFile>(out_dir + "/figure3.png", "--out");

  const auto start = std::chrono::steady_clock::now();
  Progress progress("figure3", static_cast<long>(figure3_curve_count(spec)));
  const auto curves = run_figure3(spec, [&](const Figure3Curve& c) { progress.step(c.column); });
  progress.finish();
  write_figure3_csv(csv.stream(), curves);
  write_figure3_traces_csv(traces.stream(), curves);
  json.stream() << figure3_json(spec, curves).dump(2) << "\n";
  csv.stream().flush();
  json.stream().flush();

  if (png) {
    const std::string python = env_or("FRICTIONLAB_PYTHON", "/usr/bin/python3");
    const std::string script = plot_script();
    const std::string command = shell_quote(python) + " " + shell_quote(script) + " --csv " +
                                shell_quote(csv.temporary_path()) + " --json " + shell_quote(json.temporary_path()) +
                                " --png " + shell_quote(png->temporary_path());
    const int status = std::system(command.c_str());
    if (status != 0)
      throw SolverError("figure3: the plot (" + script + ") failed with status " +
                        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : status) +
                        "; nothing was written (use --no-plot to skip the PNG)");
  }
  std::vector<AtomicFile*> outputs{&csv, &traces, &json};
  if (png) outputs.push_back(png.get());
  commit_all(outputs);  // all or none
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "figure3: wrote " << out_dir << "/figure3.csv, figure3_traces.csv, figure3.json"
            << (plot ? ", figure3.png" : "") << " (" << curves.size() << " curves) in " << wall << " s\n";
  return 0;
}

}  // namespace frictionlab::cli
