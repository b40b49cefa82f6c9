#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "support.hpp"

using namespace frictionlab;
using namespace frictionlab::testing;
using frictionlab::testing::run;

namespace {

OscillatorParameters block_on_spring(double x0) {
  OscillatorParameters p;  // m = 1 kg, k = 1e4 N/m, FS = 60 N, FD = 40 N
  p.initial_position_m = x0;
  return p;
}

}  // namespace

TEST(BorelloFixed, ABlockPulledThroughASpringSticksWhenTheSpringForceIsAtMostFs) {
  const Oscillator block(block_on_spring(0.006));  // k x0 = 60 N = FS: holds
  const auto r = run(*borello_fixed(1e-5), block, 1e-3);
  for (const auto& row : r.trajectory.rows) {
    EXPECT_EQ(row.state[0], 0.006);
    EXPECT_EQ(row.mode, FrictionMode::stuck);
  }
  EXPECT_TRUE(r.trajectory.events.empty());
}

TEST(BorelloFixed, ABlockBreaksAwayAtOnceWhenTheSpringForceExceedsFs) {
  const Oscillator block(block_on_spring(0.0061));  // 61 N > 60 N
  const auto r = run(*borello_fixed(1e-5), block, 0.0);
  ASSERT_GE(r.trajectory.rows.size(), 2u);
  EXPECT_EQ(r.trajectory.rows[0].mode, FrictionMode::slip_backward);
  EXPECT_LT(r.trajectory.rows[1].state[1], 0.0);
}

TEST(BorelloFixed, TheOscillatorReversesAndStopsWhereTheClosedFormSays) {
  const OscillatorParameters p = block_on_spring(0.05);
  const Oscillator block(p);
  const auto exact = frictionlab::testing::oscillator_turning_points(p);
  ASSERT_EQ(exact.size(), 6u);  // 0.05 -> -0.042 -> ... -> 0.002, where k|x| = 20 N <= FS
  const double h = 1e-6;
  const auto r = run(*borello_fixed(h), block, 0.0);
  // One event per turning point: five reversals, then stuck.
  ASSERT_EQ(r.trajectory.events.size(), exact.size());
  for (std::size_t n = 0; n < exact.size(); ++n) {
    const auto& e = r.trajectory.events[n];
    // Each reversal spends one step at v = 0 (the reset), so every turning point
    // may lag the exact one by one more step than the one before.
    EXPECT_NEAR(e.t_s, exact[n].t_s, (n + 1) * h) << "turning " << n;
    EXPECT_EQ(e.to, n + 1 < exact.size() ? (exact[n].x_m > 0 ? FrictionMode::slip_backward : FrictionMode::slip_forward)
                                         : FrictionMode::stuck);
  }
  EXPECT_NEAR(r.result.final_state[0], exact.back().x_m, 1e-4);
  EXPECT_EQ(r.result.final_mode, FrictionMode::stuck);
}

TEST(BorelloFixed, ActuatorStaysStuckWhileTheActiveForceIsBelowFsj) {
  // A 0.1 mm command yields at most F12b = 2.1e6 N/m * 1e-4 m = 210 N < FSJ.
  ActuatorParameters p;
  p.command_step_m = 1e-4;
  for (JackModel model : {JackModel::second_order, JackModel::first_order}) {
    const Actuator a(p, model);
    const auto r = run(*borello_fixed(1e-5), a, 1e-3);
    EXPECT_EQ(r.result.final_state[a.position_index()], 0.0) << to_string(model);
    EXPECT_TRUE(r.trajectory.events.empty()) << to_string(model);
  }
}

TEST(BorelloFixed, ActuatorBreaksAwayWhenTheBlockedForceReachesFsj) {
  // The spool answers the saturated current step as a second-order lag, and the
  // jack breaks away when F12b = A GQ xs / GP first exceeds FSJ.
  const ActuatorParameters p;
  const double w = p.servovalve_natural_frequency_rad_s, z = p.servovalve_damping;
  const double wd = w * std::sqrt(1 - z * z);
  const double target = p.current_limit_A * p.servovalve_gain_m_per_A;
  const double spool_needed = p.static_friction_N * pressure_flow_coefficient(p) /
                              (p.piston_area_m2 * p.flow_gain_m2_per_s);
  auto spool = [&](double s) {
    return target * (1 - std::exp(-z * w * s) * (std::cos(wd * s) + z / std::sqrt(1 - z * z) * std::sin(wd * s)));
  };
  double lo = 0, hi = 0.01;
  for (int i = 0; i < 200; ++i) ((spool(0.5 * (lo + hi)) < spool_needed) ? lo : hi) = 0.5 * (lo + hi);
  const double expected = p.command_time_s + lo;
  for (JackModel model : {JackModel::second_order, JackModel::first_order}) {
    const Actuator a(p, model);
    const double h = 1e-6;
    const auto r = run(*borello_fixed(h), a, 1e-3);
    ASSERT_FALSE(r.trajectory.events.empty());
    EXPECT_EQ(r.trajectory.events[0].to, FrictionMode::slip_forward);
    EXPECT_EQ(r.trajectory.events[0].cause, "breakaway");
    // Euler's spool lags the exact one by O(h); a few steps cover it.
    EXPECT_NEAR(r.trajectory.events[0].t_s, expected, 5 * h) << to_string(model);
  }
}

