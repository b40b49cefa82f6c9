// The integrator layer knows nothing of friction: any piecewise-smooth system
// written as a HybridProblem runs on CVODE and IDA through the shared event
// loop. Shown with a smooth friction law without events (viscous: closed
// form), a region model with its own root function (a bouncing ball: closed
// form), and guards that start exactly at zero.
#include <gtest/gtest.h>

#include <cmath>

#include "coulomb_hybrid.hpp"
#include "event_loop.hpp"
#include "frictionlab/actuator.hpp"
#include "frictionlab/observer.hpp"
#include "integrator.hpp"

using namespace frictionlab;

namespace {

IntegratorSettings tight(const IntegrableProblem& p) {
  IntegratorSettings s;
  s.rtol = 1e-10;
  s.atol_fraction = 1e-10;
  s.scales.assign(p.size(), 1.0);
  return s;
}
const IntegratorFactory kCvode = [](IntegrableProblem& p) { return make_cvode_integrator(p, tight(p)); };
const IntegratorFactory kIda = [](IntegrableProblem& p) { return make_ida_integrator(p, tight(p)); };

// y = (x, v): a unit mass on a spring k with a smooth friction law F = c v, one
// configuration and no guards.
class ViscousOscillator : public HybridProblem {
 public:
  static constexpr double k = 100.0, c = 2.0, x0 = 0.1;
  std::size_t size() const override { return 2; }
  void rhs(double, const double* y, double* dydt) override {
    dydt[0] = y[1];
    dydt[1] = -k * y[0] - c * y[1];
  }
  void roots(double, const double*, double*) override {}
  void set_input_segment(int) override {}
  void start(double, double* y) override { y[0] = x0, y[1] = 0.0; }
  const std::vector<int>& guard_directions() const override { return none_; }
  int guard_priority(std::size_t) const override { return 0; }
  Jump fire(std::size_t, double, double*) override { throw std::logic_error("no guards"); }
  View view(double, const double* y) const override { return {y[1], FrictionMode::slip_forward, c * y[1]}; }
  std::string configuration_name() const override { return "smooth"; }

  static double exact(double t) {
    const double zeta = c / (2.0 * std::sqrt(k)), w = std::sqrt(k), wd = w * std::sqrt(1.0 - zeta * zeta);
    return x0 * std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
  }

 private:
  std::vector<int> none_;
};

// y = (height, speed) of a ball that falls and bounces with restitution e: its
// own root function (the height falling through 0) and reset (v := -e v).
class BouncingBall : public HybridProblem {
 public:
  static constexpr double g = 9.81, h0 = 1.0, e = 0.5;
  std::size_t size() const override { return 2; }
  void rhs(double, const double* y, double* dydt) override {
    dydt[0] = y[1];
    dydt[1] = -g;
  }
  void roots(double, const double* y, double* out) override { out[0] = y[0]; }
  void set_input_segment(int) override {}
  void start(double, double* y) override { y[0] = h0, y[1] = 0.0; }
  const std::vector<int>& guard_directions() const override { return falling_; }
  int guard_priority(std::size_t) const override { return 0; }
  Jump fire(std::size_t, double t, double* y) override {
    y[0] = 0.0;
    y[1] = -e * y[1];
    return {true, true, {t, FrictionMode::slip_backward, FrictionMode::slip_forward, "bounce"}};
  }
  View view(double, const double* y) const override {
    return {y[1], y[1] > 0 ? FrictionMode::slip_forward : FrictionMode::slip_backward, 0.0};
  }
  std::string configuration_name() const override { return "flight"; }

