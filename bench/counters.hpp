// The solver counters a benchmark reports beside its time.
#pragma once

#include <benchmark/benchmark.h>

#include "frictionlab/strategy.hpp"

inline void report_counters(benchmark::State& state, const frictionlab::SolverStats& stats) {
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(stats.rhs_evals);
  state.counters["rhs_evals_jacobian"] = static_cast<double>(stats.rhs_evals_jacobian);
  state.counters["root_evals"] = static_cast<double>(stats.root_evals);
  state.counters["events"] = static_cast<double>(stats.events);
}
