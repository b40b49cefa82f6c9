#include "frictionlab/oscillator.hpp"

#include <algorithm>
#include <cmath>

namespace frictionlab {

Oscillator::Oscillator(const OscillatorParameters& parameters) : p_(parameters) {
  validate(p_);
  inverse_mass_per_kg_ = 1.0 / p_.mass_kg;
}

std::vector<double> Oscillator::state_scales() const {
  const double omega = std::sqrt(p_.stiffness_N_per_m / p_.mass_kg);
  const double amplitude =
      std::max({std::abs(p_.initial_position_m), p_.static_friction_N / std::max(p_.stiffness_N_per_m, 1e-300),
                std::abs(p_.initial_velocity_m_per_s) / std::max(omega, 1e-300), 1e-12});
  const double speed = std::max({amplitude * omega, std::abs(p_.belt_velocity_m_per_s),
                                 std::abs(p_.initial_velocity_m_per_s), 1e-12});
  return {std::min(amplitude, 1e300), speed};
}

void Oscillator::initial_state(double* y) const {
  y[0] = p_.initial_position_m;
  y[1] = p_.initial_velocity_m_per_s;
}

}  // namespace frictionlab
