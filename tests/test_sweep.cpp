// The study harness: what it runs, what it measures, and that a case is a pure
// function of its settings (parallel = serial, cached = fresh).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

#include "frictionlab/sweep.hpp"
#include "support.hpp"

using namespace frictionlab;

namespace {

SweepConfig small_oscillator_sweep() {
  SweepConfig c;
  c.systems = {SystemKind::oscillator};
  c.models = {JackModel::second_order};
  c.masses_kg = {1.0};
  c.bulk_moduli_Pa = {INFINITY};
  c.ladders["step_s"] = {4e-6, 2e-6, 1e-6};
  c.ladders["rtol"] = {1e-5, 1e-7, 1e-9};
  // The methods with friction events (every reference event must be matched).
  c.methods = {"borello-fixed", "karnopp-fixed", "event-cvode", "event-ida", "event-arkode"};
  c.repeats = 1;
  return c;
}

const SweepRow& find(const std::vector<SweepRow>& rows, const std::string& method, const std::string& setting) {
  for (const auto& r : rows)
    if (r.sweep_case.spec.method == method && r.sweep_case.accuracy_setting == setting) return r;
  throw std::runtime_error("no row " + method + " " + setting);
}

std::string csv_without_wall_time(const std::vector<SweepRow>& rows) {
  std::vector<SweepRow> copy = rows;
  for (auto& r : copy) r.wall_s = NAN;
  std::ostringstream out;
  write_sweep_csv(out, copy);
  return out.str();
}

}  // namespace

TEST(Sweep, OnlyCombinationsThatApplyAreCasesAndTheRestAreListedOnceWithTheirReason) {
  SweepConfig c;
  c.scenarios = {"figure3-step"};
  c.masses_kg = {1.0};
  c.bulk_moduli_Pa = {1e9, INFINITY};
  c.ladders["step_s"] = {1e-5};
  c.ladders["rtol"] = {1e-6};
  c.methods = {"borello-fixed", "karnopp-fixed", "event-cvode", "event-ida", "event-arkode"};
  const SweepPlan plan = plan_sweep(c);
  // Actuator second order: 5 methods x 2 moduli; first order: incompressible
  // only, without karnopp-fixed (it needs the speed as a state); oscillator:
  // second order, incompressible only.
  EXPECT_EQ(plan.cases.size(), 10u + 4u + 5u);
  for (const auto& k : plan.cases) {
    if (k.spec.system == SystemKind::oscillator) {
      EXPECT_EQ(k.spec.model, JackModel::second_order);
      EXPECT_FALSE(std::isfinite(k.bulk_modulus_Pa));
    }
    if (k.spec.model == JackModel::first_order) {
      EXPECT_FALSE(std::isfinite(k.bulk_modulus_Pa));
      EXPECT_NE(k.spec.method, "karnopp-fixed");
    }
  }
  long excluded = 0;
  for (const auto& e : plan.not_applicable) {
    EXPECT_FALSE(e.reason.empty()) << e.what;
    excluded += e.combinations;
  }
  EXPECT_EQ(plan.cases.size() + static_cast<std::size_t>(excluded), 2u * 2u * 5u * 1u * 2u);
}

TEST(Sweep, AMethodsOwnParameterIsAnAxis) {
  SweepConfig c;
  c.systems = {SystemKind::oscillator};
  c.models = {JackModel::second_order};
  c.methods = {"karnopp-fixed", "borello-fixed"};
  c.masses_kg = {1.0};
  c.bulk_moduli_Pa = {INFINITY};
  c.ladders["step_s"] = {1e-5, 1e-6};
  c.method_parameter_axes["karnopp_band_m_per_s"] = {1e-4, 1e-3};
  const SweepPlan plan = plan_sweep(c);
  ASSERT_EQ(plan.cases.size(), 2u * 2u + 2u);
  std::set<std::string> labels;
  for (const auto& k : plan.cases)
    if (k.spec.method == "karnopp-fixed") {
      labels.insert(k.method_setting);
      EXPECT_EQ(k.spec.settings.method_parameters.at("karnopp_band_m_per_s"),
                k.method_setting == "karnopp_band_m_per_s=0.001" ? 1e-3 : 1e-4);
    } else {
      EXPECT_EQ(k.method_setting, "");
    }
  EXPECT_EQ(labels, (std::set<std::string>{"karnopp_band_m_per_s=0.0001", "karnopp_band_m_per_s=0.001"}));
  // Run, each against the one reference of its system (a band is not the reference's business);
  // the wider band creeps further from it.
  c.repeats = 1;
  const SweepResult result = run_sweep(c, nullptr);
  double narrow = NAN, wide = NAN;
  for (const auto& r : result.rows) {
    EXPECT_EQ(r.status, RunStatus::ok) << r.status_detail;
    if (r.sweep_case.method_setting == "karnopp_band_m_per_s=0.0001" && r.sweep_case.accuracy_setting == "h=1e-06")
      narrow = r.err_linf_m;
    if (r.sweep_case.method_setting == "karnopp_band_m_per_s=0.001" && r.sweep_case.accuracy_setting == "h=1e-06")
      wide = r.err_linf_m;
  }
  EXPECT_LT(narrow, wide);
}

