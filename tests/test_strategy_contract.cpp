// Every strategy of the project meets the same physics. A new strategy adds one
// line to kStrategies, with the accuracy setting it is tested at and the event
// time accuracy it promises there.
#include <algorithm>
#include <gtest/gtest.h>

#include <cmath>

#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "support.hpp"

using namespace frictionlab;
using namespace frictionlab::testing;
using frictionlab::testing::run;

namespace {

struct StrategyCase {
  const char* method;
  StrategySettings settings;
  // Bound on the n-th (0-based) event-time error on the c = 0 oscillator.
  double (*event_time_tolerance_s)(std::size_t n);
  double position_tolerance_m;
  bool runs_first_order;  // the degraded jack has no speed state; some schemes need one
  // An implicit time-stepping scheme may bring a reversing contact to rest for
  // one step (the set-valued law admits stick at v = 0 up to FSJ) before it
  // slips back: such a rest of at most two steps counts as a direct reversal.
  double reversal_rest_s = 0.0;
};

// The mode changes with rests no longer than rest_s merged into direct reversals.
std::vector<ModeEvent> merge_short_rests(const std::vector<ModeEvent>& events, double rest_s) {
  std::vector<ModeEvent> merged;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const bool short_rest = rest_s > 0 && i + 1 < events.size() && events[i].to == FrictionMode::stuck &&
                            events[i + 1].t_s - events[i].t_s <= rest_s && events[i + 1].to != events[i].from;
    if (short_rest) {
      merged.push_back({events[i].t_s, events[i].from, events[i + 1].to, events[i].cause});
      ++i;
    } else {
      merged.push_back(events[i]);
    }
  }
  return merged;
}

StrategySettings fixed_step(double h) {
  StrategySettings s;
  s.step_s = h;
  return s;
}
StrategySettings karnopp(double h, double band) {
  StrategySettings s = fixed_step(h);
  s.method_parameters["karnopp_band_m_per_s"] = band;
  return s;
}
StrategySettings switch_band(double band) {
  StrategySettings s;
  s.rtol = s.atol = 1e-10;
  s.method_parameters["switch_band_m_per_s"] = band;
  return s;
}

const StrategyCase kStrategies[] = {
    // One step of delay per reversal (see test_borello_fixed.cpp).
    {"borello-fixed", fixed_step(1e-6), [](std::size_t n) { return (n + 1) * 1e-6; }, 1e-4, true},
    {"event-cvode", tolerances(1e-10), [](std::size_t) { return 1e-8; }, 1e-8, true},
    {"event-ida", tolerances(1e-10), [](std::size_t) { return 1e-8; }, 1e-8, true},
    {"event-arkode", tolerances(1e-10), [](std::size_t) { return 1e-8; }, 1e-8, true},
    // Karnopp's band holds a speed below 1e-4 m/s unreset: a stuck block may creep
    // by up to band x t_end = 5e-5 m on the 0.5 s oscillator run.
    {"karnopp-fixed", karnopp(1e-6, 1e-4), [](std::size_t n) { return (n + 1) * 1e-6; }, 5e-5, false},
    // The switch model turns when the speed enters its 1e-4 m/s band and crosses the band
    // under FSJ instead of FDJ: a lag of the order of 2 band / acceleration per turning
    // (measured 3e-7 s each on the oscillator).
    {"switch-cvode", switch_band(1e-4), [](std::size_t n) { return (n + 1) * 1e-6; }, 1e-5, false},
    // Implicit in the speed: O(h) like the explicit scheme, a step's rest at a reversal.
    {"kikuuwe-fixed", fixed_step(1e-6), [](std::size_t n) { return (n + 1) * 2e-6; }, 1e-4, false, 2e-6},
};

void PrintTo(const StrategyCase& c, std::ostream* os) { *os << c.method; }

std::string case_name(const ::testing::TestParamInfo<StrategyCase>& info) {
  std::string name = info.param.method;
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

}  // namespace

class EveryStrategy : public ::testing::TestWithParam<StrategyCase> {
 protected:
  std::unique_ptr<Strategy> strategy() const { return make_strategy(GetParam().method, GetParam().settings); }
};

