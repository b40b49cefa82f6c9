// The paper's Figure 3 claims, asserted on what `frictionlab figure3` writes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "frictionlab/parameters.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

int run_cli(const std::string& args) {
  const std::string command = std::string(FRICTIONLAB_CLI) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::map<std::string, std::vector<double>> read_columns(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; std::getline(row, cell, ','); ++i) columns[names.at(i)].push_back(std::stod(cell));
  }
  return columns;
}

}  // namespace

// One figure3 run per test process, in a folder of its own (ctest -j runs the
// tests of this suite as separate processes side by side). A failed run throws,
// which fails the test that asked for it; nothing is skipped.
class Figure3 : public ::testing::Test {
 protected:
  struct Output {
    json summary;
    std::map<std::string, std::vector<double>> columns;
  };
  static const Output& output() {
    static const Output out = [] {
      const std::string dir = frictionlab::testing::temp("figure3_test");
      fs::remove_all(dir);
      if (run_cli("figure3 --out " + dir + " --no-plot") != 0) throw std::runtime_error("figure3 failed");
      Output o{json::parse(std::ifstream(dir + "/figure3.json")), read_columns(dir + "/figure3.csv")};
      fs::remove_all(dir);
      return o;
    }();
    return out;
  }
  static const json& curve(const std::string& column) {
    for (const auto& c : output().summary["curves"])
      if (c["column"] == column) return c;
    throw std::runtime_error("no curve " + column);
  }
};

TEST_F(Figure3, TheCsvHasTheTimeAndOneColumnPerCurveWithTheMassAsGiven) {
  for (const char* name : {"t_s", "first_order", "mass_0.1kg", "mass_1kg", "mass_10kg", "mass_100kg", "mass_1000kg"})
    EXPECT_EQ(output().columns.count(name), 1u) << name;
  EXPECT_EQ(output().columns.at("t_s").size(), 6001u);
  EXPECT_DOUBLE_EQ(output().columns.at("t_s").back(), 0.6);
}

TEST_F(Figure3, TheFirstOrderModelLiesOnTheLightestJackOverTheWholeRun) {
  // In slip the second-order jack lags the massless one by its time constant
  // M/Ceq; the speed never exceeds the no-load speed GQ xs_max / A, so the gap is
  // bounded by that speed times M/Ceq (1.7 um at 0.1 kg).
  const frictionlab::ActuatorParameters p;
  const double no_load_speed = p.flow_gain_m2_per_s * p.spool_max_m / p.piston_area_m2;
  const double bound = no_load_speed * 0.1 / frictionlab::equivalent_damping(p);
  const auto& first = output().columns.at("first_order");
  const auto& light = output().columns.at("mass_0.1kg");
  double worst = 0.0;
  for (std::size_t i = 0; i < first.size(); ++i) worst = std::max(worst, std::abs(first[i] - light[i]));
  EXPECT_LE(worst, bound);
  EXPECT_DOUBLE_EQ(curve("mass_0.1kg")["max_difference_from_first_order_m"].get<double>(), worst);
}

TEST_F(Figure3, ResponsesPackCloserToTheFirstOrderOneAsTheMassDecreases) {
  double previous = 0.0;
  for (const char* column : {"mass_0.1kg", "mass_1kg", "mass_10kg", "mass_100kg", "mass_1000kg"}) {
    const double gap = curve(column)["max_difference_from_first_order_m"].get<double>();
    EXPECT_GT(gap, previous) << column;
    previous = gap;
  }
}

TEST_F(Figure3, EveryCurveComesToRestWithAStaticErrorSetByFrictionAndTheLoopGain) {
  // K e = FDJ is where a forward creep ends (approached from above, never
  // reached); a stuck jack holds anywhere with K |e| <= FSJ. K = A GQ Ksv Kp / GP.
  const frictionlab::ActuatorParameters p;
  const double K = p.piston_area_m2 * p.flow_gain_m2_per_s * p.servovalve_gain_m_per_A * p.amplifier_gain_A_per_m /
                   frictionlab::pressure_flow_coefficient(p);
  const auto& bounds = output().summary["static_error_bounds"];
  EXPECT_NEAR(bounds["loop_stiffness_N_per_m"].get<double>(), K, 1e-6 * K);
  for (const auto& c : output().summary["curves"]) {
    const double e = c["static_error_m"].get<double>();
    EXPECT_LE(std::abs(e), p.static_friction_N / K) << c["column"];
    const bool reversed = std::any_of(c["events"].begin(), c["events"].end(),
                                      [](const json& ev) { return ev["to"] == "slip_backward"; });
    if (!reversed) {
      // Approached from above: within a micrometre of the creep limit by t_end.
      EXPECT_GE(e, p.dynamic_friction_N / K - 1e-12) << c["column"];
      EXPECT_LE(e, p.dynamic_friction_N / K + 1e-6) << c["column"];
    } else {
      EXPECT_EQ(c["final_mode"], "stuck") << c["column"];  // overshoots, reverses and sticks
    }
  }
  EXPECT_GT(curve("mass_1000kg")["overshoot_m"].get<double>(), 0.0);
}

TEST(Figure3Files, APngIsWrittenBesideTheCsvAndJson) {
  const std::string dir = frictionlab::testing::temp("figure3_png");
  fs::remove_all(dir);
  ASSERT_EQ(run_cli("figure3 --out " + dir + " --masses 0.1,1000"), 0);
  std::ifstream png(dir + "/figure3.png", std::ios::binary);
  char signature[8] = {};
  png.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  EXPECT_NO_THROW(json::parse(std::ifstream(dir + "/figure3.json")));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
}

TEST(Figure3Files, NothingIsWrittenWhenThePlotFails) {
  const std::string dir = frictionlab::testing::temp("figure3_failed_plot");
  fs::remove_all(dir);
  fs::create_directories(dir);
  setenv("FRICTIONLAB_PLOT_SCRIPT", "/nonexistent/plot.py", 1);
  EXPECT_NE(run_cli("figure3 --out " + dir + " --masses 1"), 0);
  unsetenv("FRICTIONLAB_PLOT_SCRIPT");
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Figure3Files, BadInputWritesNothing) {
  const std::string dir = frictionlab::testing::temp("figure3_bad_input");
  fs::remove_all(dir);
  EXPECT_EQ(run_cli("figure3 --out " + dir + " --masses 0.1,-1"), 2);
  EXPECT_EQ(run_cli("figure3 --out " + dir + " --set dynamic_friction_N=5000"), 2);
  EXPECT_TRUE(!fs::exists(dir) || fs::is_empty(dir));
}
