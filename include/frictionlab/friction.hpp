// Coulomb friction (the paper's eq. 1): its modes and the force in each.
#pragma once

#include <cmath>
#include <string>

namespace frictionlab {

enum class FrictionMode { slip_forward, stuck, slip_backward };

const char* to_string(FrictionMode mode);

// sgn(0) = 0, as the paper's Simulink sign block.
inline double sgn(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

struct CoulombFriction {
  double static_N;   // FSJ: the largest force a stuck contact holds
  double dynamic_N;  // FDJ: the force opposing slip, FDJ <= FSJ

  double slip_force(FrictionMode mode) const {
    return mode == FrictionMode::slip_forward ? dynamic_N : -dynamic_N;
  }
  // FDJ sgn(slip) for a slip that is not zero, bit for bit. Copying the sign
  // is two bitwise operations; sgn's integer converted and multiplied sat on
  // the fixed-step loop's chain of dependent operations (docs/performance.md).
  double sliding_force(double nonzero_slip) const { return std::copysign(dynamic_N, nonzero_slip); }
  // A stuck contact holds any active force up to FSJ, and breaks away beyond.
  bool holds(double active_force_N) const {
    return active_force_N <= static_N && active_force_N >= -static_N;
  }
};

inline FrictionMode slip_mode_for(double direction) {
  return direction > 0.0 ? FrictionMode::slip_forward : FrictionMode::slip_backward;
}

}  // namespace frictionlab
