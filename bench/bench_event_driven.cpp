// Cost of the event-driven references and of the whole Figure 3 run.
#include <benchmark/benchmark.h>

#include "counters.hpp"
#include "frictionlab/actuator.hpp"
#include "frictionlab/figure3.hpp"
#include "frictionlab/strategy.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace frictionlab;

namespace {

StrategySettings tolerance(double rtol) {
  StrategySettings s;
  s.rtol = rtol;
  s.atol = rtol;
  return s;
}

// One actuator run per iteration; arguments: mass in grams, -log10(rtol), solver (0 CVODE, 1 IDA).
void BM_EventDrivenActuator(benchmark::State& state) {
  ActuatorParameters p;
  p.jack_mass_kg = static_cast<double>(state.range(0)) / 1000.0;
  const Actuator actuator(p, JackModel::second_order);
  const auto strategy =
      make_strategy(state.range(2) == 0 ? "event-cvode" : "event-ida", tolerance(std::pow(10.0, -state.range(1))));
  SolverStats stats;
  for (auto _ : state) {
    TrajectoryRecorder observer(output_grid(p.t_end_s, 1e-3));
    stats = strategy->run(actuator, observer).stats;
    benchmark::DoNotOptimize(observer.rows.data());
  }
  report_counters(state, stats);
  // Per simulated second: the run covers t_end_s.
  state.counters["s_per_simulated_s"] = benchmark::Counter(
      p.t_end_s, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(strategy->name());
}
BENCHMARK(BM_EventDrivenActuator)
    ->ArgsProduct({{100, 1000, 1000000}, {8, 10}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// The six curves at rtol = atol = 10^-range(0) (10: the default); max_diff_m is
// their largest difference from the same curves at 1e-13, the issue's "tight
// reference", so the time and the accuracy bought with it are read together.
void BM_Figure3WholeRun(benchmark::State& state) {
  Figure3Spec spec;
  spec.settings.rtol = spec.settings.atol = std::pow(10.0, -static_cast<double>(state.range(0)));
  std::vector<Figure3Curve> curves;
  for (auto _ : state) {
    curves = run_figure3(spec, nullptr);
    benchmark::DoNotOptimize(curves.data());
  }
  Figure3Spec tight;
  tight.settings.rtol = tight.settings.atol = 1e-13;
  const std::vector<Figure3Curve> reference = run_figure3(tight, nullptr);
  double max_diff_m = 0.0;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const std::vector<double> x = curves[c].outcome.trajectory.positions();
    const std::vector<double> x_ref = reference[c].outcome.trajectory.positions();
    if (x.size() != x_ref.size()) state.SkipWithError("the curves' grids differ");
    for (std::size_t i = 0; i < x.size() && i < x_ref.size(); ++i) max_diff_m = std::max(max_diff_m, std::abs(x[i] - x_ref[i]));
  }
  state.counters["max_diff_m"] = max_diff_m;
}
BENCHMARK(BM_Figure3WholeRun)->Arg(10)->Arg(9)->Unit(benchmark::kMillisecond);

}  // namespace
