// The canonical test system (docs/model.md section 6): a mass on a spring,
// rubbing with Coulomb friction on a belt that may move (Leine's stick-slip
// benchmark); with c = 0 and a still belt it has a closed-form solution.
#pragma once

#include "frictionlab/parameters.hpp"
#include "frictionlab/system.hpp"

namespace frictionlab {

// Final, with its right-hand side inline: the fixed-step loop runs it as its
// own type, with the state in registers, as it runs the actuator on a
// constant layout (docs/performance.md).
class Oscillator final : public FrictionSystem {
 public:
  static constexpr std::size_t constant_state_size = 2;
  explicit Oscillator(const OscillatorParameters& parameters);
  const OscillatorParameters& parameters() const { return p_; }

  std::string name() const override { return "oscillator"; }
  std::size_t state_size() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x_m", "v_m_per_s"}; }
  std::vector<double> state_scales() const override;
  void initial_state(double* y) const override;
  double t_end_s() const override { return p_.t_end_s; }

  bool has_inertia() const override { return true; }
  std::size_t position_index() const override { return 0; }
  std::size_t velocity_index() const override { return 1; }
  double mass_kg() const override { return p_.mass_kg; }
  double equivalent_damping_N_s_per_m() const override { return p_.damping_N_s_per_m; }
  CoulombFriction friction() const override { return {p_.static_friction_N, p_.dynamic_friction_N}; }
  double surface_velocity_m_per_s() const override { return p_.belt_velocity_m_per_s; }

  double active_force_N(Instant, const double* y) const override {
    return -p_.stiffness_N_per_m * y[0] - p_.damping_N_s_per_m * y[1];
  }
  void rates(Instant at, const double* y, double friction_N, double* dydt) const override {
    dydt[0] = y[1];
    dydt[1] = (active_force_N(at, y) - friction_N) * inverse_mass_per_kg_;
  }
  // Linear: x' = v, v' = -(k x + c v + FF) / m. (kikuuwe-fixed linearises
  // every step; by differences that was four more right-hand sides a step.)
  bool rates_jacobian(Instant, const double*, double* jacobian_column_major) const override {
    jacobian_column_major[0] = 0.0;
    jacobian_column_major[1] = -p_.stiffness_N_per_m / p_.mass_kg;
    jacobian_column_major[2] = 1.0;
    jacobian_column_major[3] = -p_.damping_N_s_per_m / p_.mass_kg;
    return true;
  }

 private:
  OscillatorParameters p_;
  // Multiplied by, not divided by: the division sat on the step's chain of
  // dependent operations (as the actuator's, actuator.hpp).
  double inverse_mass_per_kg_;
};

}  // namespace frictionlab
