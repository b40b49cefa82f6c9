// CVODE's interpolant evaluated from its own history, bit for bit as
// CVodeGetDky evaluates it, without the call.
//
// CVODE keeps its solution history as a Nordsieck array z_j = h^j y^(j)(t_n) / j!
// (j = 0..q), vectors that live as long as the solver memory, and CVodeGetDky
// (t, 0) returns sum_j s^j z_j with s = (t - t_n) / h, formed by one
// N_VLinearCombination whose vectors are the z_j. A call costs about 1200
// instructions on a 4-state system, most of them in the call's checks and its
// generic vector operation, where the sum itself is 24 multiply-adds. So the
// history's vectors are found once by handing CVodeGetDky a vector whose linear
// combination notes the vectors it is given, and a sample then forms the same
// sum in the same order here.
//
// That rests on how CVodeGetDky is written, which SUNDIALS does not promise;
// so every time the vectors are found, a sample formed here is compared with
// the package's own at a point inside the step, and on any difference in any
// bit the history is not used again by this integrator (the caller falls back
// to the package). The test suite holds that the history is used, so a
// SUNDIALS that changed this would show in CI.
#pragma once

#include <array>
#include <cstddef>

#include "sample_history.hpp"
#include "sundials_support.hpp"

namespace frictionlab {

class NordsieckHistory : public SampleHistory {
 public:
  NordsieckHistory(std::size_t n, SUNContext context);

  // After CVodeInit or CVodeReInit: the vectors are found again before use.
  void forget() { found_order_ = -1, step_read_ = false; }
  // After every step: its t_n, h and order are read again at the first sample.
  void new_step() { step_read_ = false; }

  // y(t) at count times (sorted) inside the last step, into count rows of n
  // values (a step's grid points in one call, or a single sample); false
  // where the history cannot give them (it was found wanting, no step was
  // taken yet, or a time lies outside the step): then ask CVodeGetDky, which
  // refuses the last with its own message.
  bool evaluate(void* cvode_memory, const double* times, std::size_t count, double* y) override {
    if (count == 0) return true;
    if (!step_read_ && !read_step(cvode_memory)) return false;
    if (!(times[0] >= earliest_ && times[count - 1] <= latest_)) return false;
    (this->*sum_)(times, count, y);
    return true;
  }

  // CVodeGetDky calls it made (finding and checking the vectors).
  long package_calls() const override { return package_calls_; }
  bool usable() const { return !broken_; }

 private:
  static constexpr int kMaxOrder = 12;  // CVODE's largest (Adams); BDF stops at 5

  using Sum = void (NordsieckHistory::*)(const double* times, std::size_t count, double* y) const;

  bool read_step(void* cvode_memory);
  bool find(void* cvode_memory);
  // y = sum_j s^j z_j; Order and Size are 0 where known at run time only.
  template <int Order, std::size_t Size>
  void sum_of(double s, const double* const* z, double* y) const;
  // The same at each of count times.
  template <int Order, std::size_t Size>
  void sum_many_of(const double* times, std::size_t count, double* y) const;

  sundials::Vector probe_;
  std::array<const double*, kMaxOrder + 1> z_{};  // z_[j]: the data of z_j
  std::size_t n_;
  int found_order_ = -1;  // z_[0..found_order_] are known
  bool broken_ = false;
  bool step_read_ = false;
  double t_n_ = 0.0, h_ = 0.0;
  double earliest_ = 0.0, latest_ = 0.0;  // where CVodeGetDky accepts t
  int order_ = 0;
  Sum sum_ = nullptr;  // for the step's order and the size
  long package_calls_ = 0;
};

}  // namespace frictionlab
