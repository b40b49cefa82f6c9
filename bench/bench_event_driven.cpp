// Cost of the event-driven references and of the whole Figure 3 run.
#include <benchmark/benchmark.h>

#include "counters.hpp"
#include "frictionlab/actuator.hpp"
#include "frictionlab/figure3.hpp"
#include "frictionlab/strategy.hpp"

#include <cmath>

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

void BM_Figure3WholeRun(benchmark::State& state) {
  Figure3Spec spec;
  for (auto _ : state) {
    auto curves = run_figure3(spec, nullptr);
    benchmark::DoNotOptimize(curves.data());
  }
}
BENCHMARK(BM_Figure3WholeRun)->Unit(benchmark::kMillisecond);

}  // namespace
