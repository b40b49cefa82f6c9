// A sweep's work as every process plans it, apart from how it is spread: the
// cases, the rows a journal already holds, the distinct references the other
// cases need and the order the cases are handed out in. run_sweep spreads it
// over threads; the MPI sweep (src/parallel/) over ranks, each with threads.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "frictionlab/sweep.hpp"
#include "reference_cache.hpp"
#include "sweep_journal.hpp"

namespace frictionlab {

struct SweepWork {
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();

  SweepWork(const SweepConfig& config, SweepPlan plan);

  std::chrono::steady_clock::time_point start;
  SweepPlan plan;
  ReferenceCache cache;
  std::vector<SweepRow> rows;    // in case order
  std::vector<char> done;        // the rows resumed from a journal
  std::unique_ptr<SweepJournal> journal;
  // Filled by plan_remaining, from done:
  std::vector<RunSpec> references;           // distinct, of the cases not done
  std::vector<std::size_t> reference_of;     // per case: its reference's index (none when done)
  std::vector<std::size_t> second_order_reference_of; // per first-order case: the second-order jack's (or none)
  std::vector<std::size_t> order;            // the cases not done, costliest first
  std::vector<double> cost;                  // per case: its estimated cost (fixed steps; adaptive 1e5)
};

// Plans the sweep; with open_journal, opens (and with config.resume reads)
// its journal. Only one process of a job opens it.
std::unique_ptr<SweepWork> plan_work(const SweepConfig& config, bool open_journal);
// The references and the order of the cases not done.
void plan_remaining(SweepWork& work);
// Runs work(i) for i in [0, count) on jobs threads, each taking the next index when free.
void in_parallel(int jobs, std::size_t count, const std::function<void(std::size_t)>& work);
// The threads a sweep of this many cases runs on at most.
int sweep_jobs(const SweepConfig& config, std::size_t cases);
// Computes a reference into the cache; a failure is kept there as the failure
// its cases report.
void compute_reference(SweepWork& work, std::size_t reference);
SweepResult finish(SweepWork& work);

}  // namespace frictionlab
