// The fixed-step loop runs the actuator on a layout known at compile time
// where its right-hand side has no call (held inputs, linear flow law), the
// actuator elsewhere with its equations inlined on its run-time layout, the
// oscillator as its own type, and any other system through FrictionSystem.
// They are the same arithmetic in the same order: a run through either gives
// the same trajectory, counters and events, bit for bit, on each of the six
// layouts the actuator has and on the oscillator.
#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "actuator_kernel.hpp"
#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "frictionlab/strategy.hpp"
#include "support.hpp"

using namespace frictionlab;

namespace {

// The same run, bit for bit: trajectory, counters and events.
void expect_identical_runs(const frictionlab::testing::Run& direct, const frictionlab::testing::Run& general) {
  EXPECT_EQ(direct.result.final_state, general.result.final_state);
  EXPECT_EQ(direct.result.stats.steps, general.result.stats.steps);
  EXPECT_EQ(direct.result.stats.rhs_evals, general.result.stats.rhs_evals);
  ASSERT_EQ(direct.trajectory.rows.size(), general.trajectory.rows.size());
  for (std::size_t r = 0; r < direct.trajectory.rows.size(); ++r) {
    const auto &a = direct.trajectory.rows[r], &b = general.trajectory.rows[r];
    ASSERT_EQ(a.state.size(), b.state.size());
    for (std::size_t i = 0; i < a.state.size(); ++i) ASSERT_EQ(a.state[i], b.state[i]) << "row " << r << " state " << i;
    ASSERT_EQ(a.friction_N, b.friction_N) << "row " << r;
    ASSERT_EQ(a.mode, b.mode) << "row " << r;
  }
  ASSERT_EQ(direct.trajectory.events.size(), general.trajectory.events.size());
  EXPECT_GT(direct.trajectory.events.size(), 0u);
  for (std::size_t k = 0; k < direct.trajectory.events.size(); ++k) {
    EXPECT_EQ(direct.trajectory.events[k].t_s, general.trajectory.events[k].t_s);
    EXPECT_EQ(direct.trajectory.events[k].cause, general.trajectory.events[k].cause);
  }
}

using Layout = std::tuple<bool, bool, bool>;  // integral term, second-order jack, compressible oil

class EveryLayout : public ::testing::TestWithParam<std::tuple<const char*, Layout>> {};

// The actuator with the states a layout has: the integral term, compressible oil.
ActuatorParameters with_states_of(const Layout& layout) {
  const auto& [integral, second_order, compressible] = layout;
  ActuatorParameters p;
  p.jack_mass_kg = 1.0;
  p.t_end_s = 0.05;
  if (integral) p.integral_gain_A_per_m_s = 200.0;
  if (compressible) p.bulk_modulus_Pa = 1e9;
  return p;
}

// The method on the actuator as the loop runs it, and through its interface:
// the same run bit for bit.
frictionlab::testing::Run expect_the_loop_runs_the_interfaces_arithmetic(const char* method, const Actuator& actuator,
                                                                          double step_s) {
  StrategySettings settings;
  settings.step_s = step_s;
  const auto strategy = make_strategy(method, settings);
  const auto direct = frictionlab::testing::run(*strategy, actuator, 1e-4);
  const auto general = frictionlab::testing::run(*strategy, frictionlab::testing::ThroughTheInterface(actuator), 1e-4);
  expect_identical_runs(direct, general);
  return direct;
}

TEST_P(EveryLayout, TheConstantLayoutRunsTheSameArithmeticAsTheRunTimeOne) {
  const auto& [method, layout] = GetParam();
  const auto& [integral, second_order, compressible] = layout;
  ActuatorParameters p = with_states_of(layout);
  p.load_force_N = 2000.0;  // a held load, so that the force balance has every term
  const Actuator actuator(p, second_order ? JackModel::second_order : JackModel::first_order);
  ASSERT_TRUE(ActuatorKernel(actuator).held_inputs_linear_flow());
  expect_the_loop_runs_the_interfaces_arithmetic(method, actuator, compressible ? 1e-7 : 1e-6);
}

// Every layout each scheme runs: the six the model has for borello-fixed (a
// first-order jack has incompressible oil), the four second-order ones for the
// schemes that need the jack's speed.
std::vector<std::tuple<const char*, Layout>> layouts_each_scheme_runs() {
  std::vector<std::tuple<const char*, Layout>> cases;
  for (const char* method : {"borello-fixed", "karnopp-fixed", "kikuuwe-fixed"})
    for (bool integral : {false, true})
      for (bool second_order : {false, true})
        for (bool compressible : {false, true}) {
          if (!second_order && (compressible || std::string(method) != "borello-fixed")) continue;
          cases.emplace_back(method, Layout{integral, second_order, compressible});
        }
  return cases;
}

// Inputs that move or an orifice flow law: the loop inlines the actuator's
// equations on its run-time layout, the same arithmetic again.
TEST_P(EveryLayout, TheRunTimeLayoutInlinedRunsTheSameArithmeticAsTheInterface) {
  const auto& [method, layout] = GetParam();
  const bool second_order = std::get<1>(layout);
  ActuatorParameters p = with_states_of(layout);
  p.command_shape = CommandShape::sine;
  p.command_amplitude_m = 0.01;
  p.command_frequency_Hz = 40.0;
  p.load_shape = LoadShape::sine;
  p.load_amplitude_N = 3000.0;
  p.load_frequency_Hz = 25.0;
  if (second_order) p.flow_law = FlowLaw::orifice;  // (the first-order jack is linear only)
  const Actuator actuator(p, second_order ? JackModel::second_order : JackModel::first_order);
  ASSERT_FALSE(ActuatorKernel(actuator).held_inputs_linear_flow());
  // (1e-7 s: inside every scheme's stability bound with the orifice law.)
  const auto direct = expect_the_loop_runs_the_interfaces_arithmetic(method, actuator, 1e-7);
  EXPECT_GT(direct.result.stats.events, 0);  // the sine makes it stick and slip
}

INSTANTIATE_TEST_SUITE_P(FixedStepMethods, EveryLayout, ::testing::ValuesIn(layouts_each_scheme_runs()),
                         [](const auto& info) {
                           std::string name = std::get<0>(info.param);
                           for (char& c : name)
                             if (c == '-') c = '_';
                           const Layout& layout = std::get<1>(info.param);
                           return name + (std::get<0>(layout) ? "_integral" : "") +
                                  (std::get<1>(layout) ? "_second_order" : "_first_order") +
                                  (std::get<2>(layout) ? "_compressible" : "_incompressible");
                         });

class OnTheOscillator : public ::testing::TestWithParam<const char*> {};

TEST_P(OnTheOscillator, ItsOwnTypeRunsTheSameArithmeticAsTheInterface) {
  OscillatorParameters p;
  p.belt_velocity_m_per_s = 0.1;  // stick-slip: every branch of every scheme
  p.t_end_s = 0.3;
  const Oscillator oscillator(p);
  StrategySettings settings;
  settings.step_s = 1e-5;
  const auto strategy = make_strategy(GetParam(), settings);
  const auto direct = frictionlab::testing::run(*strategy, oscillator, 1e-3);
  const auto general = frictionlab::testing::run(*strategy, frictionlab::testing::ThroughTheInterface(oscillator), 1e-3);
  expect_identical_runs(direct, general);
}

INSTANTIATE_TEST_SUITE_P(FixedStepMethods, OnTheOscillator,
                         ::testing::Values("borello-fixed", "karnopp-fixed", "kikuuwe-fixed"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
