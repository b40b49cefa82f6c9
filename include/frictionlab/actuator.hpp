// The electrohydraulic actuator of docs/model.md sections 1 and 4: PID
// servo-amplifier, second-order servovalve, flow law, chambers, jack (second
// order, eq. 3, or first-order degraded, eq. 4), end-of-strokes and load.
#pragma once

#include <algorithm>

#include "frictionlab/inputs.hpp"
#include "frictionlab/parameters.hpp"
#include "frictionlab/system.hpp"

namespace frictionlab {

enum class JackModel { second_order, first_order };

JackModel parse_jack_model(const std::string& text);

// The command and the load as functions of time, from their shapes.
InputSignal command_signal(const ActuatorParameters& p);
InputSignal load_signal(const ActuatorParameters& p);
const char* to_string(JackModel model);

// Where each state lives in the state vector; -1 when the state is absent
// (integral term without Ki, speed in the first-order model, pressure with
// incompressible oil).
struct ActuatorLayout {
  int spool_m = -1;
  int spool_velocity_m_per_s = -1;
  int error_integral_m_s = -1;
  int position_m = -1;
  int velocity_m_per_s = -1;
  int load_pressure_Pa = -1;
  int size = 0;
  // Read at run time, the right-hand side takes every input shape and flow law.
  static constexpr bool held_inputs_linear_flow = false;
};

// The same layout known at compile time: which optional states there are
// decides it (the order is always spool, spool speed, integral, position,
// speed, pressure). The fixed-step loop runs the actuator's right-hand side on
// it where the inputs are held (a step or constant command, a constant or
// step load) and the flow law is linear: every index is a constant and the
// right-hand side is arithmetic with no call, so the state can stay in
// registers (src/strategies/actuator_on_layout.hpp).
template <bool Integral, bool SecondOrder, bool Compressible>
struct ConstantActuatorLayout {
  static constexpr bool held_inputs_linear_flow = true;
  static constexpr int spool_m = 0;
  static constexpr int spool_velocity_m_per_s = 1;
  static constexpr int error_integral_m_s = Integral ? 2 : -1;
  static constexpr int position_m = Integral ? 3 : 2;
  static constexpr int velocity_m_per_s = SecondOrder ? position_m + 1 : -1;
  static constexpr int load_pressure_Pa = Compressible ? position_m + 1 + (SecondOrder ? 1 : 0) : -1;
  static constexpr int size = position_m + 1 + (SecondOrder ? 1 : 0) + (Compressible ? 1 : 0);
};

class Actuator final : public FrictionSystem {
 public:
  // Validates the parameters and the combination with the model; throws InputError.
  Actuator(const ActuatorParameters& parameters, JackModel model);

  const ActuatorParameters& parameters() const { return p_; }
  JackModel model() const { return model_; }
  const ActuatorLayout& layout() const { return layout_; }

  std::string name() const override { return "actuator"; }
  std::size_t state_size() const override { return static_cast<std::size_t>(layout_.size); }
  std::vector<std::string> state_names() const override;
  std::vector<double> state_scales() const override;
  void initial_state(double* y) const override;
  double t_end_s() const override { return p_.t_end_s; }
  // The corners of the command and of the load, merged.
  std::vector<double> input_discontinuities_s() const override { return corners_s_; }

  bool has_inertia() const override { return model_ == JackModel::second_order; }
  std::size_t position_index() const override { return static_cast<std::size_t>(layout_.position_m); }
  std::size_t velocity_index() const override {
    return static_cast<std::size_t>(layout_.velocity_m_per_s);
  }
  double mass_kg() const override { return p_.jack_mass_kg; }
  double equivalent_damping_N_s_per_m() const override { return ceq_; }
  CoulombFriction friction() const override { return {p_.static_friction_N, p_.dynamic_friction_N}; }
  double stroke_limit_m() const override { return p_.stroke_limit_m; }

  // The right-hand side and what it is made of are defined below, in the
  // header: the fixed-step loop calls them on this (final) type millions of
  // times a run, and inlined they cost half as much (bench/bench_baselines.cpp).
  double active_force_N(Instant at, const double* y) const override;
  void rates(Instant at, const double* y, double friction_N, double* dydt) const override;
  // Exact for the second-order jack off the model's kinks (the current at its
  // limit, a closed orifice edge, the orifice's spool sign change under load);
  // false elsewhere and for the first-order jack, whose speed is algebraic.
  bool rates_jacobian(Instant at, const double* y, double* jacobian_column_major) const override;
  // u - limit and u + limit, u the servo-amplifier output before saturation.
  std::size_t kink_count() const override { return 2; }
  void kink_values(Instant at, const double* y, double friction_N, double* out) const override;
  // Second order: the contract's DAE form (M >= 0, P12 an unknown); first order: the ODE wrapped.
  std::unique_ptr<DaeSystem> dae_form() const override;

