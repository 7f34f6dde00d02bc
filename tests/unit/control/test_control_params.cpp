// The parameter tables of libs/control: the KP-2 gains file loads to the values it gave before the tables
// (figures printed by the code before the change, %.17g), a degree-per-second key is bounded and reported in
// deg/s (the 600 deg/s bug of issue 18), rules are reported at the line of the key, sets built in code are
// checked by the same table, and docs/CONTROL_PARAMETERS.md is what the tables give.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "vdt/control/attitude_control.hpp"
#include "vdt/control/errors.hpp"
#include "vdt/control/fw_attitude_control.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/control/param_table.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;

const std::filesystem::path kSource(VDT_SOURCE_DIR);

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("vdt_control_params_" + name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ControlParams, KpTwoGainsFileLoadsToTheValuesBeforeTheTables) {
  const ControlGains g = load_control_gains_file(kSource / "config/control/kp2_gains.yaml");
  // Printed from the loader of commit 4792c67 (before the tables), bit for bit.
  EXPECT_EQ(g.mc.position.xy_p, 0.94999999999999996);
  EXPECT_EQ(g.mc.thrust.hover_thrust, 0.42999999999999999);
  EXPECT_EQ(g.mc.thrust.tilt_max_rad, 0.78539816339744828);
  EXPECT_EQ(g.mc.attitude.roll_rate_max, 3.839724354387525);
  EXPECT_EQ(g.mc.attitude.yaw_rate_max, 3.4906585039886591);
  EXPECT_EQ(g.mc.rate.pitch.i, 2.5);
  EXPECT_EQ(g.mc.rate.torque_scale_nm.z(), 4.0);
  EXPECT_EQ(g.fw.rate.torque_scale_nm.z(), 5.0);
  EXPECT_EQ(g.fw.rate.roll.ff, 0.10000000000000001);
  EXPECT_EQ(g.fw.tecs.pitch_min_rad, -0.26179938779914941);
  EXPECT_EQ(g.fw.tecs.mass_kg, 11.827999999999999);
  EXPECT_EQ(g.fw.l1.roll_max_rad, 0.52359877559829882);
  EXPECT_EQ(g.fw.attitude.roll_rate_max, 1.0471975511965976);
  EXPECT_EQ(g.fw.attitude.yaw_rate_max, 0.78539816339744828);
  EXPECT_EQ(g.fw.navigation.course_lock_rad, 0.087266462599716474);
  EXPECT_EQ(g.fw.navigation.loiter_direction, LoiterDirection::kClockwise);
  EXPECT_EQ(g.vtol.b_pitch_max_rad, 0.29670597283903605);
  EXPECT_EQ(g.vtol.transition_pitch_rad, 0.069813170079773182);
  EXPECT_EQ(g.allocation.rudder_max_rad, 0.087266462599716474);
  EXPECT_EQ(g.allocation.cm_delta_e, -1.4099999999999999);
  EXPECT_EQ(g.modes.yaw_rate_max, 0.78539816339744828);
  EXPECT_EQ(g.modes.land_detector.thrust_fraction, 0.75);
  EXPECT_NO_THROW(g.validate());
  EXPECT_NO_THROW(ControlGains{}.validate());
}

// The bug of issue 18: the loader allowed 0..1000 deg/s, the check refused above 10 rad/s (573 deg/s) with a
// message in radians under the degree-named key.
TEST(ControlParams, YawRateOfSixHundredDegPerSecondLoads) {
  const auto p = write_temp("yaw600",
                            "modes:\n  yaw_rate_max_deg_s: 600\n"
                            "fixed_wing:\n  attitude:\n    yaw_rate_max_deg_s: 600\n");
  ControlGains g;
  ASSERT_NO_THROW(g = load_control_gains_file(p));
  EXPECT_EQ(g.modes.yaw_rate_max, 600.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(g.fw.attitude.yaw_rate_max, 600.0 * std::numbers::pi / 180.0);
  EXPECT_NO_THROW(g.validate());
  EXPECT_NO_THROW(FwAttitudeControl{g.fw.attitude});
  std::filesystem::remove(p);
}

TEST(ControlParams, AnOutOfRangeRateIsRefusedInDegPerSecondWithFileLineAndKey) {
  const auto p = write_temp("yaw1200", "# a variant\nmodes:\n  yaw_rate_max_deg_s: 1200\n");
  try {
    load_control_gains_file(p);
    FAIL() << "1200 deg/s was accepted";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), p.string()) << what;
    EXPECT_EQ(e.line(), 3) << what;
    EXPECT_EQ(e.key(), "modes.yaw_rate_max_deg_s") << what;
    EXPECT_TRUE(contains(what, "1200 deg/s")) << what;
    EXPECT_TRUE(contains(what, "[0, 1000] deg/s")) << what;
    EXPECT_FALSE(contains(what, "rad")) << what;
  }
  std::filesystem::remove(p);
}

