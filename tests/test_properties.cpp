// Properties that every run must have, over random valid parameter sets drawn
// with fixed seeds: finite results, the jack within its stroke, a mode log
// that agrees with the speed trace, and a chain of events in which each one
// starts where the last ended.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "frictionlab/actuator.hpp"
#include "frictionlab/solver_error.hpp"
#include "support.hpp"

namespace frictionlab {
namespace {

using testing::run;
using testing::tolerances;

struct Draw {
  ActuatorParameters p;
  std::string text;  // for the failure message
};

// A valid actuator chosen at random: mass 0.1-1000 kg (log-uniform), friction
// levels 0-2 kN with FDJ <= FSJ, oil incompressible or 1e9-1e11 Pa, a step,
// ramp or sine command (a step sometimes beyond the stroke), a constant or
// sine load, with or without an integral gain.
Draw draw(std::mt19937& random) {
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(random); };
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(random); };
  Draw d;
  ActuatorParameters& p = d.p;
  p.t_end_s = 0.3;
  p.jack_mass_kg = std::pow(10.0, uniform(-1.0, 3.0));
  p.static_friction_N = uniform(0.0, 2000.0);
  p.dynamic_friction_N = uniform(0.0, 1.0) * p.static_friction_N;
  const double bulk[] = {std::numeric_limits<double>::infinity(), 1e9, 1e10, 1e11};
  p.bulk_modulus_Pa = bulk[pick(4)];
  switch (pick(3)) {
    case 0: p.command_shape = CommandShape::step; p.command_step_m = uniform(-0.35, 0.35); break;
    case 1:
      p.command_shape = CommandShape::ramp;
      p.command_step_m = uniform(-0.05, 0.05);
      p.command_rate_m_per_s = std::pow(10.0, uniform(-3.0, 0.0));
      break;
    default:
      p.command_shape = CommandShape::sine;
      p.command_time_s = 0.0;
      p.command_amplitude_m = uniform(0.0005, 0.01);
      p.command_frequency_Hz = uniform(1.0, 10.0);
  }
  p.load_force_N = uniform(-1500.0, 1500.0);
  if (pick(2)) {
    p.load_shape = LoadShape::sine;
    p.load_amplitude_N = uniform(0.0, 1000.0);
    p.load_frequency_Hz = uniform(0.5, 5.0);
  }
  if (pick(3) == 0) p.integral_gain_A_per_m_s = uniform(0.0, 200.0);
  std::ostringstream s;
  s << "M=" << p.jack_mass_kg << " FSJ=" << p.static_friction_N << " FDJ=" << p.dynamic_friction_N
    << " beta=" << p.bulk_modulus_Pa << " command=" << to_string(p.command_shape) << " step=" << p.command_step_m
    << " load=" << p.load_force_N << " Ki=" << p.integral_gain_A_per_m_s;
  d.text = s.str();
  return d;
}

// rest_tolerance: how far from zero a stuck contact's speed may read (the
// solver's tolerance for IDA's algebraic v = 0; exactly zero elsewhere).
// A fixed-step scheme is read at its own steps (run every step), where each
// row carries the mode of its step and the speed that step decided: a stuck
// step is at rest. (Between steps its linear interpolant blends the speeds of
// the two ends under the one mode of the step.)
void check_run(const Actuator& actuator, const TrajectoryRecorder& t, bool fixed_step, double rest_tolerance,
               const std::string& what) {
  const double stroke = actuator.parameters().stroke_limit_m;
  const double speed_scale = actuator.state_scales()[actuator.layout().velocity_m_per_s];
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& row = t.rows[k];
    const double x = row.state[t.layout.position_index];
    ASSERT_TRUE(std::isfinite(x) && std::isfinite(row.velocity_m_per_s)) << what << " at t = " << row.t_s;
    ASSERT_LE(std::abs(x), stroke + 1e-12) << what << " at t = " << row.t_s;
    if (row.mode == FrictionMode::stuck) {
      ASSERT_LE(std::abs(row.velocity_m_per_s), rest_tolerance * speed_scale) << what << " at t = " << row.t_s;
    } else if (!fixed_step) {
      // A slip moves its way (up to the interpolant's round-off next to a stop).
      ASSERT_GE((row.mode == FrictionMode::slip_forward ? 1 : -1) * row.velocity_m_per_s, -1e-9 * speed_scale)
          << what << " at t = " << row.t_s;
    }
  }
  for (std::size_t i = 1; i < t.events.size(); ++i) {
    ASSERT_EQ(t.events[i].from, t.events[i - 1].to) << what << ": event " << i;
    ASSERT_GE(t.events[i].t_s, t.events[i - 1].t_s) << what << ": event " << i;
  }
}

