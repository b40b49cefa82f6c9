// mpi.h without Open MPI's and MPICH's deprecated C++ bindings (the C API is
// all this program calls). MPI calls are not checked one by one: on
// MPI_COMM_WORLD the default error handler, MPI_ERRORS_ARE_FATAL, stops the
// whole job with the library's message on any failure.
#pragma once

#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdio>
