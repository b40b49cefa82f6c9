#include <cmath>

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

}  // namespace frictionlab::baseline