TEST(ControlParams, ASetBuiltInCodeIsCheckedByTheSameTableInTheKeysUnit) {
  AttitudeControlParams a;
  a.yaw_rate_max = 20.0;  // rad/s = 1145.9 deg/s
  try {
    AttitudeControl c(a);
    FAIL() << "20 rad/s was accepted";
  } catch (const ControlParameterError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.parameter(), "multicopter.attitude.yaw_rate_max_deg_s");
    EXPECT_NEAR(e.value(), 1145.92, 0.01);
    EXPECT_TRUE(contains(what, "1145.92 deg/s")) << what;
    EXPECT_TRUE(contains(what, "[0, 1000] deg/s")) << what;
  }
  RateControlParams r = ControlGains{}.mc.rate;
  r.torque_scale_nm.y() = 0.0;
  try {
    r.validate("multicopter.rate");
    FAIL() << "a zero torque scale was accepted";
  } catch (const ControlParameterError& e) {
    EXPECT_EQ(e.parameter(), "multicopter.rate.torque_scale_nm[1]") << e.what();
  }
  TecsParams t;
  t.pitch_trim_rad = 0.5;  // 28.6 deg, within its own bounds, above pitch_max (15 deg)
  try {
    t.validate();
    FAIL() << "a pitch trim above the pitch limit was accepted";
  } catch (const ControlParameterError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.parameter(), "fixed_wing.tecs.pitch_trim_deg") << what;
    EXPECT_TRUE(contains(what, "28.6479 deg")) << what;
    EXPECT_TRUE(contains(what, "fixed_wing.tecs.pitch_max_deg (15 deg)")) << what;
  }
  FwNavigationParams n;
  n.loiter_direction = static_cast<LoiterDirection>(0);
  EXPECT_THROW(n.validate(), ControlParameterError);
}

TEST(ControlParams, ABrokenRuleIsReportedAtTheLineOfItsKey) {
  const auto p =
      write_temp("rule", "fixed_wing:\n  tecs:\n    airspeed_max_mps: 30\n    airspeed_trim_mps: 35\n");
  try {
    load_control_gains_file(p);
    FAIL() << "a trim airspeed above the maximum was accepted";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), 4) << what;
    EXPECT_EQ(e.key(), "fixed_wing.tecs.airspeed_trim_mps") << what;
    EXPECT_TRUE(contains(what, "at most fixed_wing.tecs.airspeed_max_mps (30 m/s)")) << what;
  }
  // The key the rule names keeps its default: reported at the line of the key the file sets.
  const auto q = write_temp("rule_default", "fixed_wing:\n  tecs:\n    airspeed_min_mps: 28\n");
  try {
    load_control_gains_file(q);
    FAIL() << "a minimum airspeed above the default trim was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_TRUE(contains(e.what(), "fixed_wing.tecs.airspeed_trim_mps (default 25 m/s)")) << e.what();
  }
  std::filesystem::remove(p);
  std::filesystem::remove(q);
}

TEST(ControlParams, EveryKeyOfTheGainsFileHasOneRowAndEveryRowIsInTheFile) {
  ParamDoc doc;
  document_params(ControlGains::table(), ControlGains{}, "", doc);
  std::set<std::string> rows;
  for (const auto& s : doc)
    for (const auto& r : s.rows)
      EXPECT_TRUE(rows.insert(s.path + "." + r.key).second) << s.path << "." << r.key;
  // Every row is restated in kp2_gains.yaml (the file loads with unknown keys rejected, so the converse
  // holds).
  const auto file = config::Document::load_file(kSource / "config/control/kp2_gains.yaml");
  for (const auto& key : rows) {
    // A chain, not an assigned Node: assigning a YAML::Node overwrites the node it refers to.
    std::vector<config::Node> chain{file.root()};
    std::string rest = key;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
      ASSERT_TRUE(chain.back().has(rest.substr(0, dot))) << key;
      chain.push_back(chain.back().child(rest.substr(0, dot)));
      rest = rest.substr(dot + 1);
    }
    EXPECT_TRUE(chain.back().has(rest)) << key << " is not in kp2_gains.yaml";
  }
}

TEST(ControlParams, TheCommittedReferenceIsWhatTheTablesGive) {
  const auto path = kSource / "docs/CONTROL_PARAMETERS.md";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_TRUE(committed.str() == control_parameters_markdown())
      << "docs/CONTROL_PARAMETERS.md differs from the parameter tables; regenerate it with\n"
         "  build/bin/control-params-doc --output docs/CONTROL_PARAMETERS.md";
}

}  // namespace
