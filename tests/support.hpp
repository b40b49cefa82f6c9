// Helpers shared by the tests: running a strategy, reading a trajectory, and the
// closed-form solution of the Coulomb oscillator.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "frictionlab/observer.hpp"
#include "frictionlab/oscillator.hpp"
#include "frictionlab/strategy.hpp"

namespace frictionlab::testing {

// Removes a test's scratch files once it has passed (a failed test's are left
// for a look), so that runs of the suite do not pile up files: every entry of
// the temporary folder named with the test's prefix, the program's own side
// files (a sweep's JSON beside its CSV) included.
class ScratchRemover : public ::testing::EmptyTestEventListener {
 public:
  void add_prefix(const std::string& prefix) {
    if (std::find(prefixes_.begin(), prefixes_.end(), prefix) == prefixes_.end()) prefixes_.push_back(prefix);
  }
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (!prefixes_.empty() && info.result() != nullptr && info.result()->Passed()) {
      std::error_code ignored;
      for (const auto& entry : std::filesystem::directory_iterator(::testing::TempDir(), ignored)) {
        const std::string name = entry.path().filename().string();
        for (const std::string& prefix : prefixes_)
          if (name.rfind(prefix, 0) == 0) std::filesystem::remove_all(entry.path(), ignored);
      }
    }
    prefixes_.clear();
  }

 private:
  std::vector<std::string> prefixes_;
};

inline ScratchRemover& scratch_remover() {
  // Owned by googletest's listener list once appended.
  static ScratchRemover* remover = [] {
    auto* created = new ScratchRemover;
    ::testing::UnitTest::GetInstance()->listeners().Append(created);
    return created;
  }();
  return *remover;
}

// A scratch path of the running test, unique per test and per process, so that
// ctest -j and two runs of the suite on one machine never share a file;
// removed (with whatever the test put under it) when the test passes.
inline std::string temp(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string tag = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : tag)
    if (c == '/') c = '_';
  const std::string prefix = tag + "." + std::to_string(::getpid()) + ".";
  scratch_remover().add_prefix(prefix);
  return ::testing::TempDir() + prefix + name;
}

// Tolerances of the adaptive methods: rtol, and the atol fraction alike.
inline StrategySettings tolerances(double rtol) {
  StrategySettings s;
  s.rtol = rtol;
  s.atol = rtol;
  return s;
}

// The registered methods, built as the command line builds them.
inline std::unique_ptr<Strategy> borello_fixed(double step_s) {
  StrategySettings s;
  s.step_s = step_s;
  return make_strategy("borello-fixed", s);
}
inline std::unique_ptr<Strategy> karnopp_fixed(double step_s, double band_m_per_s) {
  StrategySettings s;
  s.step_s = step_s;
  s.method_parameters["karnopp_band_m_per_s"] = band_m_per_s;
  return make_strategy("karnopp-fixed", s);
}
inline std::unique_ptr<Strategy> event_cvode(const StrategySettings& s) { return make_strategy("event-cvode", s); }
inline std::unique_ptr<Strategy> event_ida(const StrategySettings& s) { return make_strategy("event-ida", s); }

struct Run {
  RunResult result;
  TrajectoryRecorder trajectory;
};

inline Run run(const Strategy& strategy, const FrictionSystem& system, double dt_out_s) {
  TrajectoryRecorder recorder(output_grid(system.t_end_s(), dt_out_s));
  RunResult result = strategy.run(system, recorder);
  return {std::move(result), std::move(recorder)};
}

// Largest position difference between two runs recorded on the same grid.
inline double max_position_difference(const FrictionSystem& /*system*/, const TrajectoryRecorder& a,
                                      const TrajectoryRecorder& b) {
  const std::vector<double> xa = a.positions(), xb = b.positions();
  double worst = 0.0;
  for (std::size_t i = 0; i < xa.size() && i < xb.size(); ++i) worst = std::max(worst, std::abs(xa[i] - xb[i]));
  return worst;
}

// Without friction (and c = 0, a still belt) the oscillator is x0 cos(w t)
// whatever the method; the run's largest position error against it.
inline OscillatorParameters frictionless_oscillator() {
  OscillatorParameters p;
  p.static_friction_N = 0.0;
  p.dynamic_friction_N = 0.0;
  return p;
}
inline double error_against_free_oscillation(const OscillatorParameters& p, const TrajectoryRecorder& trajectory) {
  const double omega = std::sqrt(p.stiffness_N_per_m / p.mass_kg);
  double worst = 0.0;
  for (const auto& row : trajectory.rows)
    worst = std::max(worst, std::abs(row.state[0] - p.initial_position_m * std::cos(omega * row.t_s)));
  return worst;
}

// c = 0, still belt, released from rest at x0 with k|x0| > FS: each half-cycle
// is a cosine about +-FD/k, the amplitude falls by 2 FD/k per half-cycle at the
// unchanged half-period pi sqrt(m/k); motion stops at the first turning point
// where k|x| <= FS.
struct TurningPoint {
  double t_s;
  double x_m;
};

inline std::vector<TurningPoint> oscillator_turning_points(const OscillatorParameters& p) {
  std::vector<TurningPoint> points;
  const double half_period = M_PI * std::sqrt(p.mass_kg / p.stiffness_N_per_m);
  const double shift = 2.0 * p.dynamic_friction_N / p.stiffness_N_per_m;
  double x = p.initial_position_m;
  for (int n = 1; p.stiffness_N_per_m * std::abs(x) > p.static_friction_N; ++n) {
    x = -(std::abs(x) - shift) * (x > 0 ? 1.0 : -1.0);
    points.push_back({n * half_period, x});
  }
  return points;
}

// A system seen only through FrictionSystem: a strategy cannot know what it
// is, so a fixed-step loop runs it on the run-time layout and the virtual
// right-hand side. Without its Jacobian (give_jacobian = false), whoever
// needs one takes differences.
class ThroughTheInterface final : public FrictionSystem {
 public:
  explicit ThroughTheInterface(const FrictionSystem& a, bool give_jacobian = true)
      : a_(a), give_jacobian_(give_jacobian) {}
  std::string name() const override { return a_.name(); }
  std::size_t state_size() const override { return a_.state_size(); }
  std::vector<std::string> state_names() const override { return a_.state_names(); }
  std::vector<double> state_scales() const override { return a_.state_scales(); }
  void initial_state(double* y) const override { a_.initial_state(y); }
  double t_end_s() const override { return a_.t_end_s(); }
  std::vector<double> input_discontinuities_s() const override { return a_.input_discontinuities_s(); }
  bool has_inertia() const override { return a_.has_inertia(); }
  std::size_t position_index() const override { return a_.position_index(); }
  std::size_t velocity_index() const override { return a_.velocity_index(); }
  double mass_kg() const override { return a_.mass_kg(); }
  double equivalent_damping_N_s_per_m() const override { return a_.equivalent_damping_N_s_per_m(); }
  CoulombFriction friction() const override { return a_.friction(); }
  double stroke_limit_m() const override { return a_.stroke_limit_m(); }
  double surface_velocity_m_per_s() const override { return a_.surface_velocity_m_per_s(); }
  double active_force_N(Instant at, const double* y) const override { return a_.active_force_N(at, y); }
  void rates(Instant at, const double* y, double friction_N, double* dydt) const override {
    a_.rates(at, y, friction_N, dydt);
  }
  bool rates_jacobian(Instant at, const double* y, double* j) const override {
    return give_jacobian_ && a_.rates_jacobian(at, y, j);
  }

 private:
  const FrictionSystem& a_;
  bool give_jacobian_;
};

}  // namespace frictionlab::testing
