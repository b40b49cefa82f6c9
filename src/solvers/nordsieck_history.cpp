#include "nordsieck_history.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <cvode/cvode.h>

#include "noting_vector.hpp"
#include "unrolled_sizes.hpp"

namespace frictionlab {

NordsieckHistory::NordsieckHistory(std::size_t n, SUNContext context) : probe_(n, context), n_(n) {
  make_noting(probe_);
}

bool NordsieckHistory::read_step(void* cvode_memory) {
  if (broken_) return false;
  if (CVodeGetCurrentTime(cvode_memory, &t_n_) < 0 || CVodeGetLastStep(cvode_memory, &h_) < 0 ||
      CVodeGetLastOrder(cvode_memory, &order_) < 0)
    return false;
  // Before the first step there is no step to interpolate in.
  if (!(h_ > 0.0) || order_ < 1) return false;
  if (order_ > kMaxOrder) return !(broken_ = true);
  // CVodeGetDky's own bounds: the last step, widened by 100 units of round-off.
  const double fuzz = 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t_n_) + std::abs(h_));
  earliest_ = t_n_ - h_ - fuzz;
  latest_ = t_n_ + fuzz;
  with_state_size(n_, [&](auto size) {
    with_bdf_order(order_, [&](auto order) {
      sum_ = &NordsieckHistory::sum_many_of<decltype(order)::value, decltype(size)::value>;
    });
  });
  if (order_ > found_order_ && !find(cvode_memory)) return false;
  step_read_ = true;
  return true;
}

bool NordsieckHistory::find(void* cvode_memory) {
  int flag = 0;
  const NotedCombination noted = noted_during([&] { return CVodeGetDky(cvode_memory, t_n_, 0, probe_); }, flag);
  ++package_calls_;
  // CVodeGetDky hands over z_q, z_(q-1), ..., z_0, in that order.
  if (flag < 0 || noted.count != order_ + 1) return !(broken_ = true);
  for (int j = 0; j <= order_; ++j) z_[static_cast<std::size_t>(j)] = noted.vectors[static_cast<std::size_t>(order_ - j)];

  const double t_check = t_n_ - 0.5 * h_;
  ++package_calls_;
  if (CVodeGetDky(cvode_memory, t_check, 0, probe_) < 0) return !(broken_ = true);
  std::vector<double> mine(n_);
  (this->*sum_)(&t_check, 1, mine.data());
  if (std::memcmp(mine.data(), probe_.data(), n_ * sizeof(double)) != 0) return !(broken_ = true);
  found_order_ = order_;
  return true;
}

// As CVodeGetDky forms it: s^j one multiplication at a time, then z_q s^q plus
// each lower term in turn (N_VLinearCombination_Serial's order, and for q = 1
// N_VLinearSum_Serial's, which gives the same bits). Unrolled for the
// actuator's sizes and BDF's orders (unrolled_sizes.hpp): a grid's sample is
// the whole cost of the grid. The history's pointers, t_n and h come in as
// locals: stores into y might alias the members as far as the compiler knows,
// and they were loaded again for every sample.
template <int Order, std::size_t Size>
[[gnu::always_inline]] inline void NordsieckHistory::sum_of(double s, const double* const* z, double* y) const {
  const int q = Order != 0 ? Order : order_;
  const std::size_t n = Size != 0 ? Size : n_;
  std::array<double, kMaxOrder + 1> c;
  c[0] = 1.0;
  for (int j = 1; j <= q; ++j) c[static_cast<std::size_t>(j)] = c[static_cast<std::size_t>(j - 1)] * s;
  if (Size != 0) {
    // Summed in locals, stored once.
    std::array<double, Size != 0 ? Size : 1> value;
    const double* top = z[q];
    for (std::size_t i = 0; i < n; ++i) value[i] = c[static_cast<std::size_t>(q)] * top[i];
    for (int j = q - 1; j >= 0; --j)
      for (std::size_t i = 0; i < n; ++i) value[i] += c[static_cast<std::size_t>(j)] * z[j][i];
    for (std::size_t i = 0; i < n; ++i) y[i] = value[i];
    return;
  }
  const double* top = z[q];
  for (std::size_t i = 0; i < n; ++i) y[i] = c[static_cast<std::size_t>(q)] * top[i];
  for (int j = q - 1; j >= 0; --j)
    for (std::size_t i = 0; i < n; ++i) y[i] += c[static_cast<std::size_t>(j)] * z[j][i];
}

// A step's grid points: the same sum at each, inlined into one loop.
template <int Order, std::size_t Size>
void NordsieckHistory::sum_many_of(const double* times, std::size_t count, double* y) const {
  const std::size_t n = Size != 0 ? Size : n_;
  const std::array<const double*, kMaxOrder + 1> z = z_;
  const double t_n = t_n_, h = h_;
  for (std::size_t k = 0; k < count; ++k) sum_of<Order, Size>((times[k] - t_n) / h, z.data(), y + k * n);
}

}  // namespace frictionlab