  // The signal chain, exposed for tests and for root functions.
  double command_m(Instant at) const { return command_.value(at.t_s, command_piece_[piece_index(at)]); }
  const InputSignal& command() const { return command_; }
  const InputSignal& load() const { return load_; }
  // Servo-amplifier output before the saturation (A).
  double unsaturated_current_A(Instant at, const double* y, double velocity_m_per_s) const;
  double current_A(Instant at, const double* y, double velocity_m_per_s) const;
  double flow_m3_per_s(double spool_m, double load_pressure_Pa) const;
  // dQ/dxs and dQ/dP of the flow law; NaN where the orifice's square root has
  // no derivative (its opening closed).
  double flow_spool_derivative(double spool_m, double load_pressure_Pa) const;
  double flow_pressure_derivative(double spool_m, double load_pressure_Pa) const;
  // Load pressure: a state with compressible oil, else the root of Q(xs, P12) = A v.
  double load_pressure_Pa(const double* y, double velocity_m_per_s) const;
  double blocked_force_N(double spool_m) const;  // F12b = A GQ xs / GP
  // The rates of the signal chain and the oil (spool, spool speed, error
  // integral, compressible load pressure) at jack speed v and load pressure
  // P12, into dydt at the layout's indices: the one transcription of these
  // rows, shared by the ODE form (rates) and the DAE form (its residual).
  void signal_chain_rates(Instant at, const double* y, double velocity_m_per_s, double load_pressure_Pa,
                          double* dydt) const;
  // Their derivatives with respect to the state, likewise the one
  // transcription, shared by rates_jacobian and the DAE form's iteration
  // matrix: set(row, column, value) receives each entry that is not zero.
  // current_free: the current is below its limit (beyond it, constant);
  // dq_dspool, dq_dpressure: the flow law's derivatives at the point.
  template <class Set>
  void signal_chain_jacobian(bool current_free, double dq_dspool, double dq_dpressure, Set&& set) const;
  double load_N(Instant at, double position_m) const;  // FR

  // The right-hand side and its parts on a layout L: the actuator's own
  // (ActuatorLayout, read at run time) or a ConstantActuatorLayout equal to it.
  // The one transcription of each; the overrides above call them on layout_.
  // (Always inlined: as templates they grew past GCC's inlining limits, and
  // the calls between them cost the event-driven runs 0.5 %.)
  // (A state is absent where its index is negative: no speed state is the
  // first-order jack, no pressure state incompressible oil.)
  template <class L>
  [[gnu::always_inline]] inline double unsaturated_current_on(const L& l, Instant at, const double* y, double velocity_m_per_s) const;
  template <class L>
  [[gnu::always_inline]] inline double current_on(const L& l, Instant at, const double* y, double velocity_m_per_s) const;
  template <class L>
  [[gnu::always_inline]] inline double load_pressure_on(const L& l, const double* y, double velocity_m_per_s) const;
  template <class L>
  [[gnu::always_inline]] inline double active_force_on(const L& l, Instant at, const double* y) const;
  template <class L>
  [[gnu::always_inline]] inline void signal_chain_rates_on(const L& l, Instant at, const double* y, double velocity_m_per_s, double load_pressure_Pa,
                             double* dydt) const;
  template <class L>
  [[gnu::always_inline]] inline void rates_on(const L& l, Instant at, const double* y, double friction_N, double* dydt) const;
  // Whether the inputs are held and the flow law linear (a ConstantActuatorLayout may then be used).
  bool held_inputs_linear_flow() const { return command_.held() && load_.held() && p_.flow_law == FlowLaw::linear; }

 private:
  // The inputs and the flow law on a layout L: inline where L says they are
  // held and linear, else the general ones.
  template <class L>
  [[gnu::always_inline]] inline double command_on(const L& l, Instant at) const;
  template <class L>
  [[gnu::always_inline]] inline double load_on(const L& l, Instant at, double position_m) const;
  template <class L>
  [[gnu::always_inline]] inline double flow_on(const L& l, double spool_m, double load_pressure_Pa) const;
  double orifice_flow_m3_per_s(double spool_m, double load_pressure_Pa) const;
  double incompressible_orifice_pressure_Pa(double spool_m, double velocity_m_per_s) const;

