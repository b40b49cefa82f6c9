// The library's loops against the bare baselines (bench/baselines), in one
// run: event-cvode and event-ida against a minimal CVODE program of the same
// hybrid model, borello-fixed against a bare loop of the same scheme. Each
// pair runs on equal settings and output grid; scripts/bench_ratios.py turns
// the JSON output into the ratios docs/performance.md reports.
#include <benchmark/benchmark.h>

#include <cmath>

#include "baselines/bare_actuator.hpp"
#include "counters.hpp"
#include "frictionlab/actuator.hpp"
#include "frictionlab/strategy.hpp"

using namespace frictionlab;

namespace {

ActuatorParameters figure3_actuator(benchmark::State& state) {
  ActuatorParameters p;
  p.jack_mass_kg = static_cast<double>(state.range(0)) / 1000.0;
  return p;
}
double rtol_of(benchmark::State& state) { return std::pow(10.0, -static_cast<double>(state.range(1))); }
// range(2): 0 = one output point (t_end_s), 1 = Figure 3's 1e-4 s grid (6001 points).
std::vector<double> grid_of(benchmark::State& state, double t_end_s) {
  return state.range(2) == 0 ? std::vector<double>{t_end_s} : output_grid(t_end_s, 1e-4);
}

// Arguments: mass in grams, -log10(rtol) (= atol), grid.
void BM_BareCvodeLoop(benchmark::State& state) {
  const ActuatorParameters p = figure3_actuator(state);
  const baseline::BareActuator plant(p);
  const double rtol = rtol_of(state);
  const std::vector<double> grid = grid_of(state, p.t_end_s);
  std::vector<double> rows;
  rows.reserve(grid.size() * 5);
  baseline::BareCvodeCounts counts;
  for (auto _ : state) {
    counts = baseline::bare_cvode_loop(plant, rtol, rtol, grid, rows);
    benchmark::DoNotOptimize(rows.data());
  }
  // The baseline must be solving the same problem: its final position against event-cvode's.
  StrategySettings settings;
  settings.rtol = settings.atol = rtol;
  TrajectoryRecorder library({p.t_end_s});
  make_strategy("event-cvode", settings)->run(Actuator(p, JackModel::second_order), library);
  const double difference = std::abs(rows[rows.size() - 2] - library.rows.back().state[2]);
  if (!(difference < 1e3 * rtol * p.stroke_limit_m)) state.SkipWithError("the bare loop disagrees with event-cvode");
  state.counters["steps"] = static_cast<double>(counts.steps);
  state.counters["rhs_evals"] = static_cast<double>(counts.rhs_evals);
  state.counters["root_evals"] = static_cast<double>(counts.root_evals);
  state.counters["events"] = static_cast<double>(counts.events);
  state.counters["final_x_difference_m"] = difference;
}

void library_on_grid(benchmark::State& state, const char* method) {
  const ActuatorParameters p = figure3_actuator(state);
  const Actuator actuator(p, JackModel::second_order);
  StrategySettings settings;
  settings.rtol = settings.atol = rtol_of(state);
  const auto strategy = make_strategy(method, settings);
  const std::vector<double> grid = grid_of(state, p.t_end_s);
  SolverStats stats;
  for (auto _ : state) {
    TrajectoryRecorder observer(grid);
    stats = strategy->run(actuator, observer).stats;
    benchmark::DoNotOptimize(observer.rows.data());
  }
  report_counters(state, stats);
}
void BM_EventCvodeOnGrid(benchmark::State& state) { library_on_grid(state, "event-cvode"); }
void BM_EventIdaOnGrid(benchmark::State& state) { library_on_grid(state, "event-ida"); }

#define ON_FIGURE3_GRIDS(bm) \
  BENCHMARK(bm)->ArgsProduct({{100, 1000, 10000, 1000000}, {5, 8, 10}, {0, 1}})->Unit(benchmark::kMillisecond)
ON_FIGURE3_GRIDS(BM_BareCvodeLoop);
ON_FIGURE3_GRIDS(BM_EventCvodeOnGrid);
ON_FIGURE3_GRIDS(BM_EventIdaOnGrid);

// Per step at 10 kg, h = 1e-5 s (60000 steps), one output point; each loop
// checked against borello-fixed's final state, bit for bit.
using BareLoop = std::vector<double> (*)(const baseline::BareActuator&, double, long&);
void bare_borello_per_step(benchmark::State& state, BareLoop loop) {
  ActuatorParameters p;
  p.jack_mass_kg = 10.0;
  const baseline::BareActuator plant(p);
  long steps = 0, total = 0;
  std::vector<double> final_state;
  for (auto _ : state) {
    final_state = loop(plant, 1e-5, steps);
    total += steps;
    benchmark::DoNotOptimize(final_state.data());
  }
  StrategySettings settings;
  settings.step_s = 1e-5;
  TrajectoryRecorder library({p.t_end_s});
  make_strategy("borello-fixed", settings)->run(Actuator(p, JackModel::second_order), library);
  for (int i = 0; i < 4; ++i)
    if (final_state[i] != library.rows.back().state[i]) state.SkipWithError("the bare loop disagrees with borello-fixed");
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_BareBorelloPerStep(benchmark::State& state) { bare_borello_per_step(state, baseline::bare_borello_fixed); }
BENCHMARK(BM_BareBorelloPerStep)->Unit(benchmark::kMillisecond);
void BM_BareBorelloThroughMemoryPerStep(benchmark::State& state) {
  bare_borello_per_step(state, baseline::bare_borello_fixed_through_memory);
}
BENCHMARK(BM_BareBorelloThroughMemoryPerStep)->Unit(benchmark::kMillisecond);

}  // namespace