TEST(Sweep, EventMatchingCountsMissedAndSpuriousEventsSeparately) {
  const std::vector<ModeEvent> reference = {{0.1, FrictionMode::stuck, FrictionMode::slip_forward, "breakaway"},
                                            {0.5, FrictionMode::slip_forward, FrictionMode::stuck, "velocity_zero"}};
  const std::vector<ModeEvent> run = {{0.1001, FrictionMode::stuck, FrictionMode::slip_forward, "breakaway"},
                                      {0.3, FrictionMode::slip_forward, FrictionMode::slip_backward, "velocity_zero"}};
  const Metrics m = compare_to_reference({0.0, 1.0, 2.0}, run, {0.0, 1.5, 2.0}, reference);
  EXPECT_EQ(m.matched, 1);
  EXPECT_EQ(m.spurious, 1);
  EXPECT_EQ(m.missed, 1);
  EXPECT_NEAR(m.event_time_err_s, 1e-4, 1e-12);
  EXPECT_DOUBLE_EQ(m.err_linf_m, 0.5);
  EXPECT_NEAR(m.err_rms_m, 0.5 / std::sqrt(3.0), 1e-15);
  EXPECT_DOUBLE_EQ(m.err_final_m, 0.0);
}

TEST(Sweep, ErrorsFallAlongEachAccuracyLadderAgainstATrustedReference) {
  const SweepResult result = run_sweep(small_oscillator_sweep(), nullptr);
  for (const auto& r : result.rows) {
    EXPECT_EQ(r.status, RunStatus::ok) << r.sweep_case.spec.method << " " << r.sweep_case.accuracy_setting;
    EXPECT_LT(r.reference_trust_m, 1e-9);
    EXPECT_EQ(r.events_missed + r.events_spurious, 0) << r.sweep_case.accuracy_setting;
  }
  for (const char* method : {"event-cvode", "event-ida"}) {
    EXPECT_LT(find(result.rows, method, "rtol=1e-07").err_linf_m, find(result.rows, method, "rtol=1e-05").err_linf_m);
    EXPECT_LT(find(result.rows, method, "rtol=1e-09").err_linf_m, find(result.rows, method, "rtol=1e-07").err_linf_m);
  }
  // The fixed-step scheme is first order: halving h halves the error.
  const double e4 = find(result.rows, "borello-fixed", "h=4e-06").err_linf_m;
  const double e2 = find(result.rows, "borello-fixed", "h=2e-06").err_linf_m;
  const double e1 = find(result.rows, "borello-fixed", "h=1e-06").err_linf_m;
  EXPECT_NEAR(std::log2(e4 / e2), 1.0, 0.25);
  EXPECT_NEAR(std::log2(e2 / e1), 1.0, 0.25);
}

TEST(Sweep, ParallelRunsGiveTheSerialResults) {
  SweepConfig c = small_oscillator_sweep();
  c.jobs = 1;
  const auto serial = run_sweep(c, nullptr);
  c.jobs = 2;
  const auto parallel = run_sweep(c, nullptr);
  EXPECT_EQ(csv_without_wall_time(serial.rows), csv_without_wall_time(parallel.rows));
}

TEST(Sweep, ACachedReferenceGivesTheSameResultsAsAFreshOne) {
  SweepConfig c = small_oscillator_sweep();
  c.methods = {"event-cvode"};
  c.cache_dir = frictionlab::testing::temp("reference_cache");
  std::filesystem::remove_all(c.cache_dir);
  const auto fresh = run_sweep(c, nullptr);
  EXPECT_FALSE(std::filesystem::is_empty(c.cache_dir));
  const auto cached = run_sweep(c, nullptr);
  EXPECT_EQ(csv_without_wall_time(fresh.rows), csv_without_wall_time(cached.rows));
  std::filesystem::remove_all(c.cache_dir);
}

