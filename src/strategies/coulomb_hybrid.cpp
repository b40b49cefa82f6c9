#include "coulomb_hybrid.hpp"

#include <algorithm>
#include <cmath>

namespace frictionlab {

std::string to_string(const HybridMode& mode) {
  std::string text = to_string(mode.friction);
  if (mode.stop_side > 0) text += " at the upper stop";
  if (mode.stop_side < 0) text += " at the lower stop";
  return text;
}

CoulombHybrid::CoulombHybrid(const FrictionSystem& system, const DaeSystem* dae)
    : system_(system),
      dae_(dae),
      coulomb_(system.friction()),
      second_order_(system.has_inertia()),
      stops_(system),
      iv_(system.velocity_index()) {
  if (dae_) {
    // Whether the system gives its iteration matrix analytically, asked once at the initial state.
    const std::size_t n = system.state_size();
    std::vector<double> y0(n), probe(n * n);
    system.initial_state(y0.data());
    has_iteration_matrix_ = dae_->residual_jacobian({0.0, 0}, y0.data(), 1.0, false, probe.data());
  }
}

// The smooth equations of the current mode.

void CoulombHybrid::rhs(double t, const double* y, double* dydt) {
  system_.rates(at(t), y, friction_force(mode_, at(t), y), dydt);
}

void CoulombHybrid::residual(double t, const double* y, const double* yp, double* r) {
  if (!dae_) return IntegrableProblem::residual(t, y, yp, r);
  dae_->residual(at(t), y, yp, friction_force(mode_, at(t), y), mode_.friction == FrictionMode::stuck, r);
}

void CoulombHybrid::differential_mask(double* id) const {
  if (!dae_) return IntegrableProblem::differential_mask(id);
  dae_->differential_mask(mode_.friction == FrictionMode::stuck, id);
}

bool CoulombHybrid::iteration_matrix(double t, const double* y, double cj, double* matrix) {
  return dae_ && dae_->residual_jacobian(at(t), y, cj, mode_.friction == FrictionMode::stuck, matrix);
}

// Modes, guards and resets.

HybridMode CoulombHybrid::mode_at_rest(Instant when, const double* y, int stop_side) const {
  const double active = system_.active_force_N(when, y);
  // (Against a stop, only a pull away beyond FSJ moves the contact.)
  if (coulomb_.holds_at_rest(active, stop_side)) return {FrictionMode::stuck, stop_side};
  return {slip_mode_for(active), 0};
}

HybridMode CoulombHybrid::initial_mode(Instant when, const double* y) const {
  if (second_order_) {
    const double slip = y[iv_] - system_.surface_velocity_m_per_s();
    if (slip != 0.0) return {slip_mode_for(slip), 0};
  }
  return mode_at_rest(when, y, stops_.side_of(y));
}

void CoulombHybrid::start(double t, double* y) {
  system_.initial_state(y);
  enter(initial_mode(at(t), y));
}

void CoulombHybrid::enter(const HybridMode& mode) {
  mode_ = mode;
  guards_.clear();
  switch (mode.friction) {
    case FrictionMode::slip_forward:
      guards_.push_back({GuardKind::slip_stops, -1, +1});
      if (stops_.exist()) guards_.push_back({GuardKind::reaches_stop, +1, +1});
      break;
    case FrictionMode::slip_backward:
      guards_.push_back({GuardKind::slip_stops, +1, -1});
      if (stops_.exist()) guards_.push_back({GuardKind::reaches_stop, -1, -1});
      break;
    case FrictionMode::stuck:
      if (mode.stop_side <= 0) guards_.push_back({GuardKind::breaks_away, +1, +1});
      if (mode.stop_side >= 0) guards_.push_back({GuardKind::breaks_away, -1, -1});
      break;
  }
  for (std::size_t k = 0; k < system_.kink_count(); ++k) guards_.push_back({GuardKind::kink, 0, 0});
  directions_.clear();
  for (const Guard& g : guards_) directions_.push_back(g.direction);
}

// When several guards fire at one instant, the one with the largest physical
// consequence wins: a stop over a speed zero over a break-away over a kink.
int CoulombHybrid::guard_priority(std::size_t guard) const {
  switch (guards_.at(guard).kind) {
    case GuardKind::reaches_stop: return 3;
    case GuardKind::slip_stops: return 2;
    case GuardKind::breaks_away: return 1;
    case GuardKind::kink: return 0;
  }
  return 0;
}

double CoulombHybrid::friction_force(const HybridMode& mode, Instant when, const double* y) const {
  if (mode.friction == FrictionMode::stuck) return system_.active_force_N(when, y);
  return coulomb_.slip_force(mode.friction);
}

double CoulombHybrid::velocity(const HybridMode& mode, Instant when, const double* y) const {
  if (second_order_) return y[iv_];
  if (mode.friction == FrictionMode::stuck) return system_.surface_velocity_m_per_s();
  return (system_.active_force_N(when, y) - coulomb_.slip_force(mode.friction)) /
         system_.equivalent_damping_N_s_per_m();
}

HybridProblem::View CoulombHybrid::view(double t, const double* y) const {
  // Every sample of the grid asks it: sliding on the second-order jack, the
  // commonest case, is two loads. The other cases are out of line, so that
  // this one does not pay their register saves.
  if (second_order_ && mode_.friction != FrictionMode::stuck)
    return {y[iv_], mode_.friction, coulomb_.slip_force(mode_.friction)};
  return view_computed(t, y);
}

HybridProblem::View CoulombHybrid::view_computed(double t, const double* y) const {
  const Instant when = at(t);
  return {velocity(mode_, when, y), mode_.friction, friction_force(mode_, when, y)};
}

// The same as view() at each sample, the mode's case chosen once for the block.
void CoulombHybrid::view_block(const double* t, const double* states, std::size_t count, View* views) const {
  const std::size_t n = system_.state_size();
  const FrictionMode mode = mode_.friction;
  if (second_order_ && mode != FrictionMode::stuck) {
    const double slip_N = coulomb_.slip_force(mode);
    const double* speed = states + iv_;
    for (std::size_t i = 0; i < count; ++i) views[i] = {speed[i * n], mode, slip_N};
    return;
  }
  if (second_order_) {
    for (std::size_t i = 0; i < count; ++i) {
      const double* y = states + i * n;
      views[i] = {y[iv_], mode, system_.active_force_N(at(t[i]), y)};
    }
    return;
  }
  for (std::size_t i = 0; i < count; ++i) views[i] = view_computed(t[i], states + i * n);
}

void CoulombHybrid::roots(double t, const double* y, double* g) {
  const Instant when = at(t);
  const double friction_N = friction_force(mode_, when, y);
  const double active = mode_.friction == FrictionMode::stuck ? friction_N : system_.active_force_N(when, y);
  std::size_t k = 0;
  for (; k < guards_.size() && guards_[k].kind != GuardKind::kink; ++k) {
    const Guard& guard = guards_[k];
    switch (guard.kind) {
      case GuardKind::slip_stops:
        g[k] = second_order_ ? y[iv_] - system_.surface_velocity_m_per_s()
                             : active - guard.sign * coulomb_.dynamic_N;
        break;
      case GuardKind::reaches_stop: g[k] = stops_.reach_guard(guard.sign, y); break;
      case GuardKind::breaks_away: g[k] = active - guard.sign * coulomb_.static_N; break;
      case GuardKind::kink: break;
    }
  }
  if (k < guards_.size()) system_.kink_values(when, y, friction_N, g + k);
}

HybridProblem::Jump CoulombHybrid::fire(std::size_t index, double t, double* y) {
  const Guard guard = guards_.at(index);
  const Instant when = at(t);
  HybridMode next = mode_;
  const char* cause = "kink";
  switch (guard.kind) {
    case GuardKind::slip_stops:
      if (second_order_) y[iv_] = system_.surface_velocity_m_per_s();
      system_.make_consistent(when, y);
      next = mode_at_rest(when, y, 0);
      cause = "velocity_zero";
      break;
    case GuardKind::reaches_stop:
      stops_.land(guard.sign, when, y);
      next = mode_at_rest(when, y, guard.sign);
      cause = StrokeStops::cause;
      break;
    case GuardKind::breaks_away:
      next = {slip_mode_for(guard.sign), 0};
      cause = "breakaway";
      break;
    case GuardKind::kink: break;
  }
  const Jump jump{next != mode_, next.friction != mode_.friction, {t, mode_.friction, next.friction, cause}};
  enter(next);
  return jump;
}

RunResult CoulombEventStrategy::run(const FrictionSystem& system, Observer& observer) const {
  auto factory = [this](const FrictionSystem& integrated) -> IntegratorFactory {
    return [this, scales = integrated.state_scales()](IntegrableProblem& p) {
      return make_(p, integrator_settings(settings_, scales));
    };
  };
  if (form_ == Form::dae) {
    const std::unique_ptr<DaeSystem> dae = system.dae_form();
    CoulombHybrid problem(*dae, dae.get());
    return run_event_driven(problem, horizon_of(*dae), dae->state_layout(), factory(*dae), settings_, observer);
  }
  require_inertia(system, name_);
  CoulombHybrid problem(system);
  return run_event_driven(problem, horizon_of(system), system.state_layout(), factory(system), settings_, observer);
}

}  // namespace frictionlab