 private:
  std::vector<int> falling_{-1};
};

// y' = rate(segment, t); one guard g = y with the given direction, exactly zero
// at the start. After it fires the problem has no guards.
class ZeroAtStart : public HybridProblem {
 public:
  ZeroAtStart(int direction, double (*rate)(int segment, double t)) : directions_{direction}, rate_(rate) {}
  std::size_t size() const override { return 1; }
  void rhs(double t, const double*, double* dydt) override { dydt[0] = rate_(segment_, t); }
  void roots(double, const double* y, double* g) override {
    if (!directions_.empty()) g[0] = y[0];
  }
  void set_input_segment(int segment) override { segment_ = segment; }
  void start(double, double* y) override { y[0] = 0.0; }
  const std::vector<int>& guard_directions() const override { return directions_; }
  int guard_priority(std::size_t) const override { return 0; }
  Jump fire(std::size_t, double t, double*) override {
    directions_.clear();
    return {true, true, {t, FrictionMode::stuck, FrictionMode::slip_forward, "breakaway"}};
  }
  View view(double, const double* y) const override { return {y[0], FrictionMode::stuck, 0.0}; }
  std::string configuration_name() const override { return "armed"; }

 private:
  std::vector<int> directions_;
  double (*rate_)(int, double);
  int segment_ = 0;
};

struct Recorded {
  TrajectoryRecorder trajectory;
  RunResult result;
};

Recorded run(HybridProblem& problem, const IntegratorFactory& integrator, double t_end, double dt_out,
             std::vector<double> discontinuities = {}) {
  Recorded r{TrajectoryRecorder(output_grid(t_end, dt_out)), {}};
  StateLayout layout{{"x", "v"}, 0, 1};
  layout.names.resize(problem.size());
  if (problem.size() < 2) layout.velocity_index = -1;
  r.result = run_event_driven(problem, {t_end, discontinuities}, layout, integrator, StrategySettings{}, r.trajectory);
  return r;
}

}  // namespace

TEST(IntegratorLayer, ASmoothFrictionLawWithoutEventsFollowsTheDampedOscillatorOnBothIntegrators) {
  for (const IntegratorFactory* integrator : {&kCvode, &kIda}) {
    ViscousOscillator problem;
    const Recorded r = run(problem, *integrator, 2.0, 1e-3);
    ASSERT_EQ(r.trajectory.rows.size(), 2001u);
    EXPECT_TRUE(r.trajectory.events.empty());
    double worst = 0.0;
    for (const auto& row : r.trajectory.rows) worst = std::max(worst, std::abs(row.state[0] - ViscousOscillator::exact(row.t_s)));
    EXPECT_LT(worst, 1e-8);
  }
}

TEST(IntegratorLayer, ARegionModelWithItsOwnRootFunctionBouncesWhenTheClosedFormSays) {
  using B = BouncingBall;
  // The first impact after t1 = sqrt(2 h0 / g); each flight then lasts 2 v / g
  // with v falling by e at each bounce, so the bounces accumulate (Zeno) at
  // t1 (1 + 2 e / (1 - e)).
  const double t1 = std::sqrt(2.0 * B::h0 / B::g), zeno = t1 * (1.0 + 2.0 * B::e / (1.0 - B::e));
  for (const IntegratorFactory* integrator : {&kCvode, &kIda}) {
    BouncingBall problem;
    const Recorded r = run(problem, *integrator, 1.3, 1e-2);
    double t = t1, v = B::g * t1;
    std::vector<double> bounces;
    for (; t < 1.3; v *= B::e, t += 2.0 * v / B::g) bounces.push_back(t);
    ASSERT_EQ(r.trajectory.events.size(), bounces.size());
    for (std::size_t n = 0; n < bounces.size(); ++n) EXPECT_NEAR(r.trajectory.events[n].t_s, bounces[n], 1e-8) << n;
    // Beyond the accumulation point the chattering guard stops the run there.
    BouncingBall beyond;
    try {
      run(beyond, *integrator, 2.0, 1e-2);
      ADD_FAILURE() << "expected the Zeno guard";
    } catch (const SolverError& e) {
      EXPECT_EQ(e.kind(), SolverError::Kind::chattering);
      const std::string text = e.what();
      const double at = std::stod(text.substr(text.find("t = ") + 4));
      EXPECT_NEAR(at, zeno, 1e-3) << text;
      // It says it saw a Zeno point, and where the bounces accumulate.
      const std::size_t said = text.find("a Zeno point: the event spacing collapsed");
      ASSERT_NE(said, std::string::npos) << text;
      const std::size_t on = text.find("converging on t = ", said);
      ASSERT_NE(on, std::string::npos) << text;
      EXPECT_NEAR(std::stod(text.substr(on + 18)), zeno, 1e-3) << text;
    }
  }
}