  ActuatorParameters p_;
  JackModel model_;
  ActuatorLayout layout_;
  double gp_;   // pressure-flow coefficient GP
  double gl_;   // leakage coefficient GL
  double ceq_;  // A^2/GP + CJ
  // The right-hand side multiplies by these rather than divide by GP, M, Ceq
  // and V/(4B): a division sits on the step's chain of dependent operations
  // (speed -> pressure -> force -> speed) and takes four times a product's
  // latency (docs/performance.md, fifth round).
  double inverse_gp_, inverse_mass_per_kg_, inverse_ceq_, oil_stiffness_Pa_per_m3_;
  bool incompressible_;
  void merge_corners();
  InputSignal command_, load_;
  std::vector<double> corners_s_;
  // Which piece of the command and of the load each input segment is in.
  std::vector<int> command_piece_, load_piece_;
  std::size_t piece_index(Instant at) const {
    return static_cast<std::size_t>(std::clamp(at.input_segment, 0, static_cast<int>(corners_s_.size())));
  }
};

template <class L>
double Actuator::command_on(const L&, Instant at) const {
  if constexpr (L::held_inputs_linear_flow) return command_.held_value(command_piece_[piece_index(at)]);
  else return command_m(at);
}

template <class L>
double Actuator::load_on(const L&, Instant at, double position_m) const {
  if constexpr (L::held_inputs_linear_flow)
    return load_.held_value(load_piece_[piece_index(at)]) + p_.load_stiffness_N_per_m * position_m;
  else return load_N(at, position_m);
}

template <class L>
double Actuator::flow_on(const L&, double spool_m, double load_pressure_Pa) const {
  if constexpr (L::held_inputs_linear_flow) return p_.flow_gain_m2_per_s * spool_m - gp_ * load_pressure_Pa;
  else return flow_m3_per_s(spool_m, load_pressure_Pa);
}

template <class L>
double Actuator::unsaturated_current_on(const L& l, Instant at, const double* y, double velocity_m_per_s) const {
  const double error_m = command_on(l, at) - y[l.position_m];
  double u = p_.amplifier_gain_A_per_m * error_m - p_.derivative_gain_A_s_per_m * velocity_m_per_s;
  if (l.error_integral_m_s >= 0) u += p_.integral_gain_A_per_m_s * y[l.error_integral_m_s];
  return u;
}

inline double Actuator::unsaturated_current_A(Instant at, const double* y, double velocity_m_per_s) const {
  return unsaturated_current_on(layout_, at, y, velocity_m_per_s);
}

template <class L>
double Actuator::current_on(const L& l, Instant at, const double* y, double velocity_m_per_s) const {
  return std::clamp(unsaturated_current_on(l, at, y, velocity_m_per_s), -p_.current_limit_A, p_.current_limit_A);
}

inline double Actuator::current_A(Instant at, const double* y, double velocity_m_per_s) const {
  return current_on(layout_, at, y, velocity_m_per_s);
}

inline double Actuator::flow_m3_per_s(double spool_m, double load_pressure_Pa) const {
  if (p_.flow_law == FlowLaw::linear) return p_.flow_gain_m2_per_s * spool_m - gp_ * load_pressure_Pa;
  return orifice_flow_m3_per_s(spool_m, load_pressure_Pa);
}

template <class L>
double Actuator::load_pressure_on(const L& l, const double* y, double velocity_m_per_s) const {
  if (l.load_pressure_Pa >= 0) return y[l.load_pressure_Pa];
  const double spool = y[l.spool_m];
  if (L::held_inputs_linear_flow || p_.flow_law == FlowLaw::linear)
    return (p_.flow_gain_m2_per_s * spool - p_.piston_area_m2 * velocity_m_per_s) * inverse_gp_;
  return incompressible_orifice_pressure_Pa(spool, velocity_m_per_s);
}

inline double Actuator::load_pressure_Pa(const double* y, double velocity_m_per_s) const {
  return load_pressure_on(layout_, y, velocity_m_per_s);
}

inline double Actuator::load_N(Instant at, double position_m) const {
  return load_.value(at.t_s, load_piece_[piece_index(at)]) + p_.load_stiffness_N_per_m * position_m;
}

template <class L>
double Actuator::active_force_on(const L& l, Instant at, const double* y) const {
  const double x = y[l.position_m];
  if (l.velocity_m_per_s < 0) return blocked_force_N(y[l.spool_m]) - load_on(l, at, x);
  const double v = y[l.velocity_m_per_s];
  return p_.piston_area_m2 * load_pressure_on(l, y, v) - load_on(l, at, x) - p_.viscous_coefficient_N_s_per_m * v;
}

inline double Actuator::active_force_N(Instant at, const double* y) const { return active_force_on(layout_, at, y); }

inline double Actuator::blocked_force_N(double spool_m) const {
  return p_.piston_area_m2 * p_.flow_gain_m2_per_s * spool_m * inverse_gp_;
}

template <class L>
void Actuator::signal_chain_rates_on(const L& l, Instant at, const double* y, double v, double pressure,
                                     double* dydt) const {
  const double w = p_.servovalve_natural_frequency_rad_s;
  const double spool = y[l.spool_m];
  const double spool_velocity = y[l.spool_velocity_m_per_s];
  dydt[l.spool_m] = spool_velocity;
  dydt[l.spool_velocity_m_per_s] =
      w * w * (p_.servovalve_gain_m_per_A * current_on(l, at, y, v) - spool) - 2.0 * p_.servovalve_damping * w * spool_velocity;
  if (l.error_integral_m_s >= 0) dydt[l.error_integral_m_s] = command_on(l, at) - y[l.position_m];
  if (l.load_pressure_Pa >= 0)
    dydt[l.load_pressure_Pa] =
        oil_stiffness_Pa_per_m3_ * (flow_on(l, spool, pressure) - p_.piston_area_m2 * v);
}

inline void Actuator::signal_chain_rates(Instant at, const double* y, double v, double pressure, double* dydt) const {
  signal_chain_rates_on(layout_, at, y, v, pressure, dydt);
}

template <class Set>
void Actuator::signal_chain_jacobian(bool current_free, double dq_dspool, double dq_dpressure, Set&& set) const {
  const ActuatorLayout& l = layout_;
  const double w = p_.servovalve_natural_frequency_rad_s;
  set(l.spool_m, l.spool_velocity_m_per_s, 1.0);
  set(l.spool_velocity_m_per_s, l.spool_m, -w * w);
  set(l.spool_velocity_m_per_s, l.spool_velocity_m_per_s, -2.0 * p_.servovalve_damping * w);
  // The current is linear in (x, v, z) below its limit and constant beyond.
  if (current_free) {
    const double servo = w * w * p_.servovalve_gain_m_per_A;
    set(l.spool_velocity_m_per_s, l.position_m, -servo * p_.amplifier_gain_A_per_m);
    set(l.spool_velocity_m_per_s, l.velocity_m_per_s, -servo * p_.derivative_gain_A_s_per_m);
    if (l.error_integral_m_s >= 0) set(l.spool_velocity_m_per_s, l.error_integral_m_s, servo * p_.integral_gain_A_per_m_s);
  }
  if (l.error_integral_m_s >= 0) set(l.error_integral_m_s, l.position_m, -1.0);
  if (l.load_pressure_Pa >= 0) {
    const int pressure = l.load_pressure_Pa;
    const double oil = oil_stiffness_Pa_per_m3_;
    set(pressure, l.spool_m, oil * dq_dspool);
    set(pressure, pressure, oil * dq_dpressure);
    set(pressure, l.velocity_m_per_s, -oil * p_.piston_area_m2);
  }
}

template <class L>
void Actuator::rates_on(const L& l, Instant at, const double* y, double friction_N, double* dydt) const {
  const double active = active_force_on(l, at, y);
  double v;
  if (l.velocity_m_per_s >= 0) {
    v = y[l.velocity_m_per_s];
    dydt[l.velocity_m_per_s] = (active - friction_N) * inverse_mass_per_kg_;
  } else {
    v = (active - friction_N) * inverse_ceq_;
  }
  dydt[l.position_m] = v;
  signal_chain_rates_on(l, at, y, v, l.load_pressure_Pa >= 0 ? y[l.load_pressure_Pa] : 0.0, dydt);
}

inline void Actuator::rates(Instant at, const double* y, double friction_N, double* dydt) const {
  rates_on(layout_, at, y, friction_N, dydt);
}

}  // namespace frictionlab
