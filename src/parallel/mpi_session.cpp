#include "mpi_session.hpp"

#include <sched.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "frictionlab/parameters.hpp"
#include "mpi.hpp"

namespace frictionlab::parallel {
namespace {

bool initialised = false;
int world_rank = 0, world_size = 1, node_size = 1;

// Open MPI, MPICH's Hydra and Slurm's PMI/PMIx set one of these in every
// process they start (SLURM_PROCID is not enough: a batch script has it too).
bool started_by_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  if (!started_by_launcher()) return;
  // Serialized: on every rank but 0 each worker thread sends its own
  // requests, one thread at a time (rank 0's main thread alone serves them).
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &node_size);
  MPI_Comm_free(&node);
  if (provided < MPI_THREAD_SERIALIZED && world_size > 1) {
    if (world_rank == 0)
      std::fprintf(stderr, "frictionlab: error: this MPI library gives no MPI_THREAD_SERIALIZED support, which the "
                           "sweep's threads need\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

Session::~Session() {
  if (initialised) MPI_Finalize();
}

int Session::rank() { return world_rank; }
int Session::size() { return world_size; }

int cores_available() {
  const int node_cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int fair_share = std::max(1, node_cores / std::max(1, node_size));
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return fair_share;
  // Bound to a socket (Open MPI's binding above two ranks), several ranks
  // share the same cores: each takes its share of the node, not them all.
  return std::max(1, std::min(CPU_COUNT(&set), fair_share));
}

namespace {

bool all_ranks_ok(bool here_ok, bool& root_ok) {
  if (!initialised) return root_ok = here_ok;
  int mine = here_ok ? 1 : 0, all = 0, root = mine;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  MPI_Bcast(&root, 1, MPI_INT, 0, MPI_COMM_WORLD);
  root_ok = root == 1;
  return all == 1;
}

}  // namespace

void agree_on_setup(std::exception_ptr error) {
  bool root_ok = true;
  if (all_ranks_ok(!error, root_ok)) return;
  if (error) {
    if (world_rank != 0 && root_ok) {
      try {
        std::rethrow_exception(error);
      } catch (const std::exception& e) {
        std::cerr << "frictionlab: error: rank " << world_rank << ": " << e.what() << std::endl;
      }
    }
    std::rethrow_exception(error);
  }
  throw InputError("sweep: another rank of the MPI job failed to set up the sweep (its message is above)");
}

}  // namespace frictionlab::parallel
