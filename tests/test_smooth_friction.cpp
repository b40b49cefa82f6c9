// Smooth friction laws (regularized-cvode, lugre-cvode): no friction events
// and no exact stick, so each is measured against the event-driven answer, with
// errors its own knob explains: Simscape's law creeps in proportion to its
// breakaway velocity, LuGre's bristle yields in proportion to 1/sigma0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "support.hpp"

using namespace frictionlab;
using namespace frictionlab::testing;

namespace {

std::unique_ptr<Strategy> regularized(double vbrk) {
  StrategySettings s = tolerances(1e-10);
  s.method_parameters["breakaway_velocity_m_per_s"] = vbrk;
  return make_strategy("regularized-cvode", s);
}

std::unique_ptr<Strategy> lugre(double sigma0) {
  StrategySettings s = tolerances(1e-10);
  s.method_parameters["lugre_sigma0_N_per_m"] = sigma0;
  s.method_parameters["lugre_sigma1_N_s_per_m"] = std::sqrt(sigma0 * 1.0);  // sqrt(sigma0 x 1 kg)
  return make_strategy("lugre-cvode", s);
}

double final_error(const Strategy& strategy, const OscillatorParameters& p) {
  const Oscillator block(p);
  const double exact = run(*event_cvode(tolerances(1e-11)), block, 1e-3).result.final_state[0];
  return std::abs(run(strategy, block, 1e-3).result.final_state[0] - exact);
}

}  // namespace

TEST(SmoothFriction, TheRegularizedOscillatorCreepsInProportionToItsBreakawayVelocity) {
  const OscillatorParameters p;
  const double coarse = final_error(*regularized(1e-3), p);
  const double fine = final_error(*regularized(1e-4), p);
  EXPECT_GT(coarse / fine, 5.0) << coarse << " -> " << fine;  // first order in vbrk (measured 10x)
  EXPECT_LT(fine, 1e-5);
}

TEST(SmoothFriction, TheLuGreOscillatorYieldsInProportionToOneOverSigma0) {
  const OscillatorParameters p;
  const double soft = final_error(*lugre(1e7), p);
  const double stiff = final_error(*lugre(1e8), p);
  EXPECT_GT(soft / stiff, 5.0) << soft << " -> " << stiff;  // measured 10x
  EXPECT_LT(stiff, 1e-5);
}

TEST(SmoothFriction, ASubStaticSpringForceMovesTheBlockOnlyByWhatEachLawAllows) {
  // k x0 = 30 N < FD = 40 N < FS: the Coulomb block never moves. Simscape's law
  // creeps at no more than vCoul atanh(k x0 / FD). A LuGre bristle loaded
  // monotonically to F yields by (g / sigma0) ln(g / (g - F)), g between FD and
  // FS (so at most with g = FD), and holds; its damped step (damping ratio 0.5
  // at 1 kg) overshoots by less than that again.
  OscillatorParameters p;
  p.initial_position_m = 0.003;
  const Oscillator block(p);
  const double force = p.stiffness_N_per_m * p.initial_position_m;
  const double vbrk = 1e-3, v_coulomb = vbrk / 10.0;
  const double creep = std::abs(run(*regularized(vbrk), block, 1e-3).result.final_state[0] - p.initial_position_m);
  EXPECT_GT(creep, 0.0);
  EXPECT_LE(creep, p.t_end_s * v_coulomb * std::atanh(force / p.dynamic_friction_N));
  const double sigma0 = 1e8;
  const double yield = std::abs(run(*lugre(sigma0), block, 1e-3).result.final_state[0] - p.initial_position_m);
  const double g = p.dynamic_friction_N;
  EXPECT_GT(yield, force / sigma0);
  EXPECT_LE(yield, 2.0 * g / sigma0 * std::log(g / (g - force)));
}

TEST(SmoothFriction, TheBristleIsAStateOfTheMethodReportedLikeTheSystemsOwn) {
  const OscillatorParameters p;
  const auto r = run(*lugre(1e8), Oscillator(p), 1e-3);
  ASSERT_EQ(r.trajectory.layout.names.size(), Oscillator(p).state_size() + 1);
  EXPECT_EQ(r.trajectory.layout.names.back(), "bristle_deflection_m");
  // Sliding at the first turning point's approach, the bristle carries about FD.
  const auto& row = r.trajectory.rows.at(10);
  EXPECT_NEAR(1e8 * row.state.back(), -p.dynamic_friction_N, 0.2 * p.dynamic_friction_N);
}

