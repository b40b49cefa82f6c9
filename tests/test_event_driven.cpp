#include <gtest/gtest.h>

#include <cmath>

#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "frictionlab/scenarios.hpp"
#include "frictionlab/solver_error.hpp"
#include "support.hpp"

using namespace frictionlab;
using namespace frictionlab::testing;
using frictionlab::testing::max_position_difference;
using frictionlab::testing::run;

namespace {

double worst_event_time_error(const Strategy& strategy) {
  OscillatorParameters p;
  const auto exact = frictionlab::testing::oscillator_turning_points(p);
  const auto r = run(strategy, Oscillator(p), 1e-3);
  EXPECT_EQ(r.trajectory.events.size(), exact.size());
  double worst = 0.0;
  for (std::size_t n = 0; n < exact.size() && n < r.trajectory.events.size(); ++n)
    worst = std::max(worst, std::abs(r.trajectory.events[n].t_s - exact[n].t_s));
  return worst;
}

}  // namespace

TEST(EventDriven, TheEventTimeErrorShrinksAsTheToleranceTightens) {
  for (const char* method : {"event-cvode", "event-ida"}) {
    const double loose = worst_event_time_error(*make_strategy(method, tolerances(1e-5)));
    const double medium = worst_event_time_error(*make_strategy(method, tolerances(1e-7)));
    const double fine = worst_event_time_error(*make_strategy(method, tolerances(1e-10)));
    EXPECT_LT(medium, loose) << method;
    EXPECT_LT(fine, medium) << method;
    EXPECT_LT(fine, 1e-8) << method;
  }
}

TEST(EventDriven, TheFixedStepSchemeConvergesOntoTheEventDrivenSolution) {
  ActuatorParameters p;
  p.jack_mass_kg = 10.0;
  const Actuator a(p, JackModel::second_order);
  const auto reference = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
  std::vector<double> errors;
  for (double h : {4e-5, 2e-5, 1e-5, 5e-6}) {
    errors.push_back(max_position_difference(a, run(*borello_fixed(h), a, 1e-3).trajectory, reference.trajectory));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    EXPECT_NEAR(order, 1.0, 0.25) << errors[i - 1] << " -> " << errors[i];
  }
}

class SolversAgree : public ::testing::TestWithParam<double> {};

