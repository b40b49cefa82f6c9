// Coulomb friction (the paper's eq. 1): its modes and the force in each.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

namespace frictionlab {

enum class FrictionMode { slip_forward, stuck, slip_backward };

const char* to_string(FrictionMode mode);

// sgn(0) = 0, as the paper's Simulink sign block.
inline double sgn(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

inline FrictionMode slip_mode_for(double direction) {
  return direction > 0.0 ? FrictionMode::slip_forward : FrictionMode::slip_backward;
}

// A contact at rest against a stroke end (stop_side +1 upper, -1 lower; 0:
// inside the stroke) stays pressed onto it while the force on it pushes into
// the stop, whatever its size: the stop takes it.
inline bool presses_into_stop(double force_N, int stop_side) { return force_N * stop_side > 0.0; }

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
  // At rest it also holds any push into a stop it sits against.
  bool holds_at_rest(double active_force_N, int stop_side) const {
    return holds(active_force_N) || presses_into_stop(active_force_N, stop_side);
  }
  // The Coulomb law on a contact at rest, as a fixed step applies it: friction
  // takes up the active force to FSJ; the contact stays stuck where it holds,
  // and otherwise breaks away in the active force's direction.
  struct AtRest {
    double friction_N;
    FrictionMode mode;
  };
  AtRest at_rest(double active_force_N, int stop_side) const {
    return {std::clamp(active_force_N, -static_N, static_N),
            holds_at_rest(active_force_N, stop_side) ? FrictionMode::stuck : slip_mode_for(active_force_N)};
  }
};

}  // namespace frictionlab
