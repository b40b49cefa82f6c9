// SUNDIALS, wrapped once: RAII owners for every SUNDIALS object the solvers
// create, and one checker that turns a return flag into a SolverError naming
// the function, its flag and the simulated time. Nothing leaks on an error path.
//
// Built and tested with SUNDIALS 6.x (Debian 12's 6.4.1). The calls that
// SUNDIALS 7 removed or changed are made here and only here (the context's
// creation: SUNContext_Create(SUN_COMM_NULL, ...) in 7; the error handlers:
// SUNContext_PushErrHandler in 7, replacing the packages' *SetErrHandlerFn),
// so a port to 7 is this file and its .cpp (and bench/baselines/bare_cvode_loop.cpp,
// the hand-written CVODE program the benchmarks compare against).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "frictionlab/solver_error.hpp"

namespace frictionlab::sundials {

enum class Package { cvode, ida, arkode, other };

// Throws SolverError when flag < 0 (SUNDIALS' convention for failure); detail,
// when given, is SUNDIALS' own explanation (see capture_errors).
void check(int flag, const char* function, Package package, double t_s, const std::string* detail = nullptr);

// Has the package keep its last error message in *last_message instead of
// printing it, so that a failure is reported once, on one line, by check().
void capture_errors(Package package, void* memory, std::string* last_message, double t_s);
// The SolverError check() throws for a failed flag.
SolverError failure(int flag, const char* function, Package package, double t_s, const std::string& detail);
// For the constructors that return NULL on failure.
void check_created(const void* object, const char* function);

class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

class Vector {
 public:
  Vector(std::size_t length, SUNContext ctx);
  ~Vector();
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  operator N_Vector() const { return v_; }
  double* data() const { return N_VGetArrayPointer(v_); }
  std::size_t size() const { return size_; }
  void assign(const std::vector<double>& values);

 private:
  N_Vector v_ = nullptr;
  std::size_t size_;
};

class DenseMatrix {
 public:
  DenseMatrix(std::size_t n, SUNContext ctx);
  ~DenseMatrix();
  DenseMatrix(const DenseMatrix&) = delete;
  DenseMatrix& operator=(const DenseMatrix&) = delete;
  operator SUNMatrix() const { return m_; }

 private:
  SUNMatrix m_ = nullptr;
};

class DenseLinearSolver {
 public:
  DenseLinearSolver(const Vector& template_vector, const DenseMatrix& matrix, SUNContext ctx);
  ~DenseLinearSolver();
  DenseLinearSolver(const DenseLinearSolver&) = delete;
  DenseLinearSolver& operator=(const DenseLinearSolver&) = delete;
  operator SUNLinearSolver() const { return ls_; }

 private:
  SUNLinearSolver ls_ = nullptr;
};

// Owns CVODE or IDA solver memory; the deleter is the package's Free function.
class SolverMemory {
 public:
  SolverMemory(void* memory, void (*free_function)(void**));
  ~SolverMemory();
  SolverMemory(const SolverMemory&) = delete;
  SolverMemory& operator=(const SolverMemory&) = delete;
  void* get() const { return memory_; }

 private:
  void* memory_;
  void (*free_)(void**);
};

}  // namespace frictionlab::sundials
