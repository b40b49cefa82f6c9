// Cases per second of one sweep against MPI ranks and threads per rank: each
// iteration launches the program as a user does (mpirun -n RANKS frictionlab
// sweep --jobs THREADS), so the time includes the launcher's start (about
// half a second here); sweep_cases_per_s is the sweep's own rate, from the
// wall time its JSON reports. Arguments: ranks (0: no launcher, the serial
// program), threads per rank.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace {

// A study's mix: fixed-step rungs from 1e-5 to 1e-7 s and adaptive ones,
// costs three orders of magnitude apart.
const char* kSweep =
    " sweep --systems actuator --scenarios figure3-step,sine-tracking --models second-order "
    "--methods borello-fixed,karnopp-fixed,event-cvode,event-ida --masses 0.01,1,100 --bulk-moduli 1e9,inf "
    "--steps 1e-5,1e-6,1e-7 --rtols 1e-5,1e-8 --repeats 1";

void BM_SweepCasesPerSecond(benchmark::State& state) {
  const int ranks = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const std::string out = "/tmp/frictionlab-bench-mpi-" + std::to_string(::getpid()) + ".csv";
  std::string launcher;
  if (ranks > 0) {
    launcher = std::string(FRICTIONLAB_MPIEXEC) + " -n " + std::to_string(ranks) + " " + FRICTIONLAB_MPIEXEC_FLAGS;
    if (FRICTIONLAB_MPIEXEC_IS_OPEN_MPI && ::geteuid() == 0) launcher += " --allow-run-as-root";
    // Threads need cores of their own: Open MPI binds each rank to one.
    if (FRICTIONLAB_MPIEXEC_IS_OPEN_MPI && threads > 1) launcher += " --bind-to none";
    launcher += " ";
  }
  const std::string command = launcher + FRICTIONLAB_CLI + kSweep + " --jobs " + std::to_string(threads) +
                              " --out " + out + " 2>/dev/null";
  double cases = 0, sweep_s = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    if (std::system(command.c_str()) != 0) {
      state.SkipWithError("the sweep failed");
      return;
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    const auto summary = nlohmann::json::parse(std::ifstream(out.substr(0, out.size() - 4) + ".json"));
    cases = summary["cases"].get<double>();
    sweep_s += summary["wall_s"].get<double>();
  }
  std::remove(out.c_str());
  std::remove((out.substr(0, out.size() - 4) + ".json").c_str());
  state.counters["cases"] = cases;
  state.counters["cases_per_s"] = benchmark::Counter(cases, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["sweep_cases_per_s"] = cases * static_cast<double>(state.iterations()) / sweep_s;
  state.SetLabel(ranks == 0 ? "serial program" : std::to_string(ranks) + " ranks");
}
BENCHMARK(BM_SweepCasesPerSecond)
    ->ArgNames({"ranks", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 2})
    ->Args({2, 2})
    ->UseManualTime()
    ->Unit(benchmark::kSecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
