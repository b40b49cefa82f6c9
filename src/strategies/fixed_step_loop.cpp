#include "fixed_step_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "frictionlab/linearisation.hpp"
#include "frictionlab/parameters.hpp"
#include "frictionlab/solver_error.hpp"

namespace frictionlab {
namespace {

const char* transition_cause(FrictionMode from, bool stopped_at_stroke_end) {
  if (stopped_at_stroke_end) return "end_stop";
  return from == FrictionMode::stuck ? "breakaway" : "velocity_zero";
}

std::string stability_warning(const FrictionSystem& system, double step_s) {
  std::vector<double> y(system.state_size());
  system.initial_state(y.data());
  const StepBound bound = explicit_euler_step_bound(slip_jacobian(system, {0.0, 0}, y.data()));
  if (!(step_s > bound.max_step_s)) return "";
  std::ostringstream s;
  s.precision(4);
  s << "step_s = " << step_s << " exceeds the forward-Euler stability bound " << bound.max_step_s
    << " s of the slip-mode linearisation (eigenvalue " << bound.limiting_eigenvalue.real()
    << (bound.limiting_eigenvalue.imag() < 0 ? "" : "+") << bound.limiting_eigenvalue.imag() << "i";
  if (system.has_inertia() && system.equivalent_damping_N_s_per_m() > 0)
    s << "; about 2M/Ceq = " << 2.0 * system.mass_kg() / system.equivalent_damping_N_s_per_m() << " s";
  s << "): the run follows the paper's algorithm regardless and its result may be an artefact";
  return s.str();
}

}  // namespace

void FixedStepScheme::advance(const FrictionSystem&, Instant, double h, const double* y, const double* dydt,
                              FrictionDecision&, double* y_next, long&) {
  forward_euler(size_, h, y, dydt, y_next);
}

double fixed_step_count(double t_end_s, double step_s, double max_work_steps) {
  const double steps = std::ceil(t_end_s / step_s - 1e-9);
  if (!(steps <= std::min(max_work_steps, 1e15))) {
    std::ostringstream s;
    s << "--step-s = " << step_s << " needs " << steps << " steps over t_end_s = " << t_end_s
      << " s; allowed: at most --max-work-steps = " << max_work_steps << " (raise it to run this, up to 1e15)";
    throw InputError(s.str());
  }
  return steps;
}

RunResult run_fixed_step(const FrictionSystem& system, FixedStepScheme& scheme, double step_s, Observer& observer,
                         double max_work_steps) {
  StateLayout layout = system.state_layout();
  const std::vector<std::string> owned = scheme.owned_state_names();
  layout.names.insert(layout.names.end(), owned.begin(), owned.end());
  observer.begin(layout);
  RunResult result;
  if (auto warning = scheme.explicit_update() ? stability_warning(system, step_s) : ""; !warning.empty()) {
    result.warnings.push_back(warning);
    result.beyond_stability_bound = true;
  }

  const bool second_order = system.has_inertia();
  const std::size_t n = layout.names.size();
  scheme.size_ = n;
  const std::size_t ix = system.position_index();
  const std::size_t iv = system.velocity_index();
  const double stroke = system.stroke_limit_m();
  const double h = step_s;
  const double t_end = system.t_end_s();
  const double steps_needed = fixed_step_count(t_end, h, max_work_steps);
  const long step_count = std::max(1L, static_cast<long>(steps_needed));

  // An input corner applies from the first step at or after it; one after
  // t_end_s never does.
  std::vector<double> corners = system.input_discontinuities_s();
  std::sort(corners.begin(), corners.end());
  std::vector<long> jump_steps;
  for (double tau : corners)
    if (tau <= t_end) jump_steps.push_back(static_cast<long>(std::max(0.0, std::min(std::ceil(tau / h - 1e-9), steps_needed))));
  std::size_t jumps_passed = 0;

  const std::vector<double>& wanted = observer.output_times();
  const bool every_step = wanted.empty();
  std::size_t next_output = 0;

  std::vector<double> y(n), y_next(n), dydt(n, 0.0), y_out(n);
  system.initial_state(y.data());
  scheme.initial_owned_state(y.data() + system.state_size());
  bool at_stop = false;
  FrictionMode previous_mode = FrictionMode::stuck;  // overwritten at k = 0

  for (long k = 0; k <= step_count; ++k) {
    const double t = k == step_count ? t_end : static_cast<double>(k) * h;
    while (jumps_passed < jump_steps.size() && k >= jump_steps[jumps_passed]) ++jumps_passed;
    const Instant at{t, static_cast<int>(jumps_passed)};

    FrictionDecision decision = scheme.decide(system, at, y.data(), at_stop, dydt.data(), result.stats.rhs_evals);

    // The mode at t = 0 is the initial condition, not an event.
    auto log_mode_change = [&] {
      if (k > 0 && decision.mode != previous_mode) {
        const bool stopped_at_stroke_end = at_stop && decision.mode == FrictionMode::stuck;
        observer.on_event({t, previous_mode, decision.mode, transition_cause(previous_mode, stopped_at_stroke_end)});
        ++result.stats.events;
      }
      previous_mode = decision.mode;
    };

    if (k == step_count) {
      log_mode_change();
      if (every_step || next_output < wanted.size())
        observer.record({t, y.data(), n, decision.velocity_m_per_s, decision.mode, decision.friction_N});
      result.final_state = y;
      result.final_velocity_m_per_s = decision.velocity_m_per_s;
      result.final_mode = decision.mode;
      break;
    }

    const double t_next = k + 1 == step_count ? t_end : static_cast<double>(k + 1) * h;
    const double hk = t_next - t;
    scheme.advance(system, at, hk, y.data(), dydt.data(), decision, y_next.data(), result.stats.rhs_evals);
    log_mode_change();  // after the update, which an implicit scheme may revise the decision in

    at_stop = std::abs(y_next[ix]) >= stroke;
    bool clamped_into_stop = false;
    if (at_stop) {
      const double side = sgn(y_next[ix]);
      y_next[ix] = side * stroke;
      if (second_order && y_next[iv] * side > 0.0) y_next[iv] = 0.0;
      clamped_into_stop = decision.velocity_m_per_s * side > 0.0;
    }
    scheme.end_step(decision, clamped_into_stop);
    // A non-finite state is a failure, never a result (beyond the bound: the scheme diverged).
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(y_next[i])) continue;
      std::ostringstream s;
      s.precision(9);
      s << "non-finite state at t = " << t_next << " s: " << layout.names[i] << " = " << y_next[i]
        << (result.beyond_stability_bound ? " (the step exceeds the scheme's stability bound: it diverged)" : "");
      throw SolverError(s.str(), result.beyond_stability_bound ? SolverError::Kind::diverged
                                                               : SolverError::Kind::solver_failure);
    }

    if (every_step) {
      observer.record({t, y.data(), n, decision.velocity_m_per_s, decision.mode, decision.friction_N});
    } else {
      // The scheme's own interpolant: states move linearly across a step; the
      // first-order speed and the friction force are constant over it.
      for (; next_output < wanted.size() && wanted[next_output] < t_next; ++next_output) {
        const double theta = (wanted[next_output] - t) / hk;
        for (std::size_t i = 0; i < n; ++i) y_out[i] = y[i] + theta * (y_next[i] - y[i]);
        const double v_out = second_order ? y_out[iv] : decision.velocity_m_per_s;
        observer.record({wanted[next_output], y_out.data(), n, v_out, decision.mode, decision.friction_N});
      }
    }
    y.swap(y_next);
    ++result.stats.steps;
  }
  return result;
}

}  // namespace frictionlab
