// The baselines' plant: the Figure 3 actuator (step command, linear flow law,
// incompressible oil, constant load, second-order jack, proportional
// controller) written out flat, with no virtual call, no state layout and no
// input signal object. It is what a careful hand-written program would run, so
// every library method is measured against it in one benchmark run.
#pragma once

#include <algorithm>
#include <vector>

#include "frictionlab/parameters.hpp"

namespace frictionlab::baseline {

// State: spool_m, spool_velocity_m_per_s, x_m, v_m_per_s.
struct BareActuator {
  double amplifier_gain_A_per_m, current_limit_A, servovalve_gain_m_per_A, natural_frequency_rad_s, damping;
  double flow_gain_m2_per_s, pressure_flow_coefficient, piston_area_m2, mass_kg, viscous_N_s_per_m;
  double static_friction_N, dynamic_friction_N, stroke_m, load_N, step_m, step_time_s, t_end_s;
  // Scales of the four states, for absolute tolerances (as the library's).
  double scales[4];
  // Multiplied by, as the library's actuator does: a division on the step's
  // chain of dependent operations costs four products' latency.
  double inverse_pressure_flow_coefficient = 1.0 / pressure_flow_coefficient, inverse_mass_per_kg = 1.0 / mass_kg;

  explicit BareActuator(const ActuatorParameters& p)
      : amplifier_gain_A_per_m(p.amplifier_gain_A_per_m),
        current_limit_A(p.current_limit_A),
        servovalve_gain_m_per_A(p.servovalve_gain_m_per_A),
        natural_frequency_rad_s(p.servovalve_natural_frequency_rad_s),
        damping(p.servovalve_damping),
        flow_gain_m2_per_s(p.flow_gain_m2_per_s),
        pressure_flow_coefficient(frictionlab::pressure_flow_coefficient(p)),
        piston_area_m2(p.piston_area_m2),
        mass_kg(p.jack_mass_kg),
        viscous_N_s_per_m(p.viscous_coefficient_N_s_per_m),
        static_friction_N(p.static_friction_N),
        dynamic_friction_N(p.dynamic_friction_N),
        stroke_m(p.stroke_limit_m),
        load_N(p.load_force_N),
        step_m(p.command_step_m),
        step_time_s(p.command_time_s),
        t_end_s(p.t_end_s),
        scales{p.spool_max_m, p.spool_max_m * p.servovalve_natural_frequency_rad_s, p.stroke_limit_m,
               p.flow_gain_m2_per_s * p.spool_max_m / p.piston_area_m2} {}

  double unsaturated_current_A(double command_m, const double* y) const {
    return amplifier_gain_A_per_m * (command_m - y[2]);
  }
  double active_force_N(const double* y) const {
    const double pressure = (flow_gain_m2_per_s * y[0] - piston_area_m2 * y[3]) * inverse_pressure_flow_coefficient;
    return piston_area_m2 * pressure - load_N - viscous_N_s_per_m * y[3];
  }
  // Rates with the friction force applied; active is active_force_N(y).
  void rates(double command_m, const double* y, double active, double friction_N, double* dydt) const {
    const double current = std::clamp(unsaturated_current_A(command_m, y), -current_limit_A, current_limit_A);
    const double w = natural_frequency_rad_s;
    dydt[0] = y[1];
    dydt[1] = w * w * (servovalve_gain_m_per_A * current - y[0]) - 2.0 * damping * w * y[1];
    dydt[2] = y[3];
    dydt[3] = (active - friction_N) * inverse_mass_per_kg;
  }
};

// The paper's fixed-step scheme (forward Euler, the friction block, Borello's
// reset, the stroke clamp) as one loop; returns the final state.
std::vector<double> bare_borello_fixed(const BareActuator& plant, double step_s, long& steps);
// The same loop as a loop over a system configured at run time is written:
// the state in memory, found through a run-time layout, and the right-hand
// side out of line. What it costs beyond the bare loop is what that pays; the
// library's loop no longer does on the actuator, whose layout it compiles in
// (src/strategies/actuator_on_layout.hpp, docs/performance.md).
std::vector<double> bare_borello_fixed_through_memory(const BareActuator& plant, double step_s, long& steps);

// The Coulomb hybrid model on CVODE in its normal mode, returning at each
// output time: the same modes, guards (slip speed, stroke ends, break-away,
// current saturation), tolerances and step limit as event-cvode. Writes
// (t, state) rows into out; returns the number of events.
struct BareCvodeCounts {
  long steps = 0, rhs_evals = 0, root_evals = 0, events = 0;
};
BareCvodeCounts bare_cvode_loop(const BareActuator& plant, double rtol, double atol_fraction,
                                const std::vector<double>& output_times, std::vector<double>& out);

}  // namespace frictionlab::baseline
