// The actuator as the fixed-step loop sees it: its equations
// (src/model/actuator_kernel.hpp) inlined into the loop, on a layout known at
// compile time where the inputs are held and the flow law linear (the loop's
// state then stays in registers), else on the actuator's own layout. Either
// way the arithmetic is the actuator's own, in the same order: the
// trajectories are the same bit for bit as through its virtual interface.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "actuator_kernel.hpp"
#include "frictionlab/actuator.hpp"

namespace frictionlab {

template <class Layout>
class ActuatorOnLayout {
 public:
  // The loop keeps a state of this many values in fixed-size local arrays
  // (0: the size is known at run time only).
  static constexpr std::size_t constant_state_size = [] {
    if constexpr (IsConstantActuatorLayout<Layout>::value) return static_cast<std::size_t>(Layout::size);
    else return std::size_t{0};
  }();

  ActuatorOnLayout(const Actuator& actuator, const Layout& layout)
      : actuator_(actuator), kernel_(actuator), layout_(layout) {}
  // For what takes any system (the stability bound, the input corners, a
  // Jacobian by differences).
  operator const FrictionSystem&() const { return actuator_; }

  std::size_t state_size() const { return static_cast<std::size_t>(layout_.size); }
  bool has_inertia() const { return layout_.velocity_m_per_s >= 0; }
  std::size_t position_index() const { return static_cast<std::size_t>(layout_.position_m); }
  std::size_t velocity_index() const { return static_cast<std::size_t>(layout_.velocity_m_per_s); }
  static constexpr double surface_velocity_m_per_s() { return 0.0; }  // the jack's body does not move

  StateLayout state_layout() const { return actuator_.state_layout(); }
  std::vector<double> state_scales() const { return actuator_.state_scales(); }
  void initial_state(double* y) const { actuator_.initial_state(y); }
  double t_end_s() const { return actuator_.t_end_s(); }
  std::vector<double> input_discontinuities_s() const { return actuator_.input_discontinuities_s(); }
  double mass_kg() const { return actuator_.mass_kg(); }
  CoulombFriction friction() const { return actuator_.friction(); }
  double stroke_limit_m() const { return actuator_.stroke_limit_m(); }

  [[gnu::always_inline]] double active_force_N(Instant at, const double* y) const {
    return kernel_.active_force_N(layout_, at, y);
  }
  [[gnu::always_inline]] void rates(Instant at, const double* y, double friction_N, double* dydt) const {
    kernel_.rates(layout_, at, y, friction_N, dydt);
  }
  bool rates_jacobian(Instant at, const double* y, double* jacobian_column_major) const {
    return actuator_.rates_jacobian(at, y, jacobian_column_major);
  }

 private:
  const Actuator& actuator_;
  ActuatorKernel kernel_;
  Layout layout_;
};

// Calls run(system) with the actuator on its own layout as a constant one
// where its inputs are held and its flow law linear, else on its own layout
// read at run time. SecondOrderOnly: the caller never runs the first-order jack (its
// layouts are not compiled; such an actuator is refused).
template <bool SecondOrderOnly = false, class Run>
auto with_constant_layout(const Actuator& actuator, Run&& run) {
  const ActuatorLayout& l = actuator.layout();
  if (!ActuatorKernel(actuator).held_inputs_linear_flow()) return run(ActuatorOnLayout<ActuatorLayout>(actuator, l));
  const bool integral = l.error_integral_m_s >= 0, second_order = l.velocity_m_per_s >= 0,
             compressible = l.load_pressure_Pa >= 0;
  auto on = [&](auto layout) {
    using Layout = decltype(layout);
    if (Layout::spool_m != l.spool_m || Layout::spool_velocity_m_per_s != l.spool_velocity_m_per_s ||
        Layout::error_integral_m_s != l.error_integral_m_s || Layout::position_m != l.position_m ||
        Layout::velocity_m_per_s != l.velocity_m_per_s || Layout::load_pressure_Pa != l.load_pressure_Pa ||
        Layout::size != l.size)
      throw std::logic_error("the actuator's layout is not the constant layout of its states");
    return run(ActuatorOnLayout<Layout>(actuator, layout));
  };
  if (second_order) {
    if (integral) {
      if (compressible) return on(ConstantActuatorLayout<true, true, true>{});
      return on(ConstantActuatorLayout<true, true, false>{});
    }
    if (compressible) return on(ConstantActuatorLayout<false, true, true>{});
    return on(ConstantActuatorLayout<false, true, false>{});
  }
  // (The first-order jack has incompressible oil: the model refuses the rest.)
  if constexpr (SecondOrderOnly) {
    throw std::logic_error("a second-order-only caller was given the first-order jack");
  } else {
    if (compressible) throw std::logic_error("a first-order jack with compressible oil");
    if (integral) return on(ConstantActuatorLayout<true, false, false>{});
    return on(ConstantActuatorLayout<false, false, false>{});
  }
}

}  // namespace frictionlab
