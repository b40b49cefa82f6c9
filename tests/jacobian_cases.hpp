// The actuator configurations both analytic Jacobians (the ODE rates' and the
// DAE residual's) are checked in, so that the two checks cover the same terms.
#pragma once

#include "frictionlab/parameters.hpp"

namespace frictionlab::testing {

// The linear flow law with every term of the loop switched on: the PID's
// integral and derivative paths and a load spring.
inline ActuatorParameters every_linear_term() {
  ActuatorParameters p;
  p.integral_gain_A_per_m_s = 5.0;
  p.derivative_gain_A_s_per_m = 0.01;
  p.load_stiffness_N_per_m = 2e4;
  return p;
}

}  // namespace frictionlab::testing
