// Tightening the knob improves the answer, down to a stated floor: for every
// adaptive method, on the frictionless oscillator (its closed form) and on
// every scenario at two masses and two oils (against a tight reference), the
// error falls as rtol goes from 1e-6 to 1e-10 (docs/methods.md, "What
// tightening rtol buys").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "frictionlab/actuator.hpp"
#include "frictionlab/oscillator.hpp"
#include "frictionlab/scenarios.hpp"
#include "support.hpp"

using namespace frictionlab;
using frictionlab::testing::max_position_difference;
using frictionlab::testing::error_against_free_oscillation;
using frictionlab::testing::frictionless_oscillator;
using frictionlab::testing::run;

namespace {

const std::vector<double> kLadder = {1e-6, 1e-8, 1e-10};

// What --rtol alone gives: the absolute tolerance follows it (rtol / 100, at
// most 1e-10).
StrategySettings at(double rtol) {
  StrategySettings s;
  s.rtol = rtol;
  s.atol = default_atol_fraction(rtol);
  return s;
}

std::vector<std::string> adaptive_methods() {
  std::vector<std::string> names;
  for (const MethodInfo& m : methods())
    if (m.accuracy.name == "rtol") names.push_back(m.name);
  return names;
}

// The methods that integrate the Coulomb hybrid system: their tight reference
// is event-cvode's (each must converge onto the same answer, not only onto
// itself); the band and smooth laws converge onto their own models.
bool coulomb_hybrid(const std::string& method) {
  return method == "event-cvode" || method == "event-ida" || method == "event-arkode";
}

// Each hundredfold tightening must at least halve the error, and the four
// decades from 1e-6 to 1e-10 must divide it by at least 20, unless the
// tighter error is already under the floor: where the reference (or round-off
// over the run) stops telling. BDF's error is not proportional to rtol to
// better than a few times, so the bounds leave it that; a method that stalls
// (a missed event at two tolerances) or gets worse fails.
constexpr double kGainPerStep = 2.0, kGainOverLadder = 20.0;
// The closed form is exact: what is left is the integration's round-off over
// the run's 8 periods.
constexpr double kOscillatorFloor_m = 1e-11;
// The scenarios' reference (rtol 1e-12, atol 1e-14) agrees with event-ida's
// at the same tolerance to a few 1e-11 m; and at rtol 1e-6 and 1e-8 the
// absolute tolerance stays at 1e-10 of each state's scale, so a run whose
// error is already that small has nothing left to gain from rtol there.
constexpr double kScenarioFloor_m = 3e-10;

void expect_converges(const std::string& what, const std::vector<double>& errors, double floor_m) {
  // CONVERGENCE_TABLE=1 prints every row (docs/methods.md's table is made so).
  if (std::getenv("CONVERGENCE_TABLE") != nullptr) {
    std::printf("%s:", what.c_str());
    for (double e : errors) std::printf(" %.2e", e);
    std::printf("\n");
  }
  std::ostringstream shown;
  shown.precision(3);
  for (double e : errors) shown << ' ' << e;
  for (double e : errors) EXPECT_TRUE(std::isfinite(e)) << what;
  for (std::size_t i = 1; i < errors.size(); ++i)
    if (errors[i] > floor_m)
      EXPECT_LE(errors[i] * kGainPerStep, errors[i - 1])
          << what << ": rtol " << kLadder[i - 1] << " -> " << kLadder[i] << ", errors (m)" << shown.str() << ", floor "
          << floor_m;
  if (errors.back() > floor_m)
    EXPECT_LE(errors.back() * kGainOverLadder, errors.front()) << what << ": errors (m)" << shown.str();
}

}  // namespace

class Converges : public ::testing::TestWithParam<std::string> {};

// Without friction every method's model is the same linear oscillator,
// x0 cos(w t), whatever its law or band; the velocity zeros still restart
// the event-driven ones twice a period.
TEST_P(Converges, OnTheFrictionlessOscillatorsClosedForm) {
  const OscillatorParameters p = frictionless_oscillator();
  const Oscillator oscillator(p);
  std::vector<double> errors;
  for (double rtol : kLadder)
    errors.push_back(
        error_against_free_oscillation(p, run(*make_strategy(GetParam(), at(rtol)), oscillator, 1e-4).trajectory));
  expect_converges(GetParam() + " on the frictionless oscillator", errors, kOscillatorFloor_m);
  EXPECT_LT(errors.back(), 1e-8) << GetParam();
}

TEST_P(Converges, OnEveryScenarioAtTwoMassesAndTwoOils) {
  const std::string method = GetParam();
  StrategySettings tight = at(1e-12);
  tight.atol = 1e-14;
  for (const Scenario& scenario : scenarios())
    for (double mass_kg : {1.0, 100.0})
      for (double bulk_modulus_Pa : {1e9, std::numeric_limits<double>::infinity()}) {
        ActuatorParameters p = scenario_parameters(scenario.name);
        p.jack_mass_kg = mass_kg;
        p.bulk_modulus_Pa = bulk_modulus_Pa;
        const Actuator actuator(p, JackModel::second_order);
        const auto reference =
            run(*make_strategy(coulomb_hybrid(method) ? std::string("event-cvode") : method, tight), actuator, 1e-4);
        std::vector<double> errors;
        for (double rtol : kLadder)
          errors.push_back(max_position_difference(actuator, reference.trajectory,
                                                   run(*make_strategy(method, at(rtol)), actuator, 1e-4).trajectory));
        std::ostringstream what;
        what << method << " on " << scenario.name << " at " << mass_kg << " kg, " << bulk_modulus_Pa << " Pa";
        expect_converges(what.str(), errors, kScenarioFloor_m);
      }
}

INSTANTIATE_TEST_SUITE_P(AdaptiveMethods, Converges, ::testing::ValuesIn(adaptive_methods()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });
