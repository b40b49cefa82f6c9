#include "frictionlab/figure3.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "frictionlab/parameter_table.hpp"
#include "csv_number.hpp"

namespace frictionlab {
namespace {

double position_at(const Figure3Curve& c, std::size_t row) {
  return c.outcome.trajectory.rows.at(row).state.at(c.outcome.trajectory.layout.position_index);
}

}  // namespace

StaticErrorBounds static_error_bounds(const ActuatorParameters& p) {
  const double K = p.piston_area_m2 * p.flow_gain_m2_per_s * p.servovalve_gain_m_per_A * p.amplifier_gain_A_per_m /
                   pressure_flow_coefficient(p);
  const double kL = p.load_stiffness_N_per_m;
  const double load_at_command = p.load_force_N + kL * p.command_step_m;
  return {K, (load_at_command + p.dynamic_friction_N) / (K + kL), (load_at_command - p.static_friction_N) / (K + kL),
          (load_at_command + p.static_friction_N) / (K + kL)};
}

namespace {
// A method without a first-order form (it needs the speed as a state) draws the masses only.
std::size_t curves_per_set(const Figure3Spec& spec, const std::string& method) {
  return spec.masses_kg.size() + (method_info(method).runs_first_order ? 1 : 0);
}
}  // namespace

std::size_t figure3_curve_count(const Figure3Spec& spec) {
  return curves_per_set(spec, spec.method) +
         (spec.overlay_method.empty() ? 0 : spec.overlay_steps_s.size() * curves_per_set(spec, spec.overlay_method));
}

void check_figure3_inputs(const ActuatorParameters& p) {
  if (p.command_shape != CommandShape::step)
    throw InputError(std::string("figure3: command_shape = ") + to_string(p.command_shape) +
                     "; Figure 3 is a step response (allowed: step); other inputs run with 'frictionlab scenarios'");
  if (p.load_shape != LoadShape::constant)
    throw InputError(std::string("figure3: load_shape = ") + to_string(p.load_shape) +
                     "; Figure 3's static errors assume a constant load (allowed: constant)");
}

std::vector<Figure3Curve> run_figure3(const Figure3Spec& spec,
                                      const std::function<void(const Figure3Curve&)>& on_curve) {
  check_figure3_inputs(spec.parameters);
  std::vector<double> masses;
  for (const auto& text : spec.masses_kg) masses.push_back(parse_number("--masses", text));

  // Build every curve's run first, so that bad input fails before any work.
  std::vector<Figure3Curve> curves;
  auto add_set = [&](const std::string& prefix, const std::string& method, const StrategySettings& settings,
                     bool overlay) {
    RunSpec first;
    first.actuator = spec.parameters;
    first.model = JackModel::first_order;
    first.method = method;
    first.settings = settings;
    first.dt_out_s = spec.dt_out_s;
    if (method_info(method).runs_first_order) curves.push_back({prefix + "first_order", first, overlay, RunOutcome{}});
    for (std::size_t i = 0; i < masses.size(); ++i) {
      RunSpec second = first;
      second.model = JackModel::second_order;
      second.actuator.jack_mass_kg = masses[i];
      curves.push_back({prefix + "mass_" + spec.masses_kg[i] + "kg", second, overlay, RunOutcome{}});
    }
  };
  add_set("", spec.method, spec.settings, false);
  if (!spec.overlay_method.empty()) {
    // The overlay's ladder sets its accuracy knob: fixed steps, or tolerances for an adaptive method.
    const AccuracyKnob& knob = method_info(spec.overlay_method).accuracy;
    for (double value : spec.overlay_steps_s) {
      StrategySettings s = spec.settings;
      if (knob.name == "step_s") s.step_s = value;
      else s.rtol = value, s.atol = default_atol_fraction(value);  // as --rtol alone sets it
      add_set("overlay_" + knob.label + number_text(value) + "_", spec.overlay_method, s, true);
    }
  }
  std::vector<std::unique_ptr<FrictionSystem>> systems;
  std::vector<std::unique_ptr<Strategy>> strategies;
  for (auto& c : curves) {
    systems.push_back(make_system(c.spec));
    strategies.push_back(make_strategy(c.spec.method, c.spec.settings));
  }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    curves[i].outcome = execute(curves[i].spec, *systems[i], *strategies[i]);
    if (on_curve) on_curve(curves[i]);
  }
  return curves;
}

void write_figure3_csv(std::ostream& out, const std::vector<Figure3Curve>& curves) {
  out << "t_s";
  for (const auto& c : curves) out << ',' << c.column;
  out << '\n';
  const auto& grid = curves.front().outcome.trajectory.rows;
  for (std::size_t row = 0; row < grid.size(); ++row) {
    put_number(out, grid[row].t_s);
    for (const auto& c : curves) {
      out << ',';
      put_number(out, position_at(c, row));
    }
    out << '\n';
  }
}

void write_figure3_traces_csv(std::ostream& out, const std::vector<Figure3Curve>& curves) {
  out << "curve,t_s,x_m,v_m_per_s,mode,friction_N\n";
  for (const auto& c : curves) {
    for (std::size_t row = 0; row < c.outcome.trajectory.rows.size(); ++row) {
      const auto& r = c.outcome.trajectory.rows[row];
      out << c.column << ',';
      put_number(out, r.t_s);
      out << ',';
      put_number(out, position_at(c, row));
      out << ',';
      put_number(out, r.velocity_m_per_s);
      out << ',' << to_string(r.mode) << ',';
      put_number(out, r.friction_N);
      out << '\n';
    }
  }
}


}  // namespace frictionlab