TEST(SmoothFriction, TheHeavyJackBreaksAwayReversesAndSettlesNearTheEventDrivenAnswer) {
  ActuatorParameters p;
  p.jack_mass_kg = 1000.0;  // overshoots, reverses, sticks
  const Actuator a(p, JackModel::second_order);
  const auto exact = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
  for (const auto& strategy : {regularized(1e-3), lugre(1e8)}) {
    const auto r = run(*strategy, a, 1e-3);
    bool forward = false, reversed = false;
    for (const auto& row : r.trajectory.rows) {
      forward = forward || row.mode == FrictionMode::slip_forward;
      reversed = reversed || (forward && row.mode == FrictionMode::slip_backward);
    }
    EXPECT_TRUE(reversed) << strategy->name();
    EXPECT_TRUE(r.trajectory.events.empty()) << strategy->name() << ": a smooth law has no friction events";
    EXPECT_LT(max_position_difference(a, r.trajectory, exact.trajectory), 1e-4) << strategy->name();
  }
}

TEST(SmoothFriction, AJackCommandedPastItsStrokeStopsThereAndLeavesWhenTheNetForceTurns) {
  // A 0.4 m sine at 0.5 Hz against the 0.25 m stroke: the jack runs into the
  // upper stop, is held while the command pulls it on, leaves when the force
  // turns, and hits the lower stop. The Coulomb jack leaves later, when |FA|
  // exceeds FSJ; a smooth law holds no static force: sub-millisecond apart.
  ActuatorParameters p;
  p.command_shape = CommandShape::sine;
  p.command_amplitude_m = 0.4;
  p.command_frequency_Hz = 0.5;
  p.t_end_s = 2.0;
  const Actuator a(p, JackModel::second_order);
  const auto coulomb = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
  std::vector<double> coulomb_stop_times;
  for (const auto& e : coulomb.trajectory.events)
    if (e.cause == "end_stop") coulomb_stop_times.push_back(e.t_s);
  ASSERT_EQ(coulomb_stop_times.size(), 2u);
  for (const auto& strategy : {regularized(1e-3), lugre(1e8)}) {
    const auto r = run(*strategy, a, 1e-3);
    double furthest = 0.0;
    for (const auto& row : r.trajectory.rows) furthest = std::max(furthest, std::abs(row.state[a.position_index()]));
    EXPECT_EQ(furthest, p.stroke_limit_m) << strategy->name() << ": at the stop, never through it";
    std::vector<std::string> causes;
    for (const auto& e : r.trajectory.events) causes.push_back(e.cause);
    const std::vector<std::string> expected = {"end_stop", "breakaway", "end_stop", "breakaway"};
    ASSERT_EQ(causes, expected) << strategy->name();
    EXPECT_NEAR(r.trajectory.events[0].t_s, coulomb_stop_times[0], 1e-4) << strategy->name();
    EXPECT_NEAR(r.trajectory.events[2].t_s, coulomb_stop_times[1], 1e-4) << strategy->name();
    EXPECT_EQ(r.trajectory.events[0].to, FrictionMode::stuck);
    EXPECT_EQ(r.trajectory.events[1].to, FrictionMode::slip_backward);
    EXPECT_LT(max_position_difference(a, r.trajectory, coulomb.trajectory), 1e-4) << strategy->name();
  }
}

TEST(SmoothFriction, BadLawParametersAreRefusedNamingTheOption) {
  StrategySettings s;
  s.method_parameters["breakaway_velocity_m_per_s"] = 0.0;
  try {
    make_strategy("regularized-cvode", s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--breakaway-velocity"), std::string::npos) << e.what();
  }
  StrategySettings l;
  l.method_parameters["lugre_sigma0_N_per_m"] = -1.0;
  EXPECT_THROW(make_strategy("lugre-cvode", l), InputError);
  EXPECT_THROW(run(*regularized(1e-3), Actuator(ActuatorParameters{}, JackModel::first_order), 1e-3), InputError);
}
