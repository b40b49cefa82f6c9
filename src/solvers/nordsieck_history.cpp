#include "nordsieck_history.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <cvode/cvode.h>

namespace frictionlab {
namespace {

// What the noting linear combination saw, for the call being made on this thread.
struct Noted {
  int count = -1;
  std::array<const double*, 13> vectors{};
};
thread_local Noted* noting = nullptr;

int noting_linear_combination(int count, realtype* c, N_Vector* vectors, N_Vector z) {
  if (noting != nullptr) {
    noting->count = count;
    for (int i = 0; i < count && i < static_cast<int>(noting->vectors.size()); ++i)
      noting->vectors[static_cast<std::size_t>(i)] = N_VGetArrayPointer(vectors[i]);
  }
  return N_VLinearCombination_Serial(count, c, vectors, z);
}

}  // namespace

NordsieckHistory::NordsieckHistory(std::size_t n, SUNContext context) : probe_(n, context), n_(n) {
  static_cast<N_Vector>(probe_)->ops->nvlinearcombination = noting_linear_combination;
}

bool NordsieckHistory::evaluate(void* cvode_memory, double t, double* y) {
  if (broken_) return false;
  if (!step_read_ && !read_step(cvode_memory)) return false;
  // Outside the step CVodeGetDky refuses (with its own message): let it.
  const double fuzz = 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t_n_) + std::abs(h_));
  if ((t - (t_n_ - h_ - fuzz)) * (t - (t_n_ + fuzz)) > 0.0) return false;
  if (order_ > found_order_ && !find(cvode_memory)) return false;
  sum(t, y);
  return true;
}

bool NordsieckHistory::read_step(void* cvode_memory) {
  if (CVodeGetCurrentTime(cvode_memory, &t_n_) < 0 || CVodeGetLastStep(cvode_memory, &h_) < 0 ||
      CVodeGetLastOrder(cvode_memory, &order_) < 0)
    return false;
  // Before the first step there is no step to interpolate in.
  if (!(h_ > 0.0) || order_ < 1) return false;
  if (order_ > kMaxOrder) return !(broken_ = true);
  step_read_ = true;
  return true;
}

bool NordsieckHistory::find(void* cvode_memory) {
  Noted noted;
  noting = &noted;
  const int flag = CVodeGetDky(cvode_memory, t_n_, 0, probe_);
  noting = nullptr;
  ++package_calls_;
  // CVodeGetDky hands over z_q, z_(q-1), ..., z_0, in that order.
  if (flag < 0 || noted.count != order_ + 1) return !(broken_ = true);
  for (int j = 0; j <= order_; ++j) z_[static_cast<std::size_t>(j)] = noted.vectors[static_cast<std::size_t>(order_ - j)];

  const double t_check = t_n_ - 0.5 * h_;
  ++package_calls_;
  if (CVodeGetDky(cvode_memory, t_check, 0, probe_) < 0) return !(broken_ = true);
  std::vector<double> mine(n_);
  sum(t_check, mine.data());
  if (std::memcmp(mine.data(), probe_.data(), n_ * sizeof(double)) != 0) return !(broken_ = true);
  found_order_ = order_;
  return true;
}

// As CVodeGetDky forms it: s^j one multiplication at a time, then z_q s^q plus
// each lower term in turn (N_VLinearCombination_Serial's order, and for q = 1
// N_VLinearSum_Serial's, which gives the same bits).
void NordsieckHistory::sum(double t, double* y) const {
  const double s = (t - t_n_) / h_;
  std::array<double, kMaxOrder + 1> c;
  c[0] = 1.0;
  for (int j = 1; j <= order_; ++j) c[static_cast<std::size_t>(j)] = c[static_cast<std::size_t>(j - 1)] * s;
  const double* top = z_[static_cast<std::size_t>(order_)];
  const double c_top = c[static_cast<std::size_t>(order_)];
  for (std::size_t i = 0; i < n_; ++i) {
    double value = c_top * top[i];
    for (int j = order_ - 1; j >= 0; --j) value += c[static_cast<std::size_t>(j)] * z_[static_cast<std::size_t>(j)][i];
    y[i] = value;
  }
}

}  // namespace frictionlab
