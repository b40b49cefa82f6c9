// libFuzzer target: arbitrary text as a run's options (lines "--name=value"),
// parameter assignments (lines "name=value") and a TOML config (the whole
// input), then, when they are valid, a short run of the chosen method with a
// small work limit. Every input must end in a result or a clean InputError /
// SolverError: a crash, a sanitizer report or any other exception is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "frictionlab/io.hpp"
#include "frictionlab/options.hpp"
#include "frictionlab/solver_error.hpp"

using namespace frictionlab;

namespace {

// The config file every input is written to, removed when the fuzzer exits.
struct ConfigFile {
  std::string path = "/tmp/frictionlab-fuzz-" + std::to_string(::getpid()) + ".toml";
  ~ConfigFile() { std::remove(path.c_str()); }
};

void try_config(const std::string& text) {
  static const ConfigFile file;
  const std::string& path = file.path;
  std::ofstream(path, std::ios::trunc) << text;
  try {
    RunSpec spec;
    apply_config_file(spec, path);
  } catch (const InputError&) {
  }
}

void try_run(const std::string& text) {
  RunOptions settings, parameters;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const bool setting = line.rfind("--", 0) == 0;
    std::string name = line.substr(setting ? 2 : 0, eq - (setting ? 2 : 0));
    for (char& c : name)
      if (c == '-') c = '_';
    (setting ? settings : parameters).emplace_back(name, line.substr(eq + 1));
  }
  // Small work, whatever the input asks: a short run, few steps, a coarse grid.
  parameters.emplace_back("t_end_s", "0.01");
  settings.emplace_back("max_work_steps", "20000");
  settings.emplace_back("max_steps", "5000");
  settings.emplace_back("max_output_rows", "1000");
  try {
    const RunSpec spec = run_spec_from_options(settings, parameters);
    const auto system = make_system(spec);
    const auto strategy = make_strategy(spec.method, spec.settings);
    execute(spec, *system, *strategy);
  } catch (const InputError&) {
  } catch (const SolverError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try_config(text);
  try_run(text);
  return 0;
}
