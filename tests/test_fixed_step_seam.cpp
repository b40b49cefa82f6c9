// A fixed-step scheme written against the shared loop may own states the
// system does not know (a friction model's internal state); they are reported
// like the system's own. Shown with a scheme that carries the work done by
// friction, which must close the oscillator's energy balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "fixed_step_loop.hpp"
#include "frictionlab/io.hpp"
#include "frictionlab/oscillator.hpp"

using namespace frictionlab;

namespace {

// Coulomb friction decided from the speed at the start of the step (a stuck
// contact balances the active force up to FSJ), plus the friction work
// W' = FF v as an owned state.
class CoulombWithWork final : public FixedStepScheme {
 public:
  std::vector<std::string> owned_state_names() const { return {"friction_work_J"}; }
  void initial_owned_state(double* owned) const { owned[0] = 0.0; }
  template <class System>
  FrictionDecision decide(const System& system, Instant at, const double* y, int stop_side, double* dydt,
                          long& rhs_evals) {
    const CoulombFriction coulomb = system.friction();
    const double v = y[system.velocity_index()];
    FrictionDecision d{};
    if (v != 0.0) {
      d = {coulomb.dynamic_N * sgn(v), v, slip_mode_for(v)};
    } else {
      const CoulombFriction::AtRest rest = coulomb.at_rest(system.active_force_N(at, y), stop_side);
      d = {rest.friction_N, v, rest.mode};
    }
    system.rates(at, y, d.friction_N, dydt);
    ++rhs_evals;
    dydt[system.state_size()] = d.friction_N * v;
    return d;
  }
};

}  // namespace

TEST(FixedStepSeam, AStateTheSchemeOwnsIsReportedAndTheFrictionWorkClosesTheEnergyBalance) {
  OscillatorParameters p;
  p.t_end_s = 0.02;  // inside the first half-cycle: slipping all the way
  const Oscillator block(p);
  CoulombWithWork scheme;
  TrajectoryRecorder recorder(output_grid(p.t_end_s, 1e-3));
  const RunResult r = run_fixed_step(block, scheme, 1e-7, recorder);

  ASSERT_EQ(recorder.layout.names.size(), block.state_size() + 1);
  EXPECT_EQ(recorder.layout.names.back(), "friction_work_J");
  std::ostringstream csv;
  write_trajectory_csv(csv, recorder);
  EXPECT_NE(csv.str().substr(0, csv.str().find('\n')).find("friction_work_J"), std::string::npos);

  // Spring and kinetic energy lost = work done against friction (c = 0).
  const double x = r.final_state[block.position_index()], v = r.final_state[block.velocity_index()];
  const double lost = 0.5 * p.stiffness_N_per_m * (p.initial_position_m * p.initial_position_m - x * x) -
                      0.5 * p.mass_kg * v * v;
  const double work = r.final_state.back();
  EXPECT_GT(lost, 0.0);
  EXPECT_NEAR(work, lost, 1e-4 * lost);
}
