// IDA's interpolant evaluated from its own history, without a package call a
// sample.
//
// IDA keeps its solution as modified divided differences phi_j (j = 0..k, k
// the order of the last step) and IDAGetDky (t, 0) returns sum_j c_j phi_j
// with c_0 = 1 and c_j = c_(j-1) (t - t_n + psi_(j-2)) / psi_(j-1), psi_(-1) = 0,
// formed by one N_VLinearCombination whose vectors are the phi_j. The psi_j
// are the spans from the step's end back to earlier steps' ends, sums of the
// step sizes that IDA keeps to itself; the history forms them the way IDA
// does from each step's size and order, which IDA does tell. (After a failed
// step IDA undoes its sums by subtraction, which can differ in the last bit.)
//
// The first sample a step is asked through a noting vector
// (noting_vector.hpp): it comes from IDAGetDky itself and shows the step's
// phi_j and the coefficients IDA used. The psi formed here must give those
// coefficients to 1e-9, or the step is left to the package (the Taylor
// polynomial of sundials_integrator.hpp). The sum is then expanded once into
// powers of t - t_n and evaluated by Horner's rule (taylor_polynomial.hpp):
// the same polynomial the Taylor reading gets from order + 1 IDAGetDky calls,
// for one. test_ida_history.cpp compares the samples with IDAGetDky's at
// every order across a restart.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "noting_vector.hpp"
#include "sample_history.hpp"
#include "sundials_support.hpp"
#include "taylor_polynomial.hpp"

namespace frictionlab {

class IdaHistory : public SampleHistory {
 public:
  IdaHistory(std::size_t n, SUNContext context);

  // After IDAInit or IDAReInit at t: the steps start again from t.
  void restart(double t);
  // After every IDASolve: its step's size and order join the history.
  void stepped(void* ida_memory);
  // How many samples the caller is about to ask in the step. Expanding the
  // polynomial costs about what one IDAGetDky call does, so a lone sample (a
  // guard read at the step's midpoint) is left to the package; the step is
  // read when more are expected, or at the third sample asked (bisection).
  void expect(std::size_t count) override { expected_ = count; }

  // y(t) at count times (sorted) in the last step, into count rows of n
  // values; false where this cannot give them (no step yet, the coefficients
  // did not agree, a time before the step): the caller asks the package.
  bool evaluate(void* ida_memory, const double* times, std::size_t count, double* y) override;

  long package_calls() const override { return package_calls_; }
  // Steps whose coefficients did not agree (left to the package).
  long steps_refused() const { return refused_; }
  long steps_read() const { return read_; }

 private:
  static constexpr int kMaxOrder = 5;  // IDA's BDF

  bool read_step(void* ida_memory, double t, double* y);

  sundials::Vector probe_;
  std::size_t n_;
  long steps_ = -1;  // since the restart; -1: the history was lost (a failed query)
  double h_used_ = 0.0;
  enum class Step { unread, read, refused } step_ = Step::unread;
  double t_n_ = 0.0, earliest_ = 0.0;
  std::array<double, kMaxOrder + 1> psi_{};
  TaylorPolynomial polynomial_;  // the last step's, once read
  std::size_t expected_ = 0, asked_ = 0;  // in the step
  long package_calls_ = 0, refused_ = 0, read_ = 0;
};

}  // namespace frictionlab
