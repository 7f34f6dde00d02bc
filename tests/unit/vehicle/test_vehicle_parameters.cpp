// The YAML parameter file and its loader: the reference file restates the defaults, a variant changes what it
// lists, and bad files are rejected with the key named.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "vdt/config/config.hpp"
#include "vdt/vehicle/errors.hpp"
#include "vdt/vehicle/load_parameters.hpp"

namespace {

using namespace vdt;

vehicle::Kp2Parameters parse(const std::string& text) {
  const auto doc = config::Document::parse(text, "<test>");
  auto p = vehicle::load_kp2_parameters(doc.root());
  doc.reject_unknown_keys();
  return p;
}

TEST(VehicleParameters, ReferenceFileRestatesTheBuiltInDefaults) {
  const auto p = vehicle::load_kp2_parameters_file(std::string(VDT_SOURCE_DIR) + "/config/vehicles/kp2.yaml");
  const vehicle::Kp2Parameters d;
  EXPECT_EQ(p.mass_kg, d.mass_kg);
  EXPECT_EQ(p.inertia.ixz, d.inertia.ixz);
  EXPECT_EQ(p.inertia.convention, d.inertia.convention);
  EXPECT_EQ(p.cg_offset_m, d.cg_offset_m);
  EXPECT_NEAR(p.propulsion.tilt_actuators[0].rate_limit_rad_s,
              d.propulsion.tilt_actuators[0].rate_limit_rad_s, 1e-15);
  EXPECT_NEAR(p.surfaces.aileron_servo.max_position_rad, d.surfaces.aileron_servo.max_position_rad, 1e-15);
  EXPECT_EQ(p.propulsion.motor.reference_voltage_v, 16.8);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(p.propulsion.rotors[i].position_m, d.propulsion.rotors[i].position_m);
  ASSERT_EQ(p.gear.points_m.size(), d.gear.points_m.size());
  for (std::size_t i = 0; i < p.gear.points_m.size(); ++i) EXPECT_EQ(p.gear.points_m[i], d.gear.points_m[i]);
}

TEST(VehicleParameters, AVariantChangesOnlyWhatItLists) {
  const auto p = parse(
      "mass: {mass_kg: 13.2, cg_offset_m: [0.02, 0.0, 0.01], inertia_kgm2: {ixx: 0.9}}\n"
      "aero: {scale: {CD: 1.2}}\n"
      "actuators: {tilt: {rate_limit_deg_s: 20.0}, motor_time_constant_s: 0.07}\n");
  EXPECT_EQ(p.mass_kg, 13.2);
  EXPECT_EQ(p.inertia.ixx, 0.9);
  EXPECT_EQ(p.inertia.iyy, 2.073);
  EXPECT_EQ(p.cg_offset_m, Eigen::Vector3d(0.02, 0.0, 0.01));
  EXPECT_EQ(p.aero_scale.drag, 1.2);
  EXPECT_EQ(p.aero_scale.lift, 1.0);
  EXPECT_NEAR(p.propulsion.tilt_actuators[1].rate_limit_rad_s, 20.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(p.propulsion.motor.time_constant_s, 0.07);
}

TEST(VehicleParameters, UnknownAndOutOfRangeKeysAreRejectedByName) {
  try {
    parse("mass: {mass_kgs: 12.0}\n");
    FAIL() << "a misspelt key was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kgs"), std::string::npos) << e.what();
  }
  try {
    parse("mass: {mass_kg: -1.0}\n");
    FAIL() << "a negative mass was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(e.key().find("mass_kg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse("mass: {cg_offset_m: [0.0, 1.0]}\n"), config::ConfigError);
  EXPECT_THROW(parse("mass: {cg_offset_m: [0.0, 0.9, 0.0]}\n"), vehicle::VehicleParameterError);
  EXPECT_THROW(parse("gear: {points_m: [[0, 0, 0.2], [0.1, 0, 0.2]]}\n"), vehicle::VehicleParameterError);
}

}  // namespace
