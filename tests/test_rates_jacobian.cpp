// The actuator's exact Jacobian of its rates (what kikuuwe-fixed linearises
// each step, and the stiffness indicators) against central differences, in
// every combination it claims, and its refusal where the model has a corner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "jacobian_cases.hpp"
#include "frictionlab/linearisation.hpp"

using namespace frictionlab;

namespace {

// Returns how many of the random states the Jacobian was given for.
// state_fraction: of each state's typical size, the random states' spread.
int expect_matches_differences(const ActuatorParameters& p, double distance_from_command_m, const char* label,
                               double state_fraction = 1.0) {
  const Actuator actuator(p, JackModel::second_order);
  const std::size_t n = actuator.state_size();
  const std::vector<double> scales = actuator.state_scales();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  const Instant at{0.1, 1};  // after the command step to 0.2 m
  int given = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = unit(rng) * scales[i] * state_fraction;
    y[actuator.position_index()] = 0.2 + distance_from_command_m * (1.0 + unit(rng));
    // A jack speed the spool's opening can feed: faster would need a load
    // pressure beyond the supply, a closed orifice edge (refused, tested below).
    const double spool = y[static_cast<std::size_t>(actuator.layout().spool_m)];
    y[actuator.velocity_index()] = (0.5 + unit(rng)) * p.flow_gain_m2_per_s * spool / p.piston_area_m2;
    Eigen::MatrixXd exact(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    if (!actuator.rates_jacobian(at, y.data(), exact.data())) continue;
    ++given;
    const Eigen::MatrixXd differences = slip_jacobian_by_differences(actuator, at, y.data());
    for (Eigen::Index j = 0; j < exact.cols(); ++j) {
      // Round-off in a difference quotient scales with the column's largest rate.
      const double column_size = differences.col(j).cwiseAbs().maxCoeff();
      for (Eigen::Index i = 0; i < exact.rows(); ++i)
        EXPECT_NEAR(exact(i, j), differences(i, j), 1e-6 * std::max(1.0, column_size))
            << label << " trial " << trial << " row " << i << " column " << j;
    }
  }
  return given;
}

}  // namespace

TEST(RatesJacobian, MatchesDifferencesForTheLinearLawWithTheCurrentFreeOrSaturated) {
  const ActuatorParameters p = frictionlab::testing::every_linear_term();
  // 1e-4 m from the command the current is below its limit, 0.1 m away beyond it.
  EXPECT_EQ(expect_matches_differences(p, 1e-4, "linear, current free"), 20);
  EXPECT_EQ(expect_matches_differences(p, 0.1, "linear, current saturated"), 20);
}

TEST(RatesJacobian, MatchesDifferencesWithCompressibleOilAndTheOrificeLaw) {
  ActuatorParameters p;
  p.bulk_modulus_Pa = 1e9;
  EXPECT_EQ(expect_matches_differences(p, 1e-4, "compressible"), 20);
  ActuatorParameters o;
  o.flow_law = FlowLaw::orifice;
  EXPECT_EQ(expect_matches_differences(o, 1e-4, "orifice", 0.1), 20);
  o.bulk_modulus_Pa = 1e10;
  EXPECT_EQ(expect_matches_differences(o, 1e-4, "orifice compressible", 0.1), 20);
}

TEST(RatesJacobian, IsRefusedAtTheCurrentLimitAndForTheFirstOrderJack) {
  ActuatorParameters p;
  // Chosen so that the current is exactly at its limit: 0.08 A/m x 0.125 m = 0.01 A
  // (the same binary digits scaled by 8).
  p.command_step_m = 0.25;
  p.amplifier_gain_A_per_m = 0.08;
  p.current_limit_A = 0.01;
  const Actuator second(p, JackModel::second_order);
  std::vector<double> y(second.state_size(), 0.0);
  y[second.position_index()] = 0.125;
  ASSERT_EQ(std::abs(second.unsaturated_current_A({0.1, 1}, y.data(), 0.0)), p.current_limit_A);
  std::vector<double> jacobian(y.size() * y.size());
  EXPECT_FALSE(second.rates_jacobian({0.1, 1}, y.data(), jacobian.data()));
  // A speed beyond what the spool's opening feeds: the incompressible orifice's
  // load pressure is past the supply, its edge closed.
  ActuatorParameters o;
  o.flow_law = FlowLaw::orifice;
  const Actuator orifice(o, JackModel::second_order);
  std::vector<double> fast(orifice.state_size(), 0.0);
  fast[static_cast<std::size_t>(orifice.layout().spool_m)] = 1e-3 * o.spool_max_m;
  fast[orifice.velocity_index()] = -o.flow_gain_m2_per_s * o.spool_max_m / o.piston_area_m2;
  std::vector<double> orifice_jacobian(fast.size() * fast.size());
  EXPECT_FALSE(orifice.rates_jacobian({0.1, 1}, fast.data(), orifice_jacobian.data()));
  const Actuator first(p, JackModel::first_order);
  std::vector<double> z(first.state_size(), 0.0);
  std::vector<double> first_jacobian(z.size() * z.size());
  EXPECT_FALSE(first.rates_jacobian({0.1, 1}, z.data(), first_jacobian.data()));
}

TEST(RatesJacobian, TheOscillatorsIsItsSpringAndDamperOverTheMass) {
  OscillatorParameters p;
  p.mass_kg = 0.3;
  p.damping_N_s_per_m = 7.0;
  const Oscillator block(p);
  const std::vector<double> y = {0.01, -0.2};
  Eigen::Matrix2d exact;
  ASSERT_TRUE(block.rates_jacobian({0.1, 0}, y.data(), exact.data()));
  EXPECT_EQ(exact(0, 0), 0.0);
  EXPECT_EQ(exact(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(exact(1, 0), -p.stiffness_N_per_m / p.mass_kg);
  EXPECT_DOUBLE_EQ(exact(1, 1), -p.damping_N_s_per_m / p.mass_kg);
  const Eigen::MatrixXd differences = slip_jacobian_by_differences(block, {0.1, 0}, y.data());
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(exact(i, j), differences(i, j), 1e-6 * std::abs(exact(1, 0)));
}
