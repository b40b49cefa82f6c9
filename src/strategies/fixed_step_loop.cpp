#include "fixed_step_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "frictionlab/linearisation.hpp"
#include "frictionlab/parameters.hpp"
#include "frictionlab/solver_error.hpp"

namespace frictionlab {
namespace fixed_step {

const char* transition_cause(FrictionMode from, bool stopped_at_stroke_end) {
  if (stopped_at_stroke_end) return StrokeStops::cause;
  return from == FrictionMode::stuck ? "breakaway" : "velocity_zero";
}

StabilityWarning stability_warning(const FrictionSystem& system, double step_s) {
  std::vector<double> y(system.state_size());
  system.initial_state(y.data());
  const Eigen::MatrixXd jacobian = slip_jacobian(system, {0.0, 0}, y.data());
  const StepBound bound = explicit_euler_step_bound(jacobian);
  std::ostringstream s;
  s.precision(4);
  if (!(step_s > bound.max_step_s)) {
    // Within the bound of the decaying modes, an undamped one still grows:
    // said where it grows by more than 1 % over the run.
    const StepGrowth growth = explicit_euler_growth_of_undamped_modes(jacobian, step_s);
    if (!(growth.per_s * system.t_end_s() > std::log(1.01))) return {};
    s << "step_s = " << step_s << ": forward Euler grows the undamped slip mode (eigenvalue "
      << growth.eigenvalue.real() << (growth.eigenvalue.imag() < 0 ? "" : "+") << growth.eigenvalue.imag()
      << "i) by " << growth.per_s << " per second, a factor " << std::exp(growth.per_s * system.t_end_s())
      << " over t_end_s = " << system.t_end_s()
      << " s, at any step (a smaller step slows it): the result may be an artefact";
    return {s.str(), false};
  }
  s << "step_s = " << step_s << " exceeds the forward-Euler stability bound " << bound.max_step_s
    << " s of the slip-mode linearisation (eigenvalue " << bound.limiting_eigenvalue.real()
    << (bound.limiting_eigenvalue.imag() < 0 ? "" : "+") << bound.limiting_eigenvalue.imag() << "i";
  if (system.has_inertia() && system.equivalent_damping_N_s_per_m() > 0)
    s << "; about 2M/Ceq = " << 2.0 * system.mass_kg() / system.equivalent_damping_N_s_per_m() << " s";
  s << "): the run follows the paper's algorithm regardless and its result may be an artefact";
  return {s.str(), true};
}

std::vector<long> corner_steps(const FrictionSystem& system, double step_s, double steps_needed) {
  // An input corner applies from the first step at or after it; one after
  // t_end_s never does.
  std::vector<double> corners = system.input_discontinuities_s();
  std::sort(corners.begin(), corners.end());
  std::vector<long> jump_steps;
  for (double tau : corners)
    if (tau <= system.t_end_s())
      jump_steps.push_back(static_cast<long>(std::max(0.0, std::min(std::ceil(tau / step_s - 1e-9), steps_needed))));
  return jump_steps;
}

SolverError non_finite_state(const StateLayout& layout, std::size_t i, double t_s, double value,
                             bool beyond_stability_bound) {
  std::ostringstream s;
  s.precision(9);
  s << "non-finite state at t = " << t_s << " s: " << layout.names[i] << " = " << value
    << (beyond_stability_bound ? " (the step exceeds the scheme's stability bound: it diverged)" : "");
  return SolverError(s.str(), beyond_stability_bound ? SolverError::Kind::diverged : SolverError::Kind::solver_failure);
}

}  // namespace fixed_step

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

}  // namespace frictionlab
