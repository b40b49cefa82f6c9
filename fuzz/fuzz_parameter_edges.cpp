// libFuzzer target: parameter sets at and just beyond the edges of their
// ranges, through every method. Each input byte picks, for one parameter in
// the table's order, its default or a value near an edge (zero, a subnormal,
// a tiny or huge multiple, the default nudged by 1e-12, infinity, NaN, the
// negative); the remaining bytes pick the system, the model, the step and the
// tolerance. Every method then runs the result with a small work limit: each
// run must end in a result or a clean InputError / SolverError. A crash, a
// sanitizer report, any other exception, or a non-finite result reported as
// success is a finding.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "frictionlab/io.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/run.hpp"
#include "frictionlab/strategy.hpp"
#include "frictionlab/solver_error.hpp"

using namespace frictionlab;

namespace {

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  unsigned next() { return at < size ? data[at++] : 0u; }
};

double edge_value(double standard, unsigned choice) {
  const double base = standard != 0.0 ? standard : 1.0;
  switch (choice % 16) {
    case 1: return 0.0;
    case 2: return -base;
    case 3: return base * 1e-9;
    case 4: return base * 1e9;
    case 5: return std::numeric_limits<double>::denorm_min();
    case 6: return 1e-300;
    case 7: return 1e300;
    case 8: return std::numeric_limits<double>::infinity();
    case 9: return -std::numeric_limits<double>::infinity();
    case 10: return std::numeric_limits<double>::quiet_NaN();
    case 11: return standard * (1.0 + 1e-12);
    case 12: return standard * (1.0 - 1e-12);
    case 13: return -1e-300;
    default: return standard;  // most parameters stay at their default
  }
}

template <class Parameters>
void edge_parameters(RunSpec& spec, Parameters& p, Bytes& bytes) {
  static const std::vector<std::string> shapes_command = {"step", "ramp", "sine", "chirp"};
  static const std::vector<std::string> shapes_load = {"constant", "ramp", "sine"};
  for (const ParameterInfo& info : describe(p)) {
    const unsigned choice = bytes.next();
    if (choice % 16 == 0 || choice % 16 >= 14) continue;
    try {
      if (info.name == "flow_law") set_parameter(spec, info.name, choice % 2 ? "orifice" : "linear");
      else if (info.name == "command_shape") set_parameter(spec, info.name, shapes_command[choice % 4]);
      else if (info.name == "load_shape") set_parameter(spec, info.name, shapes_load[choice % 3]);
      else if (info.name.find("_file") != std::string::npos) continue;
      else {
        char* end = nullptr;
        const double standard = std::strtod(info.current.c_str(), &end);
        const bool numeric = end != info.current.c_str() && *end == '\0';
        set_parameter(p, info.name, edge_value(numeric ? standard : 1.0, choice));
      }
    } catch (const InputError&) {
    }
  }
}

void run_every_method(const RunSpec& base) {
  for (const std::string& method : strategy_names()) {
    RunSpec spec = base;
    spec.method = method;
    try {
      const auto system = make_system(spec);
      const auto strategy = make_strategy(spec.method, spec.settings);
      const RunOutcome outcome = execute(spec, *system, *strategy);
      // Success means a finite answer (a non-finite one must be a failure).
      for (double value : outcome.result.final_state)
        if (!std::isfinite(value)) std::abort();
    } catch (const InputError&) {
    } catch (const SolverError&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes bytes{data, size};
  RunSpec spec;
  const unsigned shape = bytes.next();
  spec.system = shape % 4 == 3 ? SystemKind::oscillator : SystemKind::actuator;
  spec.model = shape / 4 % 2 ? JackModel::first_order : JackModel::second_order;
  spec.settings.step_s = std::pow(10.0, -3.0 - static_cast<double>(bytes.next() % 5));  // 1e-3 .. 1e-7
  spec.settings.rtol = spec.settings.atol = std::pow(10.0, -3.0 - static_cast<double>(bytes.next() % 8));
  if (spec.system == SystemKind::actuator) edge_parameters(spec, spec.actuator, bytes);
  else edge_parameters(spec, spec.oscillator, bytes);
  // Small work, whatever the parameters ask: a short run, few steps, a coarse grid.
  spec.actuator.t_end_s = std::min(spec.actuator.t_end_s, 0.01);
  spec.oscillator.t_end_s = std::min(spec.oscillator.t_end_s, 0.01);
  spec.settings.max_work_steps = 20000;
  spec.settings.max_steps = 5000;
  spec.dt_out_s = 1e-3;
  spec.max_output_rows = 1000;
  run_every_method(spec);
  return 0;
}
