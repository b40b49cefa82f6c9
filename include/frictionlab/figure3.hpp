// The paper's Figure 3 experiment (docs/model.md section 5): a step command on
// the second-order jack at several masses and on the first-order degraded jack,
// with the converged event-driven curves of record and optional fixed-step
// overlays.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "frictionlab/run.hpp"

namespace frictionlab {

struct Figure3Spec {
  ActuatorParameters parameters;  // jack_mass_kg is overridden per curve
  std::vector<std::string> masses_kg = {"0.1", "1", "10", "100", "1000"};  // as written by the user
  std::string method = "event-cvode";
  StrategySettings settings = [] {
    StrategySettings s;
    s.rtol = 1e-10;
    s.atol = default_atol_fraction(s.rtol);
    return s;
  }();
  std::string overlay_method;        // empty: no overlay
  std::vector<double> overlay_steps_s;
  double dt_out_s = 1e-4;
};

struct Figure3Curve {
  std::string column;  // "first_order", "mass_0.1kg", "overlay_h1e-05_mass_0.1kg", ...
  RunSpec spec;
  bool overlay;
  RunOutcome outcome;
};

// Figure 3 is a step response under a constant load: throws InputError otherwise.
void check_figure3_inputs(const ActuatorParameters& p);

// Runs every curve; on_curve is called after each (for progress).
std::vector<Figure3Curve> run_figure3(const Figure3Spec& spec,
                                      const std::function<void(const Figure3Curve&)>& on_curve);
std::size_t figure3_curve_count(const Figure3Spec& spec);

// Wide CSV: t_s, then one position column per curve.
void write_figure3_csv(std::ostream& out, const std::vector<Figure3Curve>& curves);
// Long CSV of every curve's speed and mode: curve, t_s, x_m, v_m_per_s, mode.
void write_figure3_traces_csv(std::ostream& out, const std::vector<Figure3Curve>& curves);

// Static positioning error e = command - x at rest, from the loop gain (see
// docs/figure3.md). At rest the spool sits at Ksv Kp e (proportional control, no
// saturation), so the blocked force is K e with K = A GQ Ksv Kp / GP. Against the
// load FR = F_L + k_L x (x = c - e):
// - a jack creeping forward in slip approaches K e = FR + FDJ (speed -> 0 without
//   ever reaching it): e -> (F_L + k_L c + FDJ) / (K + k_L);
// - a stuck jack holds wherever |K e - FR| <= FSJ.
struct StaticErrorBounds {
  double loop_stiffness_N_per_m;  // K
  double creep_error_m;           // the limit of a forward creep
  double hold_error_min_m, hold_error_max_m;
};
StaticErrorBounds static_error_bounds(const ActuatorParameters& p);

}  // namespace frictionlab
