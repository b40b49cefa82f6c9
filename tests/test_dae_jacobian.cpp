// The actuator's analytic DAE iteration matrix dF/dy + cj dF/dy' against
// central differences of its own residual, in every combination it claims.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "frictionlab/actuator.hpp"
#include "jacobian_cases.hpp"

using namespace frictionlab;

namespace {

void expect_matches_differences(const ActuatorParameters& p, bool stuck, const char* label) {
  const Actuator ode(p, JackModel::second_order);
  const auto dae = ode.dae_form();
  const std::size_t n = dae->state_size();
  const std::vector<double> scales = dae->state_scales();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  const double cj = 3.7e3, friction_N = 600.0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> y(n), yp(n);
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = unit(rng) * scales[i];
      yp[i] = unit(rng) * scales[i] * 100.0;
    }
    // Near the command so that the current is sometimes unsaturated.
    y[dae->position_index()] = 0.2 + (trial % 2 ? 1e-3 : 0.05) * unit(rng);
    const Instant at{0.1, 1};
    std::vector<double> analytic(n * n);
    ASSERT_TRUE(dae->residual_jacobian(at, y.data(), cj, stuck, analytic.data())) << label;
    std::vector<double> plus(n), minus(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double delta = 1e-7 * scales[j];
      // Column j of dF/d(state), state being y or y', scaled by weight.
      auto column = [&](std::vector<double>& state, double weight) {
        std::vector<double> column_values(n);
        const double saved = state[j];
        state[j] = saved + delta;
        dae->residual(at, y.data(), yp.data(), friction_N, stuck, plus.data());
        state[j] = saved - delta;
        dae->residual(at, y.data(), yp.data(), friction_N, stuck, minus.data());
        state[j] = saved;
        for (std::size_t i = 0; i < n; ++i) column_values[i] = weight * (plus[i] - minus[i]) / (2 * delta);
        return column_values;
      };
      const auto d_dy = column(y, 1.0);
      const auto d_dyp = column(yp, cj);
      for (std::size_t i = 0; i < n; ++i) {
        const double expected = d_dy[i] + d_dyp[i];
        const double got = analytic[i * n + j];
        EXPECT_NEAR(got, expected, 1e-5 * std::max(1.0, std::abs(expected)))
            << label << " trial " << trial << " row " << i << " column " << j;
      }
    }
  }
}

}  // namespace

TEST(DaeJacobian, MatchesDifferencesForTheLinearLawInSlipAndStuck) {
  ActuatorParameters p = frictionlab::testing::every_linear_term();
  expect_matches_differences(p, false, "linear slip");
  expect_matches_differences(p, true, "linear stuck");
  p.jack_mass_kg = 0.0;
  expect_matches_differences(p, false, "massless slip");
}

TEST(DaeJacobian, MatchesDifferencesWithCompressibleOilAndTheOrificeLaw) {
  ActuatorParameters p;
  p.bulk_modulus_Pa = 1e9;
  expect_matches_differences(p, false, "compressible");
  ActuatorParameters o;
  o.flow_law = FlowLaw::orifice;
  expect_matches_differences(o, false, "orifice");
  o.bulk_modulus_Pa = 1e10;
  expect_matches_differences(o, false, "orifice compressible");
}
