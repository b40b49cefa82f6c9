#include <algorithm>
#include <cmath>
#include <utility>

#include "bare_actuator.hpp"

namespace frictionlab::baseline {

std::vector<double> bare_borello_fixed(const BareActuator& a, double h, long& steps) {
  // The same step count, command timing and last-step shortening as the library's loop.
  const long step_count = std::max(1L, static_cast<long>(std::ceil(a.t_end_s / h - 1e-9)));
  const long command_step = static_cast<long>(std::ceil(a.step_time_s / h - 1e-9));
  double y[4] = {0.0, 0.0, 0.0, 0.0}, dydt[4];
  for (long k = 0; k < step_count; ++k) {
    const double command = k >= command_step ? a.step_m : 0.0;
    const double t = static_cast<double>(k) * h;
    const double hk = (k + 1 == step_count ? a.t_end_s : static_cast<double>(k + 1) * h) - t;
    const double active = a.active_force_N(y);
    const double v = y[3];
    // The friction block: the dynamic level while slipping; at rest, whatever
    // holds the jack up to the static level.
    const double friction = v != 0.0 ? (v > 0.0 ? a.dynamic_friction_N : -a.dynamic_friction_N)
                                     : std::clamp(active, -a.static_friction_N, a.static_friction_N);
    a.rates(command, y, active, friction, dydt);
    for (int i = 0; i < 4; ++i) y[i] += hk * dydt[i];
    if (v != 0.0 && y[3] * v <= 0.0) y[3] = 0.0;  // Borello's reset
    if (std::abs(y[2]) >= a.stroke_m) {
      const double side = y[2] > 0.0 ? 1.0 : -1.0;
      y[2] = side * a.stroke_m;
      if (y[3] * side > 0.0) y[3] = 0.0;
    }
  }
  steps = step_count;
  return {y, y + 4};
}

namespace {

// The right-hand side as a generic loop must call it: out of line, on a state
// vector whose rows it finds through a layout known only at run time.
[[gnu::noinline]] void rates_through_layout(const BareActuator& a, double command_m, const double* y, double friction_N,
                                            const int* row, double* dydt) {
  const double state[4] = {y[row[0]], y[row[1]], y[row[2]], y[row[3]]};
  double rates[4];
  a.rates(command_m, state, a.active_force_N(state), friction_N, rates);
  for (int i = 0; i < 4; ++i) dydt[row[i]] = rates[i];
}

}  // namespace

std::vector<double> bare_borello_fixed_through_memory(const BareActuator& a, double h, long& steps) {
  const long step_count = std::max(1L, static_cast<long>(std::ceil(a.t_end_s / h - 1e-9)));
  const long command_step = static_cast<long>(std::ceil(a.step_time_s / h - 1e-9));
  // The layout is read from memory the compiler cannot see through, as a
  // configurable system's would be.
  volatile int layout_source[4] = {0, 1, 2, 3};
  const int row[4] = {layout_source[0], layout_source[1], layout_source[2], layout_source[3]};
  const int ix = row[2], iv = row[3];
  std::vector<double> y_storage(4, 0.0), y_next_storage(4), dydt_storage(4);
  double* y = y_storage.data();
  double* y_next = y_next_storage.data();
  double* dydt = dydt_storage.data();
  for (long k = 0; k < step_count; ++k) {
    const double command = k >= command_step ? a.step_m : 0.0;
    const double t = static_cast<double>(k) * h;
    const double hk = (k + 1 == step_count ? a.t_end_s : static_cast<double>(k + 1) * h) - t;
    const double v = y[iv];
    double friction = v > 0.0 ? a.dynamic_friction_N : -a.dynamic_friction_N;
    if (v == 0.0) {
      const double state[4] = {y[row[0]], y[row[1]], y[row[2]], y[row[3]]};
      friction = std::clamp(a.active_force_N(state), -a.static_friction_N, a.static_friction_N);
    }
    rates_through_layout(a, command, y, friction, row, dydt);
    for (int i = 0; i < 4; ++i) {
      double next = y[i] + hk * dydt[i];
      asm("" : "+x"(next));  // scalar, as the library's update (docs/performance.md)
      y_next[i] = next;
    }
    if (v != 0.0 && y_next[iv] * v <= 0.0) y_next[iv] = 0.0;  // Borello's reset
    if (std::abs(y_next[ix]) >= a.stroke_m) {
      const double side = y_next[ix] > 0.0 ? 1.0 : -1.0;
      y_next[ix] = side * a.stroke_m;
      if (y_next[iv] * side > 0.0) y_next[iv] = 0.0;
    }
    std::swap(y, y_next);
  }
  steps = step_count;
  return {y, y + 4};
}

}  // namespace frictionlab::baseline