TEST(IntegratorLayer, AGuardExactlyZeroAtTheStartFiresAtOnceWhenItMovesIntoItsFiringDirection) {
  for (const IntegratorFactory* integrator : {&kCvode, &kIda}) {
    ZeroAtStart problem(+1, [](int, double) { return 1.0; });
    const Recorded r = run(problem, *integrator, 1.0, 0.1);
    ASSERT_EQ(r.trajectory.events.size(), 1u);
    EXPECT_LT(r.trajectory.events[0].t_s, 1e-12);
  }
}

TEST(IntegratorLayer, AGuardExactlyZeroAtTheStartThatMovesAwayQuietlyIsNoEvent) {
  for (const IntegratorFactory* integrator : {&kCvode, &kIda}) {
    ZeroAtStart problem(+1, [](int, double) { return -1.0; });
    EXPECT_TRUE(run(problem, *integrator, 1.0, 0.1).trajectory.events.empty());
  }
}

TEST(IntegratorLayer, AGuardHeldAtZeroUntilAnInputJumpFiresAtTheJump) {
  // At rest (y' = 0) until the input steps at t = 0.4, then y rises: the guard
  // sits at exactly zero over the first segment and fires at the restart.
  for (const IntegratorFactory* integrator : {&kCvode, &kIda}) {
    ZeroAtStart problem(+1, [](int segment, double) { return segment >= 1 ? 1.0 : 0.0; });
    const Recorded r = run(problem, *integrator, 1.0, 0.1, {0.4});
    ASSERT_EQ(r.trajectory.events.size(), 1u);
    EXPECT_NEAR(r.trajectory.events[0].t_s, 0.4, 1e-12);
  }
}

TEST(IntegratorLayer, AGuardHeldAtZeroThatLeavesMidSegmentFiresWhereItLeaves) {
  // y' = max(0, t - 0.3): exactly zero until 0.3 with no discontinuity to
  // restart at; the loop keeps the guard armed step after step.
  for (const IntegratorFactory* integrator : {&kCvode, &kIda}) {
    ZeroAtStart problem(+1, [](int, double t) { return std::max(0.0, t - 0.3); });
    const Recorded r = run(problem, *integrator, 1.0, 0.1);
    ASSERT_EQ(r.trajectory.events.size(), 1u);
    EXPECT_NEAR(r.trajectory.events[0].t_s, 0.3, 1e-3);
  }
}