TEST(Properties, RandomValidActuatorsGiveFiniteBoundedRunsWhoseModesAgreeWithTheirSpeeds) {
  std::mt19937 random(20261214);
  for (int i = 0; i < 24; ++i) {
    const Draw d = draw(random);
    const Actuator actuator(d.p, JackModel::second_order);
    for (const char* method : {"event-cvode", "event-ida", "kikuuwe-fixed"}) {
      StrategySettings s = tolerances(1e-8);
      s.step_s = 1e-5;
      const std::string what = std::string(method) + " on " + d.text;
      try {
        const bool fixed = method_info(method).family == MethodFamily::fixed_step;
        const auto r = run(*make_strategy(method, s), actuator, fixed ? 0.0 : 1e-3);
        check_run(actuator, r.trajectory, fixed, std::string(method) == "event-ida" ? s.atol : 1e-15, what);
        for (double y : r.result.final_state) ASSERT_TRUE(std::isfinite(y)) << what;
      } catch (const SolverError& e) {
        // A failure must be a named one, never a crash or a silent result.
        ADD_FAILURE() << what << ": " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace frictionlab

namespace frictionlab {
namespace {

// Multiplying M v' = FA - FF by v and integrating: the kinetic energy the jack
// gains is the work of the active force (hydraulic force less load and viscous
// losses) less the work of friction. Checked along the whole run by trapezoidal
// quadrature of the recorded samples (1e-5 s apart), to 1e-6 of the active
// force's total work (measured: 1e-8 to 2e-8 of it at 1, 10 and 1000 kg).
TEST(Properties, TheEnergyBalanceClosesAlongTheRun) {
  for (double mass : {1.0, 10.0, 1000.0}) {
    ActuatorParameters p;
    p.jack_mass_kg = mass;
    const Actuator actuator(p, JackModel::second_order);
    for (const char* method : {"event-cvode", "event-ida"}) {
      const auto r = run(*make_strategy(method, tolerances(1e-10)), actuator, 1e-5);
      const auto& rows = r.trajectory.rows;
      auto power = [&](const TrajectoryRecorder::Row& row, double& active_power) {
        const double v = row.velocity_m_per_s;
        active_power = actuator.active_force_N({row.t_s, 1}, row.state.data()) * v;
        return active_power - row.friction_N * v;
      };
      double work = 0.0, active_work = 0.0, worst = 0.0;
      double pa_previous = 0.0, p_previous = power(rows.front(), pa_previous);
      const double ke0 = 0.5 * mass * rows.front().velocity_m_per_s * rows.front().velocity_m_per_s;
      for (std::size_t k = 1; k < rows.size(); ++k) {
        double pa = 0.0;
        const double pk = power(rows[k], pa);
        const double dt = rows[k].t_s - rows[k - 1].t_s;
        work += 0.5 * (pk + p_previous) * dt;
        active_work += 0.5 * (std::abs(pa) + std::abs(pa_previous)) * dt;
        p_previous = pk;
        pa_previous = pa;
        const double ke = 0.5 * mass * rows[k].velocity_m_per_s * rows[k].velocity_m_per_s;
        worst = std::max(worst, std::abs(ke - ke0 - work));
      }
      ASSERT_GT(active_work, 1.0) << method;  // a run with real work in it (J)
      EXPECT_LT(worst, 1e-6 * active_work) << method << " at " << mass << " kg: imbalance " << worst << " J of "
                                           << active_work << " J";
    }
  }
}

}  // namespace
}  // namespace frictionlab
