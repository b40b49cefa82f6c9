// Kikuuwe's implicit fixed-step scheme: stable and first-order accurate far
// beyond the explicit scheme's 2M/Ceq bound, with the contact stuck exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "support.hpp"

using namespace frictionlab;
using namespace frictionlab::testing;

namespace {

std::unique_ptr<Strategy> kikuuwe(double h) {
  StrategySettings s;
  s.step_s = h;
  return make_strategy("kikuuwe-fixed", s);
}

}  // namespace

class KikuuweBeyondTheExplicitBound : public ::testing::TestWithParam<double> {};

TEST_P(KikuuweBeyondTheExplicitBound, IsStableAndFirstOrderAccurateWhereTheExplicitSchemeDiverges) {
  ActuatorParameters p;
  p.jack_mass_kg = GetParam();
  const Actuator a(p, JackModel::second_order);
  const double bound = 2.0 * p.jack_mass_kg / a.equivalent_damping_N_s_per_m();
  ASSERT_LT(bound, 1e-5);  // 5.6e-8 s at 1e-3 kg, 5.6e-6 s at 0.1 kg
  const auto reference = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
  const auto coarse = run(*kikuuwe(1e-5), a, 1e-3);
  const auto fine = run(*kikuuwe(1e-6), a, 1e-3);
  EXPECT_FALSE(coarse.result.beyond_stability_bound);
  EXPECT_TRUE(coarse.result.warnings.empty());
  EXPECT_TRUE(run(*borello_fixed(1e-5), a, 1e-3).result.beyond_stability_bound);
  const double e_coarse = max_position_difference(a, coarse.trajectory, reference.trajectory);
  const double e_fine = max_position_difference(a, fine.trajectory, reference.trajectory);
  EXPECT_LT(e_coarse, 5e-6);  // measured 1.7e-6 m
  EXPECT_NEAR(std::log10(e_coarse / e_fine), 1.0, 0.2);
  // Still creeping onto the static error at t_end, as the exact answer is.
  EXPECT_EQ(coarse.result.final_mode, reference.result.final_mode);
  EXPECT_NEAR(coarse.result.final_velocity_m_per_s, reference.result.final_velocity_m_per_s, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(StiffMasses, KikuuweBeyondTheExplicitBound, ::testing::Values(1e-3, 0.1));

TEST(KikuuweFixed, TheHeavyJackReversesAndSticksWithinTheStepOfTheEventDrivenAnswer) {
  ActuatorParameters p;
  p.jack_mass_kg = 1000.0;
  const Actuator a(p, JackModel::second_order);
  const auto reference = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
  const auto r = run(*kikuuwe(1e-5), a, 1e-3);
  bool reversed = false;
  for (const auto& e : r.trajectory.events) reversed = reversed || e.to == FrictionMode::slip_backward;
  EXPECT_TRUE(reversed);
  EXPECT_LT(max_position_difference(a, r.trajectory, reference.trajectory), 1e-5);  // measured 3.2e-6 m
  EXPECT_NEAR(r.result.final_state[a.position_index()], reference.result.final_state[a.position_index()], 1e-5);
  // It sticks exactly: zero speed, not a residual creep.
  EXPECT_EQ(r.result.final_mode, FrictionMode::stuck);
  EXPECT_EQ(r.result.final_velocity_m_per_s, 0.0);
}

TEST(KikuuweFixed, RefusesTheFirstOrderModelNamingTheMethodsThatRunIt) {
  try {
    run(*kikuuwe(1e-5), Actuator(ActuatorParameters{}, JackModel::first_order), 1e-3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("borello-fixed"), std::string::npos);
  }
}

TEST(KikuuweFixed, CountsItsJacobianAndTheRightHandSidesOfTheDifferencesWhereItNeedsThem) {
  // The actuator gives its exact Jacobian: two right-hand sides (f(y, 0) and
  // f(y, 1)) and one Jacobian a step.
  ActuatorParameters p;
  p.t_end_s = 0.01;
  const Actuator actuator(p, JackModel::second_order);
  const SolverStats exact = run(*kikuuwe(1e-4), actuator, 1e-3).result.stats;
  EXPECT_EQ(exact.steps, 100);
  EXPECT_EQ(exact.jacobian_evals, exact.steps);
  EXPECT_EQ(exact.rhs_evals, 2 * exact.steps);
  EXPECT_EQ(exact.rhs_evals_jacobian, 0);
  // A system that has none: central differences, 2n more a step, counted as the Jacobian's.
  const Oscillator oscillator{OscillatorParameters{}};
  const SolverStats differences = run(*kikuuwe(1e-4), frictionlab::testing::ThroughTheInterface(oscillator, /*give_jacobian=*/false), 1e-3).result.stats;
  const long n = static_cast<long>(oscillator.state_size());
  EXPECT_EQ(differences.jacobian_evals, differences.steps);
  EXPECT_EQ(differences.rhs_evals_jacobian, 2 * n * differences.steps);
  EXPECT_EQ(differences.rhs_evals, (2 + 2 * n) * differences.steps);
}