// A fine output grid is filled without asking the package for every sample:
// the step's polynomial is read once (order + 1 calls, as Taylor
// coefficients) and evaluated at each point; its samples are the package's
// own interpolant to round-off.
TEST(IntegratorLayer, SamplesOnAFineGridAreThePackagesOwnInterpolantWithoutAPackageCallEach) {
  for (const IntegratorFactory* make : {&kCvode, &kIda}) {
    ViscousOscillator problem;
    const std::unique_ptr<Integrator> integrator = (*make)(problem);
    double y0[2];
    problem.start(0.0, y0);
    integrator->restart(0.0, y0, {}, 1.0);
    constexpr std::size_t grid_points_a_step = 50;
    double t_previous = 0.0, t = 0.0, worst = 0.0;
    long steps = 0;
    while (t < 0.5) {
      integrator->step(1.0, t);
      ++steps;
      // A lone sample, asked of the package, at a point that moves across steps.
      const double theta = 0.05 + 0.9 * std::fmod(0.618 * static_cast<double>(steps), 1.0);
      const double at = t_previous + theta * (t - t_previous);
      double asked[2];
      integrator->expect_samples(1);
      integrator->interpolate(at, asked);
      // Then the step's grid, the same point among them.
      std::vector<double> times(grid_points_a_step), states(2 * grid_points_a_step);
      for (std::size_t k = 0; k < grid_points_a_step; ++k)
        times[k] = t_previous + (t - t_previous) * static_cast<double>(k) / grid_points_a_step;
      times[grid_points_a_step / 2] = at;
      integrator->expect_samples(grid_points_a_step);
      integrator->interpolate_many(times.data(), grid_points_a_step, 2, states.data());
      for (int i = 0; i < 2; ++i) {
        const double read = states[2 * (grid_points_a_step / 2) + static_cast<std::size_t>(i)];
        worst = std::max(worst, std::abs(asked[i] - read) / (1.0 + std::abs(asked[i])));
      }
      t_previous = t;
    }
    EXPECT_GT(steps, 20);
    EXPECT_LT(worst, 1e-13);
    // The lone samples, then order + 1 <= 6 calls a step for its 50 points.
    EXPECT_GE(integrator->interpolation_calls(), steps);
    EXPECT_LE(integrator->interpolation_calls(), 7 * steps);
  }
}

// The event loop asks a step's grid points of the Coulomb problem in one
// block; each must be what view() says of it alone, in every mode: sliding and
// stuck, on the second-order jack (speed a state, friction the slip force or
// the active force) and the first-order one (speed algebraic).
TEST(IntegratorLayer, TheCoulombProblemViewsABlockOfSamplesAsItViewsEachAlone) {
  for (JackModel model : {JackModel::second_order, JackModel::first_order}) {
    const Actuator actuator(ActuatorParameters{}, model);
    CoulombHybrid problem(actuator);
    const std::size_t n = problem.size();
    std::vector<double> y0(n);
    problem.set_input_segment(1);  // after the step command
    problem.start(0.01, y0.data());
    const std::vector<double> scales = actuator.state_scales();
    constexpr std::size_t count = 9;
    std::vector<double> t(count), states(count * n);
    for (std::size_t i = 0; i < count; ++i) {
      t[i] = 0.01 + 1e-4 * static_cast<double>(i);
      for (std::size_t j = 0; j < n; ++j)
        states[i * n + j] = y0[j] + 0.1 * scales[j] * std::sin(1.0 + static_cast<double>(i * n + j));
    }
    auto views_agree = [&](const char* mode) {
      std::vector<HybridProblem::View> block(count);
      problem.view_block(t.data(), states.data(), count, block.data());
      for (std::size_t i = 0; i < count; ++i) {
        const HybridProblem::View alone = problem.view(t[i], states.data() + i * n);
        EXPECT_EQ(block[i].velocity_m_per_s, alone.velocity_m_per_s) << to_string(model) << ", " << mode << ", sample " << i;
        EXPECT_EQ(block[i].mode, alone.mode) << to_string(model) << ", " << mode << ", sample " << i;
        EXPECT_EQ(block[i].friction_N, alone.friction_N) << to_string(model) << ", " << mode << ", sample " << i;
      }
      return block;
    };
    ASSERT_EQ(problem.configuration_name(), "stuck");
    const std::vector<HybridProblem::View> stuck = views_agree("stuck");
    EXPECT_NE(stuck[0].friction_N, stuck[1].friction_N);  // the active force, sample by sample
    // The forward break-away guard is the stuck mode's first.
    ASSERT_EQ(problem.guard_directions().at(0), +1);
    problem.fire(0, 0.01, y0.data());
    ASSERT_EQ(problem.configuration_name(), "slip_forward");
    const std::vector<HybridProblem::View> sliding = views_agree("sliding");
    EXPECT_NE(sliding[0].velocity_m_per_s, sliding[1].velocity_m_per_s);
  }
}