TEST(Sweep, TheFirstOrderModelIsAsGoodASubstituteAsTheJackIsLight) {
  // Its error against the true (second-order) response is the jack's lag v M / Ceq:
  // proportional to the mass and below the no-load speed times M / Ceq.
  SweepConfig c;
  c.systems = {SystemKind::actuator};
  c.scenarios = {"figure3-step"};
  c.models = {JackModel::first_order};
  c.methods = {"event-cvode"};
  c.masses_kg = {0.01, 0.1, 1.0};
  c.bulk_moduli_Pa = {INFINITY};
  c.ladders["rtol"] = {1e-10};
  c.repeats = 1;
  c.jobs = 2;
  const auto result = run_sweep(c, nullptr);
  const ActuatorParameters p;
  const double no_load_speed = p.flow_gain_m2_per_s * p.spool_max_m / p.piston_area_m2;
  double previous = 0.0;
  for (const auto& r : result.rows) {
    ASSERT_EQ(r.status, RunStatus::ok);
    const double bound = no_load_speed * r.sweep_case.mass_kg / equivalent_damping(p);
    EXPECT_LE(r.model_err_linf_m, bound) << r.sweep_case.mass_kg;
    EXPECT_GT(r.model_err_linf_m, 0.5 * bound) << r.sweep_case.mass_kg;
    EXPECT_GT(r.model_err_linf_m, previous);
    previous = r.model_err_linf_m;
  }
}

TEST(Sweep, AFixedStepBeyondTheStabilityBoundIsReportedUnstable) {
  SweepConfig c;
  c.systems = {SystemKind::actuator};
  c.scenarios = {"figure3-step"};
  c.models = {JackModel::second_order};
  c.methods = {"borello-fixed"};
  c.masses_kg = {0.1};
  c.bulk_moduli_Pa = {INFINITY};
  c.ladders["step_s"] = {1e-5, 1e-6};  // the bound is 2M/Ceq = 5.6 us
  c.repeats = 1;
  const auto result = run_sweep(c, nullptr);
  EXPECT_EQ(result.rows[0].status, RunStatus::unstable);
  EXPECT_EQ(result.rows[1].status, RunStatus::ok);
  EXPECT_NEAR(result.rows[0].explicit_step_bound_s, 2 * 0.1 / equivalent_damping(ActuatorParameters{}), 1e-8);
}

TEST(Sweep, AnExplicitStepThatAmplifiesTheUndampedSpringIsReportedDivergedNotOk) {
  // The 1 g block on its 1e4 N/m spring, undamped: omega = 3162 rad/s. Forward
  // Euler amplifies an undamped mode at every step (by sqrt(1 + (h omega)^2));
  // the eigenvalue bound, which counts only decaying modes, says nothing. At h
  // = 3e-5 s friction still holds the growth (a 4.5 cm error, inaccurate but an
  // answer); at h = 1e-4 s it does not, and the block flies off to 1e96 m.
  SweepConfig c;
  c.systems = {SystemKind::oscillator};
  c.models = {JackModel::second_order};
  c.methods = {"borello-fixed"};
  c.masses_kg = {0.001};
  c.bulk_moduli_Pa = {INFINITY};
  c.ladders["step_s"] = {1e-4, 3e-5};
  c.repeats = 1;
  const auto result = run_sweep(c, nullptr);
  ASSERT_EQ(result.rows.size(), 2u);
  const SweepRow& diverged = find(result.rows, "borello-fixed", "h=0.0001");
  EXPECT_EQ(diverged.status, RunStatus::unstable);
  EXPECT_NE(diverged.status_detail.find("diverged"), std::string::npos) << diverged.status_detail;
  EXPECT_GT(diverged.err_linf_m, 1e3);
  const SweepRow& held = find(result.rows, "borello-fixed", "h=3e-05");
  EXPECT_EQ(held.status, RunStatus::ok) << held.status_detail;
  EXPECT_GT(held.err_linf_m, 1e-2);
  EXPECT_LT(held.err_linf_m, 0.1);
}

TEST(Sweep, AConfigFileSelectsSubsetsAndPinsParameters) {
  SweepConfig c;
  apply_sweep_config_file(c, std::string(FRICTIONLAB_SOURCE_DIR) + "/examples/sweep-small-masses.toml");
  EXPECT_EQ(c.systems, std::vector<SystemKind>{SystemKind::actuator});
  EXPECT_EQ(c.methods, (std::vector<std::string>{"borello-fixed", "event-cvode"}));
  EXPECT_EQ(c.masses_kg.size(), 4u);
  EXPECT_TRUE(std::isinf(c.bulk_moduli_Pa.at(0)));
  EXPECT_DOUBLE_EQ(c.actuator.load_force_N, 200.0);
  const std::string bad = frictionlab::testing::temp("bad_sweep.toml");
  std::ofstream(bad) << "masses = [1, 2]\nmass_list = 3\n";
  try {
    apply_sweep_config_file(c, bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_list"), std::string::npos);
  }
}
