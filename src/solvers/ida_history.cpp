#include "ida_history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ida/ida.h>

namespace frictionlab {

IdaHistory::IdaHistory(std::size_t n, SUNContext context) : probe_(n, context), n_(n) { make_noting(probe_); }

void IdaHistory::restart(double t) {
  t_n_ = t;
  steps_ = 0;
  step_ = Step::unread;
  expected_ = asked_ = 0;
}

// IDA's own update of psi at the start of a step of order k and size h
// (idaSetCoeffs): psi_0 = h, psi_i = the previous step's psi_(i-1) + h for
// i = 1..k, the rest kept. A step that kept its order and size for k + 1 steps
// skips the update in IDA; the update then gives the same sums of h.
void IdaHistory::stepped(void* ida_memory) {
  step_ = Step::unread;
  expected_ = asked_ = 0;
  double t_n = 0.0, h_used = 0.0;
  int order = 0;
  if (IDAGetCurrentTime(ida_memory, &t_n) < 0) return static_cast<void>(steps_ = -1);
  // A return at a root or the stop time inside the step took no new step.
  if (t_n == t_n_) return;
  t_n_ = t_n;
  if (IDAGetLastStep(ida_memory, &h_used) < 0 || IDAGetLastOrder(ida_memory, &order) < 0 || order < 1 ||
      order > kMaxOrder)
    return static_cast<void>(steps_ = -1);
  if (steps_ >= 0) ++steps_;
  for (int i = order; i >= 1; --i) psi_[static_cast<std::size_t>(i)] = psi_[static_cast<std::size_t>(i - 1)] + h_used;
  psi_[0] = h_used;
  h_used_ = h_used;
}

bool IdaHistory::read_step(void* ida_memory, double t, double* y) {
  step_ = Step::refused;
  if (steps_ < 1) return false;  // no step since the restart, or the history was lost
  // IDAGetDky's own bound: the last step, widened by 100 units of round-off
  // (it extrapolates past t_n without complaint).
  earliest_ = t_n_ - h_used_ - 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t_n_) + h_used_);
  if (t < earliest_) return false;
  int flag = 0;
  const NotedCombination noted = noted_during([&] { return IDAGetDky(ida_memory, t, 0, probe_); }, flag);
  ++package_calls_;
  if (flag < 0) return false;
  std::copy(probe_.data(), probe_.data() + n_, y);  // the package's own sample
  const int order = noted.count - 1;
  // Order k needs k steps since the restart (IDA climbs one order a step).
  if (order < 1 || order > kMaxOrder || order > steps_) return ++refused_, false;
  // The coefficients these psi give at t against those IDA used.
  const double delt = t - t_n_;
  double c = 1.0, previous_psi = 0.0;
  for (int j = 1; j <= order; ++j) {
    c = c * (delt + previous_psi) / psi_[static_cast<std::size_t>(j - 1)];
    previous_psi = psi_[static_cast<std::size_t>(j - 1)];
    if (!(std::abs(c - noted.coefficients[static_cast<std::size_t>(j)]) <= 1e-9)) return ++refused_, false;
  }
  // sum_j c_j(d) phi_j as a polynomial in d = t - t_n: c_j is c_(j-1) times
  // (d + psi_(j-2)) / psi_(j-1), so its powers' coefficients follow from
  // c_(j-1)'s, and each power's vector is the sum of the phi_j it appears in.
  const std::size_t q = static_cast<std::size_t>(order);
  std::array<double, kMaxOrder + 1> power{};  // c_j's coefficients, power k at [k]
  power[0] = 1.0;
  double* coefficients = polynomial_.reset(t_n_, order, n_);
  for (std::size_t j = 0; j <= q; ++j) {
    if (j > 0) {
      const double shift = j >= 2 ? psi_[j - 2] : 0.0, span = psi_[j - 1];
      for (std::size_t k = j; k > 0; --k) power[k] = (power[k - 1] + shift * power[k]) / span;
      power[0] = shift * power[0] / span;
    }
    const double* phi = noted.vectors[j];
    for (std::size_t k = 0; k <= j; ++k)
      for (std::size_t i = 0; i < n_; ++i) coefficients[k * n_ + i] += power[k] * phi[i];
  }
  step_ = Step::read;
  ++read_;
  return true;
}

bool IdaHistory::evaluate(void* ida_memory, const double* times, std::size_t count, double* y) {
  if (count == 0) return true;
  std::size_t first = 0;
  if (step_ == Step::refused) return false;
  if (step_ == Step::unread) {
    asked_ += count;
    if (expected_ <= 1 && asked_ <= 2) return false;
    if (!read_step(ida_memory, times[0], y)) return false;
    first = 1;
  }
  if (times[0] < earliest_) return false;
  if (first < count) polynomial_.evaluate_many(times + first, count - first, y + first * n_);
  return true;
}

}  // namespace frictionlab
