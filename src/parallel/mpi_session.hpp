// The MPI job this process belongs to. MPI is initialised only when an MPI
// launcher (mpirun, mpiexec, srun) started the process, so that the program
// run by hand stays the serial program it is in a build without MPI.
#pragma once

#include <exception>
#include <string>

namespace frictionlab::parallel {

class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Of MPI_COMM_WORLD; 0 and 1 when MPI is not initialised.
  static int rank();
  static int size();
};

// The threads a rank runs by default: the cores it may run on (its affinity
// mask: mpirun binds each of two ranks to a core, srun to --cpus-per-task),
// but no more than its share of the node's cores.
int cores_available();

// Every rank agrees its setup went well (error null), or each throws: its own
// error when it had one (printed here by a rank other than 0, since main
// prints rank 0's only), else an InputError saying another rank failed.
void agree_on_setup(std::exception_ptr error);

}  // namespace frictionlab::parallel
