#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "frictionlab/actuator.hpp"
#include "frictionlab/options.hpp"
#include "frictionlab/parameter_table.hpp"
#include "frictionlab/run.hpp"
#include "support.hpp"

using namespace frictionlab;

namespace {

// The message of the InputError that f throws, or "" if it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Parameters, DefaultsAreTheContractsAndValid) {
  ActuatorParameters p;
  EXPECT_NO_THROW(validate(p));
  EXPECT_NEAR(pressure_flow_coefficient(p), 2.857142857e-11, 1e-19);
  EXPECT_NEAR(equivalent_damping(p), 35500.0, 1e-6);
  EXPECT_NEAR(leakage_coefficient(p), pressure_flow_coefficient(p) / 100.0, 1e-25);
  EXPECT_TRUE(incompressible(p));
}

TEST(Parameters, NegativeMassIsRejectedNamingTheFieldAndRange) {
  ActuatorParameters p;
  p.jack_mass_kg = -1.0;
  const std::string message = error_of([&] { validate(p); });
  EXPECT_NE(message.find("jack_mass_kg"), std::string::npos) << message;
  EXPECT_NE(message.find(">= 0"), std::string::npos) << message;
}

TEST(Parameters, NanMassIsRejected) {
  ActuatorParameters p;
  p.jack_mass_kg = std::nan("");
  EXPECT_NE(error_of([&] { validate(p); }).find("jack_mass_kg"), std::string::npos);
}

TEST(Parameters, DynamicFrictionAboveStaticIsRejected) {
  ActuatorParameters p;
  p.dynamic_friction_N = 1200.0;
  const std::string message = error_of([&] { validate(p); });
  EXPECT_NE(message.find("dynamic_friction_N"), std::string::npos) << message;
  EXPECT_NE(message.find("static_friction_N"), std::string::npos) << message;
}

TEST(Parameters, InfiniteBulkModulusIsIncompressibleButOtherInfinitiesAreNot) {
  ActuatorParameters p;
  set_parameter(p, "bulk_modulus_Pa", "inf");
  EXPECT_NO_THROW(validate(p));
  set_parameter(p, "piston_area_m2", "inf");
  EXPECT_NE(error_of([&] { validate(p); }).find("piston_area_m2"), std::string::npos);
}

TEST(Parameters, SetByNameParsesStrictly) {
  ActuatorParameters p;
  set_parameter(p, "jack_mass_kg", "0.1");
  EXPECT_DOUBLE_EQ(p.jack_mass_kg, 0.1);
  EXPECT_NE(error_of([&] { set_parameter(p, "jack_mass_kg", "0.1kg"); }).find("jack_mass_kg"), std::string::npos);
  EXPECT_NE(error_of([&] { set_parameter(p, "jack_mass_kg", "nan"); }).find("not a number"), std::string::npos);
  EXPECT_NE(error_of([&] { set_parameter(p, "jack_mass", "1"); }).find("unknown parameter 'jack_mass'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { set_parameter(p, "flow_law", "turbulent"); }).find("linear, orifice"),
            std::string::npos);
  set_parameter(p, "flow_law", "orifice");
  EXPECT_EQ(p.flow_law, FlowLaw::orifice);
}

TEST(Parameters, DerivedCoefficientsFollowTheirInputsUnlessSet) {
  ActuatorParameters p;
  p.supply_pressure_Pa = 42.0e6;
  EXPECT_NEAR(pressure_flow_coefficient(p), 0.6 * 1e-3 / 42.0e6, 1e-22);
  set_parameter(p, "pressure_flow_coefficient_m3_per_s_Pa", "1e-11");
  EXPECT_DOUBLE_EQ(pressure_flow_coefficient(p), 1e-11);
  EXPECT_DOUBLE_EQ(leakage_coefficient(p), 1e-13);
}

// What the sweep pins over a scenario: the value as parsed, a derived one
// left derived, a table file with its table.
TEST(Parameters, CopyByNameTakesTheTypedValue) {
  ActuatorParameters from, to;
  from.command_shape = CommandShape::table;
  from.command_table_file = "table.csv";
  from.command_table = {{0.0, 0.0}, {1.0, 0.001}};
  from.static_friction_N = 1234.5678901234;
  to.pressure_flow_coefficient_m3_per_s_Pa = 1e-11;
  for (const char* name : {"command_shape", "command_table_file", "static_friction_N",
                           "pressure_flow_coefficient_m3_per_s_Pa"})
    copy_parameter(to, from, name);
  EXPECT_EQ(to.command_shape, CommandShape::table);
  EXPECT_EQ(to.command_table_file, "table.csv");
  ASSERT_EQ(to.command_table.size(), 2u);
  EXPECT_EQ(to.command_table[1].value, 0.001);
  EXPECT_EQ(to.static_friction_N, 1234.5678901234);
  EXPECT_FALSE(to.pressure_flow_coefficient_m3_per_s_Pa.has_value());
  EXPECT_NE(error_of([&] { copy_parameter(to, from, "jack_mass"); }).find("unknown parameter"), std::string::npos);
}

TEST(Parameters, FirstOrderModelRefusesCompressibleOilAndTheOrificeLaw) {
  ActuatorParameters p;
  p.bulk_modulus_Pa = 1e9;
  EXPECT_NE(error_of([&] { Actuator(p, JackModel::first_order); }).find("first-order"), std::string::npos);
  p = ActuatorParameters{};
  p.flow_law = FlowLaw::orifice;
  EXPECT_NE(error_of([&] { Actuator(p, JackModel::first_order); }).find("flow_law"), std::string::npos);
}

TEST(Parameters, OscillatorNeedsAPositiveMass) {
  OscillatorParameters p;
  p.mass_kg = 0.0;
  EXPECT_NE(error_of([&] { validate(p); }).find("mass_kg"), std::string::npos);
}

TEST(Parameters, ConfigFileTakesTheSameNamesAndRejectsNan) {
  const std::string path = frictionlab::testing::temp("config.toml");
  {
    std::ofstream f(path);
    f << "jack_mass_kg = 10\nflow_law = \"orifice\"\nbulk_modulus_Pa = inf\n";
  }
  RunSpec spec;
  apply_config_file(spec, path);
  EXPECT_DOUBLE_EQ(spec.actuator.jack_mass_kg, 10.0);
  EXPECT_EQ(spec.actuator.flow_law, FlowLaw::orifice);
  {
    std::ofstream f(path);
    f << "jack_mass_kg = nan\n";
  }
  RunSpec bad;
  apply_config_file(bad, path);
  EXPECT_NE(error_of([&] { validate(bad.actuator); }).find("jack_mass_kg"), std::string::npos);
  {
    std::ofstream f(path);
    f << "jack_mass_kg = = 3\n";
  }
  EXPECT_NE(error_of([&] { apply_config_file(bad, path); }).find("--config"), std::string::npos);
}
