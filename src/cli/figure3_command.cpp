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
#include "frictionlab/options.hpp"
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
  std::string out_dir = "results";
  RunOptions settings, parameters;
  bool plot = true;
  while (!args.done()) {
    std::string option = args.next();
    if (option == "--help" || option == "-h") {
      std::cout << kHelp;
      return 0;
    }
    if (is_option(option, "--out")) {
      out_dir = args.value_of(option);
    } else if (is_option(option, "--set")) {
      parameters.push_back(split_assignment(args.value_of(option)));
    } else if (option == "--no-plot") {
      plot = false;
    } else {
      const std::string name = setting_name(option);
      if (!is_figure3_setting(name))
        throw InputError("figure3: unknown option '" + option.substr(0, option.find('=')) +
                         "'; see 'frictionlab figure3 --help'");
      settings.emplace_back(name, args.value_of(option));
    }
  }
  const Figure3Spec spec = figure3_spec_from_options(settings, parameters);  // checked before any work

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