TEST(BorelloFixed, TheEndOfStrokeClampsThePositionAndStopsTheJack) {
  ActuatorParameters p;
  p.command_step_m = 0.4;  // beyond the 0.25 m stroke
  for (JackModel model : {JackModel::second_order, JackModel::first_order}) {
    const Actuator a(p, model);
    const auto r = run(*borello_fixed(1e-5), a, 1e-4);
    for (const auto& row : r.trajectory.rows) EXPECT_LE(row.state[a.position_index()], p.stroke_limit_m);
    EXPECT_EQ(r.result.final_state[a.position_index()], p.stroke_limit_m) << to_string(model);
    EXPECT_EQ(r.result.final_velocity_m_per_s, 0.0) << to_string(model);
    EXPECT_EQ(r.result.final_mode, FrictionMode::stuck) << to_string(model);
    ASSERT_FALSE(r.trajectory.events.empty());
    EXPECT_EQ(r.trajectory.events.back().cause, "end_stop");
  }
}

TEST(BorelloFixed, FirstOrderErrorFallsLinearlyWithTheStep) {
  const Actuator a(ActuatorParameters{}, JackModel::first_order);
  const auto reference = run(*borello_fixed(1e-7), a, 1e-3);
  std::vector<double> errors;
  for (double h : {4e-5, 2e-5, 1e-5}) {
    const auto r = run(*borello_fixed(h), a, 1e-3);
    errors.push_back(frictionlab::testing::max_position_difference(a, r.trajectory, reference.trajectory));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    EXPECT_NEAR(order, 1.0, 0.2) << "errors " << errors[i - 1] << " -> " << errors[i];
  }
}

TEST(BorelloFixed, AStepBeyondTheStabilityBoundRunsAndWarns) {
  ActuatorParameters p;
  p.jack_mass_kg = 0.1;  // 2M/Ceq = 5.6 us
  const Actuator a(p, JackModel::second_order);
  const auto unstable = run(*borello_fixed(1e-5), a, 1e-3);
  ASSERT_EQ(unstable.result.warnings.size(), 1u);
  EXPECT_NE(unstable.result.warnings[0].find("stability bound"), std::string::npos);
  EXPECT_EQ(unstable.result.stats.steps, 60000);
  const auto stable = run(*borello_fixed(1e-6), a, 1e-3);
  EXPECT_TRUE(stable.result.warnings.empty());
}

TEST(BorelloFixed, SecondOrderWithoutMassIsRefusedNamingTheMethodsThatAcceptIt) {
  ActuatorParameters p;
  p.jack_mass_kg = 0.0;
  const Actuator a(p, JackModel::second_order);
  try {
    run(*borello_fixed(1e-5), a, 1e-3);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("first-order"), std::string::npos);
  }
}

TEST(BorelloFixed, TheOutputGridIncludesTheEndTimeOnce) {
  ActuatorParameters p;
  p.t_end_s = 0.01234;
  const Actuator a(p, JackModel::second_order);
  const auto r = run(*borello_fixed(1e-5), a, 1e-3);
  ASSERT_EQ(r.trajectory.rows.size(), 14u);  // 0, 1 ms, ..., 12 ms, 12.34 ms
  EXPECT_DOUBLE_EQ(r.trajectory.rows.back().t_s, 0.01234);
  EXPECT_EQ(r.result.stats.steps, 1234);
}

TEST(BorelloFixed, SecondOrderApproachesFirstOrderAsTheMassVanishes) {
  // The paper's claim, on the fixed-step scheme at a step inside every bound.
  ActuatorParameters p;
  const Actuator first(p, JackModel::first_order);
  const auto degraded = run(*borello_fixed(1e-6), first, 1e-3);
  double previous = 0.0;
  for (double mass : {0.1, 1.0, 10.0}) {
    p.jack_mass_kg = mass;
    const Actuator second(p, JackModel::second_order);
    const auto r = run(*borello_fixed(1e-6), second, 1e-3);
    const double gap = frictionlab::testing::max_position_difference(second, r.trajectory, degraded.trajectory);
    EXPECT_GT(gap, previous) << "mass " << mass;
    previous = gap;
  }
}

// Forward Euler multiplies an undamped mode's amplitude by sqrt(1 + (h w)^2)
// a step, at any step: on the undamped 1 kg, 1e4 N/m oscillator at h = 1e-3 s
// the spring mode grows by ln(1.005) / 1e-3 = 4.975 per second, 12 times over
// the run, and the scheme's answer never came to rest, silently. It says so
// now (and the run is not filed beyond a stability bound: there is none).
TEST(BorelloFixed, ForwardEulerSaysHowFastItGrowsAnUndampedMode) {
  OscillatorParameters p;  // c = 0
  const double omega = std::sqrt(p.stiffness_N_per_m / p.mass_kg), h = 1e-3;
  const auto coarse = run(*borello_fixed(h), Oscillator(p), 1e-3);
  ASSERT_EQ(coarse.result.warnings.size(), 1u);
  const std::string& warning = coarse.result.warnings.front();
  EXPECT_NE(warning.find("grows the undamped slip mode"), std::string::npos) << warning;
  std::ostringstream rate;
  rate.precision(4);
  rate << std::log(std::sqrt(1.0 + h * h * omega * omega)) / h << " per second";  // 4.975
  EXPECT_NE(warning.find(rate.str()), std::string::npos) << warning;
  EXPECT_FALSE(coarse.result.beyond_stability_bound);
  // Under 1 % over the run (h = 1e-6 s: 0.25 %): nothing to say.
  EXPECT_TRUE(run(*borello_fixed(1e-6), Oscillator(p), 1e-3).result.warnings.empty());
  // Damped, the mode decays in the model and within its bound in the scheme.
  p.damping_N_s_per_m = 5.0;
  EXPECT_TRUE(run(*borello_fixed(1e-5), Oscillator(p), 1e-3).result.warnings.empty());
}
