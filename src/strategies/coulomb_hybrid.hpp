// Coulomb friction as a hybrid system (docs/model.md section 2): the modes, the
// guards (root functions) of each mode, and what happens when a guard fires.
// The client of the event loop that event-cvode (ODE form) and event-ida (DAE
// form) share.
//
// Event semantics
// - Guards and directions. Slip forward: the slip speed v - v_surface falls
//   through 0 (second order) or FA - FDJ falls through 0 (first order: the
//   algebraic speed reaches 0); the position rises through +stroke. Slip
//   backward: the mirror images (rising, falling through -stroke). Stuck: FA - FSJ
//   rises through 0 (break away forward), FA + FSJ falls through 0 (backward).
//   Stuck at a stop: only the guard that pulls away from the stop. Kinks (current
//   saturation) are located in both directions in every mode and change nothing
//   but the integration segment.
// - A guard that is exactly zero where a mode starts is not an event by itself
//   (a reversal starts with v = 0, a slip after a break-away with FSJ = FDJ
//   with FA = FDJ): the mode does not re-fire at its own start. But if the
//   guard then leaves zero in its firing direction, it fires at once (FSJ = 0,
//   or FA = FSJ exactly at a restart: the contact lets go). The event loop
//   implements this (event_loop.hpp).
// - At an event the solver stops at the located time t*; the state there is the
//   left limit (the interpolated solution). The reset (v := v_surface, the
//   position clamped onto the stop) and the new mode give the right limit, from
//   which the solver restarts. The event log reports t*; trajectory samples at
//   t > t* belong to the new mode; a sample exactly at t* is the left limit.
// - The new mode is decided from the right limit: after the slip speed reaches
//   zero (or a stop is reached) the contact sticks if |FA| <= FSJ (or FA pushes
//   into the stop), else it slips in the direction of FA at once (a reversal
//   goes slip -> slip with no stuck phase).
#pragma once

#include <string>
#include <vector>

#include "event_loop.hpp"
#include "frictionlab/stroke_stops.hpp"
#include "frictionlab/system.hpp"

namespace frictionlab {

struct HybridMode {
  FrictionMode friction = FrictionMode::stuck;
  int stop_side = 0;  // +1 / -1: stuck against the upper / lower stop; 0 otherwise

  bool operator==(const HybridMode& o) const { return friction == o.friction && stop_side == o.stop_side; }
  bool operator!=(const HybridMode& o) const { return !(*this == o); }
};

std::string to_string(const HybridMode& mode);

enum class GuardKind { slip_stops, reaches_stop, breaks_away, kink };

struct Guard {
  GuardKind kind;
  int direction;  // SUNDIALS root direction: +1 rising only, -1 falling only, 0 both
  int sign;       // the motion direction the guard concerns (+1 forward, -1 backward)
};

// The Coulomb modes of a FrictionSystem as a HybridProblem. With a DaeSystem
// the problem has a DAE form (its residual, algebraic mask and iteration
// matrix); without one, the ODE form y' - f.
class CoulombHybrid : public HybridProblem {
 public:
  explicit CoulombHybrid(const FrictionSystem& system, const DaeSystem* dae = nullptr);

  std::size_t size() const override { return system_.state_size(); }
  void rhs(double t, const double* y, double* dydt) override;
  void residual(double t, const double* y, const double* yp, double* r) override;
  void differential_mask(double* id) const override;
  bool has_iteration_matrix() const override { return has_iteration_matrix_; }
  bool iteration_matrix(double t, const double* y, double cj, double* matrix) override;
  void roots(double t, const double* y, double* g) override;

  void set_input_segment(int segment) override { segment_ = segment; }
  void start(double t, double* y) override;
  const std::vector<int>& guard_directions() const override { return directions_; }
  int guard_priority(std::size_t guard) const override;
  Jump fire(std::size_t guard, double t, double* y) override;
  View view(double t, const double* y) const override;
  void view_block(const double* t, const double* states, std::size_t count, View* views) const override;
  std::string configuration_name() const override { return to_string(mode_); }

  // The mode of the initial state (slip if the slip speed is non-zero).
  HybridMode initial_mode(Instant at, const double* y) const;
  // The friction force the mode applies: +-FDJ in slip, FA while stuck (so the
  // contact's speed stays the surface speed).
  double friction_force(const HybridMode& mode, Instant at, const double* y) const;
  // The contact's speed in the mode (the state for second order, algebraic for first).
  double velocity(const HybridMode& mode, Instant at, const double* y) const;

 private:
  void enter(const HybridMode& mode);
  HybridMode mode_at_rest(Instant at, const double* y, int stop_side) const;
  Instant at(double t) const { return {t, segment_}; }
  // view() where the speed or the friction force is computed from the state.
  [[gnu::noinline]] View view_computed(double t, const double* y) const;

  const FrictionSystem& system_;
  const DaeSystem* dae_;
  CoulombFriction coulomb_;
  bool second_order_;
  StrokeStops stops_;
  std::size_t iv_;
  bool has_iteration_matrix_ = false;

  HybridMode mode_;
  std::vector<Guard> guards_;  // of the mode
  std::vector<int> directions_;
  int segment_ = 0;
};

// An event-driven method: the Coulomb hybrid system of the system (its ODE
// form, or its DAE form for a DAE integrator) on the integrator make builds.
class CoulombEventStrategy : public Strategy {
 public:
  enum class Form { ode, dae };
  using IntegratorMaker = std::unique_ptr<Integrator> (*)(IntegrableProblem&, const IntegratorSettings&);
  CoulombEventStrategy(std::string name, const StrategySettings& settings, IntegratorMaker make, Form form)
      : name_(std::move(name)), settings_(settings), make_(make), form_(form) {}
  std::string name() const override { return name_; }
  RunResult run(const FrictionSystem& system, Observer& observer) const override;

 private:
  std::string name_;
  StrategySettings settings_;
  IntegratorMaker make_;
  Form form_;
};

}  // namespace frictionlab