TEST_P(SolversAgree, CvodeIdaAndArkodeGiveTheSameActuatorResponse) {
  ActuatorParameters p;
  p.jack_mass_kg = GetParam();
  const Actuator a(p, JackModel::second_order);
  const auto cvode = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
  const auto ida = run(*event_ida(tolerances(1e-10)), a, 1e-3);
  const auto arkode = run(*make_strategy("event-arkode", tolerances(1e-10)), a, 1e-3);
  // The events that matter physically (the break-away, reversals) agree in time.
  ASSERT_GE(cvode.trajectory.events.size(), 1u);
  EXPECT_LT(max_position_difference(a, cvode.trajectory, ida.trajectory), 1e-8);
  // ARKODE's steps and its dense output between them (Hermite's cubic, whole
  // from the first step after a restart) agree as closely as IDA's.
  EXPECT_LT(std::abs(cvode.trajectory.positions().back() - arkode.trajectory.positions().back()), 2e-11);
  EXPECT_LT(max_position_difference(a, cvode.trajectory, arkode.trajectory), 1e-8);
  for (const auto* other : {&ida, &arkode}) {
    ASSERT_GE(other->trajectory.events.size(), 1u);
    EXPECT_NEAR(cvode.trajectory.events[0].t_s, other->trajectory.events[0].t_s, 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(Figure3Masses, SolversAgree, ::testing::Values(0.1, 1.0, 10.0, 1000.0));

// Without friction the oscillator is x0 cos(w t) whatever the method, and its
// velocity zeros still restart the integrator twice a period. ARKODE's error
// grew as rtol tightened (4.8e-4, 3.5e-5, 6.8e-6 m at rtol 1e-6, 1e-8, 1e-10):
// its Newton iteration accepted stages against a stale iteration matrix after
// small step-size changes, and its Lagrange dense output restarted from a line
// after every event (docs/decisions.md, "ARKODE's Newton iteration and dense
// output"). Each hundredfold tightening must now buy at least a tenfold gain.
TEST(EventDriven, EveryEventDrivenSolverConvergesOnTheFrictionlessOscillator) {
  const OscillatorParameters p = frictionless_oscillator();
  const Oscillator oscillator(p);
  for (const char* method : {"event-cvode", "event-ida", "event-arkode"}) {
    std::vector<double> errors;
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      StrategySettings s;
      s.rtol = rtol;
      s.atol = 1e-14;  // the error is rtol's alone
      errors.push_back(error_against_free_oscillation(p, run(*make_strategy(method, s), oscillator, 1e-4).trajectory));
    }
    EXPECT_LT(errors[1], 0.1 * errors[0]) << method << ": " << errors[0] << " -> " << errors[1];
    EXPECT_LT(errors[2], 0.1 * errors[1]) << method << ": " << errors[1] << " -> " << errors[2];
    EXPECT_LT(errors[2], 3e-9) << method;
  }
}

// On the slow ramp (stick-slip every 56 ms on 1e9 Pa oil) ARKODE's break-aways
// came 14 us early at rtol 1e-10 and its error grew with every cycle.
TEST(EventDriven, ArkodeFindsTheSlowRampsStickSlipEventsWhereCvodeDoes) {
  const Actuator ramp(scenario_parameters("low-speed-ramp"), JackModel::second_order);
  StrategySettings tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  const auto reference = run(*event_cvode(tight), ramp, 1e-4);
  const auto arkode = run(*make_strategy("event-arkode", tolerances(1e-10)), ramp, 1e-4);
  ASSERT_EQ(arkode.trajectory.events.size(), reference.trajectory.events.size());
  ASSERT_GE(reference.trajectory.events.size(), 10u);
  for (std::size_t i = 0; i < reference.trajectory.events.size(); ++i) {
    EXPECT_EQ(arkode.trajectory.events[i].cause, reference.trajectory.events[i].cause) << i;
    EXPECT_NEAR(arkode.trajectory.events[i].t_s, reference.trajectory.events[i].t_s, 1e-7) << i;
  }
  EXPECT_LT(max_position_difference(ramp, reference.trajectory, arkode.trajectory), 1e-8);
}

TEST(EventDriven, TheMasslessDaeIsTheFirstOrderDegradedModel) {
  ActuatorParameters p;
  const Actuator first(p, JackModel::first_order);
  p.jack_mass_kg = 0.0;
  const Actuator massless(p, JackModel::second_order);
  const auto degraded = run(*event_cvode(tolerances(1e-10)), first, 1e-3);
  const auto dae = run(*event_ida(tolerances(1e-10)), massless, 1e-3);
  EXPECT_LT(max_position_difference(first, degraded.trajectory, dae.trajectory), 1e-8);
  ASSERT_EQ(degraded.trajectory.events.size(), dae.trajectory.events.size());
  for (std::size_t i = 0; i < dae.trajectory.events.size(); ++i)
    EXPECT_NEAR(degraded.trajectory.events[i].t_s, dae.trajectory.events[i].t_s, 1e-8);
}

TEST(EventDriven, CvodeAndIdaAgreeWithCompressibleOilAndWithTheOrificeLaw) {
  ActuatorParameters compressible;
  compressible.bulk_modulus_Pa = 1e9;
  ActuatorParameters orifice;
  orifice.flow_law = FlowLaw::orifice;
  for (const ActuatorParameters& p : {compressible, orifice}) {
    const Actuator a(p, JackModel::second_order);
    const auto cvode = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
    const auto ida = run(*event_ida(tolerances(1e-10)), a, 1e-3);
    EXPECT_LT(max_position_difference(a, cvode.trajectory, ida.trajectory), 1e-7);
  }
}

TEST(EventDriven, ChatteringStopsWithAClearError) {
  StrategySettings s = tolerances(1e-8);
  s.max_events = 3;
  s.event_window_s = 1.0;
  for (const char* method : {"event-cvode", "event-ida"}) {
    try {
      run(*make_strategy(method, s), Oscillator(OscillatorParameters{}), 1e-3);
      ADD_FAILURE() << method << ": expected a SolverError";
    } catch (const SolverError& e) {
      EXPECT_NE(std::string(e.what()).find("chattering/Zeno"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("t = "), std::string::npos) << e.what();
    }
  }
}

// With an integral gain the actuator hunts: it limit-cycles through
// stick-slip with events spaced by the loop's own time scale. A guard set
// tighter than that stops it, and says it saw hunting, not a Zeno point.
TEST(EventDriven, TheChatteringGuardTellsHuntingFromAZenoPoint) {
  ActuatorParameters p;
  p.integral_gain_A_per_m_s = 200.0;
  p.t_end_s = 20.0;
  const Actuator hunting(p, JackModel::second_order);
  StrategySettings s = tolerances(1e-8);
  s.max_events = 20;
  s.event_window_s = 10.0;
  for (const char* method : {"event-cvode", "event-ida"}) {
    try {
      run(*make_strategy(method, s), hunting, 1e-2);
      ADD_FAILURE() << method << ": expected the chattering guard";
    } catch (const SolverError& e) {
      EXPECT_EQ(e.kind(), SolverError::Kind::chattering);
      const std::string text = e.what();
      EXPECT_NE(text.find("hunting: the events keep a spacing of about"), std::string::npos) << text;
      EXPECT_EQ(text.find("Zeno point"), std::string::npos) << text;
    }
  }
}

// Found by fuzzing parameter edges: with gains of 1e300 the current limit is
// crossed again and again within a step, and each kink restarts the solver
// (which resets its per-interval step count): the run never ended. Kinks now
// count in the chattering guard, which says it saw a numerical chatter.
TEST(EventDriven, AKinkCrossedAtAZenoRateStopsAsNumericalChatterInsteadOfHanging) {
  ActuatorParameters p;
  p.command_step_m = 1e-300;
  p.command_time_s = 0.0;
  p.amplifier_gain_A_per_m = 1e300;
  p.integral_gain_A_per_m_s = 1e300;
  p.t_end_s = 0.01;
  const Actuator a(p, JackModel::second_order);
  for (const char* method : {"lugre-cvode", "event-cvode"}) {
    try {
      run(*make_strategy(method, tolerances(1e-3)), a, 1e-3);
    } catch (const SolverError& e) {
      EXPECT_EQ(e.kind(), SolverError::Kind::chattering) << method << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("a numerical chatter"), std::string::npos) << method << ": " << e.what();
    }
  }
}

// Found by fuzzing: SUNDIALS sets its linear solver's counters at its first
// solve, so a run that ended before any step reported whatever the memory
// held (under AddressSanitizer, 0xbebebebe...).
TEST(EventDriven, ARunThatEndsBeforeItsFirstStepReportsNoWork) {
  ActuatorParameters p;
  p.t_end_s = 1e-13;  // within the loop's round-off of its start: no step is taken
  const Actuator a(p, JackModel::second_order);
  for (const char* method : {"event-cvode", "event-ida", "event-arkode"}) {
    const auto r = run(*make_strategy(method, tolerances(1e-8)), a, 1e-13);
    const SolverStats& s = r.result.stats;
    EXPECT_EQ(s.steps, 0) << method;
    // IDA's consistent initial conditions are real work (a Newton solve); nothing else is.
    for (long count : {s.rhs_evals, s.rhs_evals_jacobian, s.jacobian_evals, s.nonlinear_iterations, s.root_evals,
                       s.error_test_failures})
      EXPECT_TRUE(count >= 0 && count < 100) << method << ": " << count;
    if (std::string(method) != "event-ida") EXPECT_EQ(s.jacobian_evals + s.rhs_evals_jacobian, 0) << method;
  }
}

// An event-driven run's internal steps are bounded over the whole run, not
// only between two outputs: --max-work-steps stops it, naming the limit.
TEST(EventDriven, AnAdaptiveRunStopsAtTheTotalWorkLimit) {
  StrategySettings s = tolerances(1e-10);
  s.max_work_steps = 100;
  const Actuator a(ActuatorParameters{}, JackModel::second_order);
  for (const char* method : {"event-cvode", "event-ida", "regularized-cvode"}) {
    try {
      run(*make_strategy(method, s), a, 1e-3);
      ADD_FAILURE() << method << ": expected the work limit";
    } catch (const SolverError& e) {
      EXPECT_NE(std::string(e.what()).find("more than --max-work-steps = 100 internal steps"), std::string::npos)
          << method << ": " << e.what();
    }
  }
}

TEST(EventDriven, ASolverFailureNamesTheFlagAndTheTime) {
  StrategySettings s = tolerances(1e-8);
  s.max_steps = 10;
  const Actuator a(ActuatorParameters{}, JackModel::second_order);
  for (auto [method, flag] : {std::pair{"event-cvode", "CV_TOO_MUCH_WORK"}, std::pair{"event-ida", "IDA_TOO_MUCH_WORK"},
                              std::pair{"event-arkode", "ARK_TOO_MUCH_WORK"}}) {
    try {
      run(*make_strategy(method, s), a, 1e-3);
      ADD_FAILURE() << method << ": expected a SolverError";
    } catch (const SolverError& e) {
      EXPECT_NE(std::string(e.what()).find(flag), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("at t = "), std::string::npos) << e.what();
    }
  }
}

TEST(EventDriven, CvodeRefusesAMasslessSecondOrderJackAndSaysWhoAcceptsIt) {
  ActuatorParameters p;
  p.jack_mass_kg = 0.0;
  try {
    run(*event_cvode(tolerances(1e-8)), Actuator(p, JackModel::second_order), 1e-3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("event-ida"), std::string::npos);
  }
}

TEST(EventDriven, TheBeltDrivenOscillatorSticksAndSlipsPeriodically) {
  // Leine's benchmark: on a belt at 0.1 m/s the block sticks until the spring
  // pulls it off (k x = FS), then slips; stick phases recur.
  OscillatorParameters p;
  p.initial_position_m = 0.0;
  p.belt_velocity_m_per_s = 0.1;
  p.initial_velocity_m_per_s = 0.1;  // riding on the belt
  p.t_end_s = 0.5;
  const auto cvode = run(*event_cvode(tolerances(1e-10)), Oscillator(p), 1e-3);
  const auto ida = run(*event_ida(tolerances(1e-10)), Oscillator(p), 1e-3);
  const auto& events = cvode.trajectory.events;
  ASSERT_GE(events.size(), 4u);
  // Stuck from t = 0 (moving with the belt) until k x = FS at x = 6 mm.
  EXPECT_EQ(events[0].cause, "breakaway");
  EXPECT_EQ(events[0].to, FrictionMode::slip_backward);  // the spring pulls it back against the belt
  EXPECT_NEAR(events[0].t_s, 0.006 / 0.1, 1e-8);
  for (std::size_t i = 0; i + 1 < events.size(); i += 2) {
    EXPECT_EQ(events[i].to, FrictionMode::slip_backward) << i;
    EXPECT_EQ(events[i + 1].to, FrictionMode::stuck) << i;
  }
  EXPECT_EQ(ida.trajectory.events.size(), events.size());
  Oscillator block(p);
  EXPECT_LT(max_position_difference(block, cvode.trajectory, ida.trajectory), 1e-7);
}

TEST(EventDriven, IntegralActionMakesTheStuckJackHuntAndEveryStrategySeesIt) {
  // With Ki > 0 the error integral keeps raising the blocked force of a stuck
  // jack until it exceeds FSJ again: stick, break away, stick... (hunting). The
  // derivative term (on -x') is switched on as well, so both PID paths run.
  ActuatorParameters p;
  p.integral_gain_A_per_m_s = 20.0;
  p.derivative_gain_A_s_per_m = 0.002;
  p.t_end_s = 2.0;
  const Actuator a(p, JackModel::second_order);
  ASSERT_GE(a.layout().error_integral_m_s, 0);
  const auto cvode = run(*event_cvode(tolerances(1e-10)), a, 1e-3);
  const auto ida = run(*event_ida(tolerances(1e-10)), a, 1e-3);
  const auto fixed = run(*borello_fixed(1e-6), a, 1e-3);
  const auto& events = cvode.trajectory.events;
  ASSERT_GE(events.size(), 4u);
  long breakaways = 0;
  for (const auto& e : events) breakaways += e.cause == "breakaway";
  EXPECT_GE(breakaways, 2) << "the jack must break away again after sticking";
  for (const auto* other : {&ida, &fixed}) {
    ASSERT_EQ(other->trajectory.events.size(), events.size());
    for (std::size_t i = 0; i < events.size(); ++i) {
      EXPECT_EQ(other->trajectory.events[i].to, events[i].to) << i;
      EXPECT_NEAR(other->trajectory.events[i].t_s, events[i].t_s, 5e-5) << i;
    }
  }
  EXPECT_LT(max_position_difference(a, cvode.trajectory, ida.trajectory), 1e-8);
  EXPECT_LT(max_position_difference(a, cvode.trajectory, fixed.trajectory), 1e-5);
}

TEST(EventDriven, AJackWithoutFrictionSlipsFromTheFirstInstantItIsPushed) {
  // FSJ = FDJ = 0: the stuck mode's break-away guards are exactly zero while the
  // jack rests, and the command pushes them into their firing direction at once.
  ActuatorParameters p;
  p.static_friction_N = 0.0;
  p.dynamic_friction_N = 0.0;
  const Actuator a(p, JackModel::second_order);
  const auto fixed = run(*borello_fixed(1e-6), a, 1e-3);
  for (const char* method : {"event-cvode", "event-ida", "event-arkode"}) {
    const auto r = run(*make_strategy(method, tolerances(1e-10)), a, 1e-3);
    ASSERT_GE(r.trajectory.events.size(), 1u) << method;
    EXPECT_EQ(r.trajectory.events[0].to, FrictionMode::slip_forward) << method;
    EXPECT_EQ(r.trajectory.events[0].cause, "breakaway") << method;
    EXPECT_NEAR(r.trajectory.events[0].t_s, p.command_time_s, 1e-9) << method;
    EXPECT_GT(r.result.final_state[a.position_index()], 0.1999) << method;
    EXPECT_LT(max_position_difference(a, r.trajectory, fixed.trajectory), 1e-5) << method;
  }
}

TEST(EventDriven, AJackHeldAtExactlyFsjLetsGoTheMomentTheCommandPushesFurther) {
  // A load of -FSJ leaves FA = +FSJ at rest: the contact holds (|FA| <= FSJ),
  // and the restart at the command step starts with the guard FA - FSJ = 0.
  ActuatorParameters p;
  p.load_force_N = -p.static_friction_N;
  const Actuator a(p, JackModel::second_order);
  for (const char* method : {"event-cvode", "event-ida"}) {
    const auto r = run(*make_strategy(method, tolerances(1e-10)), a, 1e-3);
    ASSERT_GE(r.trajectory.events.size(), 1u) << method;
    EXPECT_EQ(r.trajectory.events[0].cause, "breakaway") << method;
    EXPECT_EQ(r.trajectory.events[0].to, FrictionMode::slip_forward) << method;
    EXPECT_NEAR(r.trajectory.events[0].t_s, p.command_time_s, 1e-9) << method;
  }
}

TEST(EventDriven, WithoutStictionTheSlipAfterABreakAwayIsNotMistakenForAStop) {
  // First order with FSJ = FDJ: after the break-away at FA = FSJ the slip
  // mode's guard FA - FDJ starts at exactly zero and rises: no event.
  ActuatorParameters p;
  p.static_friction_N = p.dynamic_friction_N;
  const Actuator a(p, JackModel::first_order);
  const auto fixed = run(*borello_fixed(1e-6), a, 1e-3);
  for (const char* method : {"event-cvode", "event-ida"}) {
    const auto r = run(*make_strategy(method, tolerances(1e-10)), a, 1e-3);
    ASSERT_GE(r.trajectory.events.size(), 1u) << method;
    EXPECT_EQ(r.trajectory.events[0].cause, "breakaway") << method;
    if (r.trajectory.events.size() > 1) EXPECT_GT(r.trajectory.events[1].t_s, 0.1) << method;
    EXPECT_LT(max_position_difference(a, r.trajectory, fixed.trajectory), 1e-5) << method;
  }
}

// A speed of 1e-300 m/s where the run starts is a velocity zero within any
// solver's time tolerance: CVODE and ARKODE stopped at the root without its
// root information and the run failed ("root return without a root"). It is
// the release from rest, one velocity zero earlier.
TEST(EventDriven, ATinyInitialSpeedIsTheReleaseFromRest) {
  const OscillatorParameters at_rest;
  for (const char* method : {"event-cvode", "event-ida", "event-arkode", "switch-cvode"}) {
    const auto reference = run(*make_strategy(method, tolerances(1e-10)), Oscillator(at_rest), 1e-3);
    ASSERT_GE(reference.trajectory.events.size(), 6u);
    for (double v0 : {1e-300, -1e-300}) {
      OscillatorParameters p = at_rest;
      p.initial_velocity_m_per_s = v0;
      const auto r = run(*make_strategy(method, tolerances(1e-10)), Oscillator(p), 1e-3);
      EXPECT_LT(max_position_difference(Oscillator(p), r.trajectory, reference.trajectory), 1e-9)
          << method << " v0 = " << v0;
      // The same turning points, after a first event at t = 0 where a speed
      // away from the spring's pull turns.
      const auto& events = r.trajectory.events;
      ASSERT_GE(events.size(), reference.trajectory.events.size()) << method << " v0 = " << v0;
      const std::size_t first = events.size() - reference.trajectory.events.size();
      EXPECT_LE(first, 1u) << method << " v0 = " << v0;
      if (first == 1) EXPECT_LT(events[0].t_s, 1e-12) << method;
      for (std::size_t i = 0; i < reference.trajectory.events.size(); ++i)
        EXPECT_NEAR(events[first + i].t_s, reference.trajectory.events[i].t_s, 1e-9) << method << " v0 = " << v0;
    }
  }
}
