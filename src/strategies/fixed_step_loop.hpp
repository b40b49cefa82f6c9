// The time loop every fixed-step friction scheme shares, with Simulink ode1
// semantics: input discontinuities applied from the first step at or after
// them, the last step shortened to land on t_end_s, the end-of-stroke clamp,
// the scheme's own linear interpolant on the output grid, the mode-change log
// and the explicit-stability warning. A scheme supplies its friction decision
// and, if it is not forward Euler, its own update.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "frictionlab/strategy.hpp"

namespace frictionlab {

// What a scheme decides at the start of a step.
struct FrictionDecision {
  double friction_N;
  double velocity_m_per_s;  // the contact's speed over the step
  FrictionMode mode;
};

class FixedStepScheme {
 public:
  virtual ~FixedStepScheme() = default;

  // States the scheme owns beyond the system's (a friction model's internal
  // state), appended to the state vector and reported like the others.
  virtual std::vector<std::string> owned_state_names() const { return {}; }
  virtual void initial_owned_state(double* /*owned*/) const {}

  // Decides the friction at the start of the step and leaves in dydt the rates
  // with it applied (the system's states first, then the owned ones); counts
  // its rates() calls in rhs_evals. at_stop: the position sits on a stroke end.
  virtual FrictionDecision decide(const FrictionSystem& system, Instant at, const double* y, bool at_stop,
                                  double* dydt, long& rhs_evals) = 0;
  // The state at the end of a step of length h (the last step is shorter),
  // before the stroke clamp. Forward Euler unless the scheme says otherwise; an
  // implicit scheme solves its own update here (linearisation.hpp gives the
  // system's local Jacobian) and may revise the decision it reports.
  virtual void advance(const FrictionSystem& system, Instant at, double h, const double* y, const double* dydt,
                       FrictionDecision& decision, double* y_next, long& rhs_evals);
  // Explicit schemes get the forward-Euler stability check (and its warning).
  virtual bool explicit_update() const { return true; }
  // After the clamp; clamped_into_stop: the step ended pressed onto a stop.
  virtual void end_step(const FrictionDecision& /*decision*/, bool /*clamped_into_stop*/) {}

 protected:
  static void forward_euler(std::size_t size, double h, const double* y, const double* dydt, double* y_next) {
    for (std::size_t i = 0; i < size; ++i) y_next[i] = y[i] + h * dydt[i];
  }
  std::size_t size_ = 0;  // the full state vector, set by the loop
  friend RunResult run_fixed_step(const FrictionSystem&, FixedStepScheme&, double, Observer&, double);
};

// A run needing more than max_work_steps steps is refused before it starts.
RunResult run_fixed_step(const FrictionSystem& system, FixedStepScheme& scheme, double step_s, Observer& observer,
                         double max_work_steps = 1e15);

// A fixed-step method: a fresh scheme per run on the shared loop.
class FixedStepStrategy : public Strategy {
 public:
  using SchemeFor = std::function<std::unique_ptr<FixedStepScheme>()>;
  // needs_speed_state: the scheme cannot run the first-order (degraded) jack.
  FixedStepStrategy(std::string name, const StrategySettings& settings, bool needs_speed_state, SchemeFor make)
      : name_(std::move(name)),
        step_s_(settings.step_s),
        max_work_steps_(settings.max_work_steps),
        needs_speed_state_(needs_speed_state),
        make_(std::move(make)) {}
  std::string name() const override { return name_; }
  RunResult run(const FrictionSystem& system, Observer& observer) const override {
    if (needs_speed_state_) require_speed_state(system, name_);
    else require_inertia(system, name_);
    const std::unique_ptr<FixedStepScheme> scheme = make_();
    return run_fixed_step(system, *scheme, step_s_, observer, max_work_steps_);
  }

 private:
  std::string name_;
  double step_s_;
  double max_work_steps_;
  bool needs_speed_state_;
  SchemeFor make_;
};

// A stuck contact at a stroke end pushed into the stop stays, whatever |FA|.
inline bool pinned_at_stop(bool at_stop, double active_force_N, double position_m) {
  return at_stop && active_force_N * position_m > 0.0;
}

}  // namespace frictionlab
