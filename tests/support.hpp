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

}  // namespace frictionlab::testing