TEST_P(EveryStrategy, TheCoulombOscillatorTurnsAndStopsWhereTheClosedFormSays) {
  OscillatorParameters p;  // m = 1 kg, k = 1e4 N/m, FS = 60 N, FD = 40 N, x0 = 0.05 m
  const Oscillator block(p);
  const auto exact = frictionlab::testing::oscillator_turning_points(p);
  ASSERT_EQ(exact.size(), 6u);
  const auto r = run(*strategy(), block, 1e-3);
  const auto events = merge_short_rests(r.trajectory.events, GetParam().reversal_rest_s);
  ASSERT_EQ(events.size(), exact.size()) << "one event per half-cycle";
  for (std::size_t n = 0; n < exact.size(); ++n) {
    EXPECT_NEAR(events[n].t_s, exact[n].t_s, GetParam().event_time_tolerance_s(n)) << "turning " << n;
    const FrictionMode expected_to = n + 1 == exact.size() ? FrictionMode::stuck
                                     : exact[n].x_m > 0    ? FrictionMode::slip_backward
                                                           : FrictionMode::slip_forward;
    EXPECT_EQ(events[n].to, expected_to) << "turning " << n;
  }
  // Turning positions: the trajectory at the grid point nearest each turning
  // time is within a cosine's flatness of the turning position.
  for (std::size_t n = 0; n < exact.size(); ++n) {
    const auto& row = r.trajectory.rows[static_cast<std::size_t>(std::lround(exact[n].t_s / 1e-3))];
    const double omega = 100.0, dt = row.t_s - exact[n].t_s;
    const double amplitude = std::abs(exact[n].x_m) + 2 * p.dynamic_friction_N / p.stiffness_N_per_m;
    EXPECT_NEAR(row.state[0], exact[n].x_m, 0.5 * amplitude * omega * omega * dt * dt + GetParam().position_tolerance_m);
  }
  EXPECT_NEAR(r.result.final_state[0], exact.back().x_m, GetParam().position_tolerance_m);
  EXPECT_EQ(r.result.final_mode, FrictionMode::stuck);
}

TEST_P(EveryStrategy, AGuardThatIsZeroAtTheStartDoesNotFire) {
  OscillatorParameters p;
  p.initial_position_m = 0.006;  // k x0 = FS exactly: the break-away guard starts at zero
  const auto r = run(*strategy(), Oscillator(p), 1e-3);
  EXPECT_TRUE(r.trajectory.events.empty());
  EXPECT_EQ(r.result.final_state[0], 0.006);
}

TEST_P(EveryStrategy, NoEventIsReportedTwiceAndEachStartsWhereTheLastEnded) {
  ActuatorParameters p;
  p.jack_mass_kg = 1000.0;  // overshoots, reverses, sticks
  const Actuator a(p, JackModel::second_order);
  const auto r = run(*strategy(), a, 1e-3);
  const auto& events = r.trajectory.events;
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().from, FrictionMode::stuck);
  for (std::size_t i = 1; i < events.size(); ++i) {
    EXPECT_EQ(events[i].from, events[i - 1].to) << i;
    EXPECT_NE(events[i].from, events[i].to) << i;
    EXPECT_GT(events[i].t_s, events[i - 1].t_s) << i;
  }
}

TEST_P(EveryStrategy, ACommandBeyondTheStrokeBreaksAwayThenSticksAtTheStop) {
  ActuatorParameters p;
  p.command_step_m = 0.4;
  for (JackModel model : {JackModel::second_order, JackModel::first_order}) {
    if (model == JackModel::first_order && !GetParam().runs_first_order) continue;
    const Actuator a(p, model);
    const auto r = run(*strategy(), a, 1e-3);
    const auto& events = r.trajectory.events;
    ASSERT_EQ(events.size(), 2u) << to_string(model);
    EXPECT_EQ(events[0].cause, "breakaway");
    EXPECT_EQ(events[1].cause, "end_stop");
    EXPECT_EQ(events[1].to, FrictionMode::stuck);
    EXPECT_EQ(r.result.final_state[a.position_index()], p.stroke_limit_m) << to_string(model);
  }
}

INSTANTIATE_TEST_SUITE_P(Strategies, EveryStrategy, ::testing::ValuesIn(kStrategies), case_name);

// The contract covers every registered method that sticks (the smooth laws
// never do, and have their own tests): a method added to the registry must
// be added to kStrategies with its bounds, or this fails naming it.
TEST(EveryStrategy, CoversEveryRegisteredMethodThatSticks) {
  for (const MethodInfo& m : methods()) {
    if (m.family == MethodFamily::smooth) continue;
    const bool covered = std::any_of(std::begin(kStrategies), std::end(kStrategies),
                                     [&](const StrategyCase& c) { return c.method == m.name; });
    EXPECT_TRUE(covered) << m.name << " is registered but not in the strategy contract's cases";
  }
}

