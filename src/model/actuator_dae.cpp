#include "actuator_dae.hpp"

#include "actuator_kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace frictionlab {

ActuatorDae::ActuatorDae(const Actuator& second_order)
    : ode_(second_order), incompressible_(incompressible(second_order.parameters())) {
  const ActuatorLayout& l = ode_.layout();
  pressure_ = incompressible_ ? static_cast<std::size_t>(l.size) : static_cast<std::size_t>(l.load_pressure_Pa);
  size_ = static_cast<std::size_t>(l.size) + (incompressible_ ? 1 : 0);
}

std::vector<std::string> ActuatorDae::state_names() const {
  std::vector<std::string> names = ode_.state_names();
  if (incompressible_) names.push_back("load_pressure_Pa");
  return names;
}

std::vector<double> ActuatorDae::state_scales() const {
  std::vector<double> scales = ode_.state_scales();
  if (incompressible_) scales.push_back(ode_.parameters().supply_pressure_Pa);
  return scales;
}

void ActuatorDae::initial_state(double* y) const {
  ode_.initial_state(y);
  if (incompressible_) y[pressure_] = 0.0;
  make_consistent({0.0, 0}, y);
}

void ActuatorDae::make_consistent(Instant, double* y) const {
  // P12 from Q(xs, P12) = A v; the ODE form solves exactly this for its pressure.
  if (incompressible_) y[pressure_] = ode_.load_pressure_Pa(y, y[velocity_index()]);
}

double ActuatorDae::active_force_N(Instant at, const double* y) const {
  const ActuatorParameters& p = ode_.parameters();
  const double v = y[velocity_index()];
  return p.piston_area_m2 * y[pressure_] - ode_.load_N(at, y[position_index()]) - p.viscous_coefficient_N_s_per_m * v;
}

void ActuatorDae::rates(Instant at, const double* y, double friction_N, double* dydt) const {
  ode_.rates(at, y, friction_N, dydt);  // P12 of the ODE form equals y[pressure_] on the manifold
  if (incompressible_) dydt[pressure_] = 0.0;
}

void ActuatorDae::residual(Instant at, const double* y, const double* yp, double friction_N, bool stuck,
                           double* r) const {
  const ActuatorParameters& p = ode_.parameters();
  const ActuatorLayout& l = ode_.layout();
  const double v = y[l.velocity_m_per_s];
  const double pressure = y[pressure_];

  // The differential rows of the signal chain: y' - f, with the ODE form's f.
  std::array<double, kMaxUnknowns> f{};
  ode_.signal_chain_rates(at, y, v, pressure, f.data());
  r[l.spool_m] = yp[l.spool_m] - f[l.spool_m];
  r[l.spool_velocity_m_per_s] = yp[l.spool_velocity_m_per_s] - f[l.spool_velocity_m_per_s];
  if (l.error_integral_m_s >= 0) r[l.error_integral_m_s] = yp[l.error_integral_m_s] - f[l.error_integral_m_s];
  r[l.position_m] = yp[l.position_m] - v;
  r[l.velocity_m_per_s] =
      stuck ? v : p.jack_mass_kg * yp[l.velocity_m_per_s] - (active_force_N(at, y) - friction_N);
  if (incompressible_) {
    // Q - A v = 0, scaled by 1/GP so that it reads in pascals, like the
    // compressible row reads in pascals per second.
    r[pressure_] = (ode_.flow_m3_per_s(y[l.spool_m], pressure) - p.piston_area_m2 * v) / pressure_flow_coefficient(p);
  } else {
    r[pressure_] = yp[pressure_] - f[pressure_];
  }
}

bool ActuatorDae::residual_jacobian(Instant at, const double* y, double cj, bool stuck, double* jacobian) const {
  const ActuatorParameters& p = ode_.parameters();
  const ActuatorLayout& l = ode_.layout();
  const std::size_t n = size_;
  std::fill(jacobian, jacobian + n * n, 0.0);
  auto J = [&](int row, int column) -> double& {
    return jacobian[static_cast<std::size_t>(row) * n + static_cast<std::size_t>(column)];
  };
  const int P = static_cast<int>(pressure_);
  const double v = y[l.velocity_m_per_s];
  const double spool = y[l.spool_m];
  const double pressure = y[pressure_];

  // At a closed orifice edge the square root has no derivative: difference
  // quotients are left to cope with it.
  const double dq_dspool = ode_.flow_spool_derivative(spool, pressure);
  const double dq_dpressure = ode_.flow_pressure_derivative(spool, pressure);
  if (std::isnan(dq_dspool) || std::isnan(dq_dpressure)) return false;

  // The signal chain's rows (and a compressible P12's) read y' - f: cj on the
  // diagonal, minus the ODE form's derivatives.
  const bool current_free = std::abs(ode_.unsaturated_current_A(at, y, v)) < p.current_limit_A;
  ActuatorKernel(ode_).signal_chain_jacobian(current_free, dq_dspool, dq_dpressure,
                                             [&](int row, int column, double value) { J(row, column) = -value; });
  J(l.spool_m, l.spool_m) += cj;
  J(l.spool_velocity_m_per_s, l.spool_velocity_m_per_s) += cj;
  if (l.error_integral_m_s >= 0) J(l.error_integral_m_s, l.error_integral_m_s) += cj;
  if (!incompressible_) J(P, P) += cj;
  J(l.position_m, l.position_m) = cj;
  J(l.position_m, l.velocity_m_per_s) = -1.0;
  if (stuck) {
    J(l.velocity_m_per_s, l.velocity_m_per_s) = 1.0;
  } else {
    J(l.velocity_m_per_s, l.velocity_m_per_s) = p.jack_mass_kg * cj + p.viscous_coefficient_N_s_per_m;
    J(l.velocity_m_per_s, P) = -p.piston_area_m2;
    J(l.velocity_m_per_s, l.position_m) = p.load_stiffness_N_per_m;
  }
  if (incompressible_) {
    const double gp = pressure_flow_coefficient(p);
    J(P, l.spool_m) = dq_dspool / gp;
    J(P, P) = dq_dpressure / gp;
    J(P, l.velocity_m_per_s) = -p.piston_area_m2 / gp;
  }
  return true;
}

void ActuatorDae::differential_mask(bool stuck, double* id) const {
  std::fill(id, id + size_, 1.0);
  if (stuck || !(ode_.mass_kg() > 0.0)) id[velocity_index()] = 0.0;
  if (incompressible_) id[pressure_] = 0.0;
}

std::unique_ptr<DaeSystem> Actuator::dae_form() const {
  if (model_ == JackModel::first_order) return FrictionSystem::dae_form();
  return std::make_unique<ActuatorDae>(*this);
}

}  // namespace frictionlab
