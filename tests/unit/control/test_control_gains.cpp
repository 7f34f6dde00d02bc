// The gains file restates the defaults; bad files are rejected with the key named; the allocation's
// surface derivatives agree with the AeroDB.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vdt/control/errors.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/vehicle/aerodb_location.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;

const std::filesystem::path kFile = std::filesystem::path(VDT_SOURCE_DIR) / "config/control/kp2_gains.yaml";

void expect_rate_equal(const RateControlParams& a, const RateControlParams& b) {
  const AxisGains* x[3] = {&a.roll, &a.pitch, &a.yaw};
  const AxisGains* y[3] = {&b.roll, &b.pitch, &b.yaw};
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(x[k]->p, y[k]->p);
    EXPECT_DOUBLE_EQ(x[k]->i, y[k]->i);
    EXPECT_DOUBLE_EQ(x[k]->d, y[k]->d);
    EXPECT_DOUBLE_EQ(x[k]->ff, y[k]->ff);
    EXPECT_DOUBLE_EQ(x[k]->integral_limit, y[k]->integral_limit);
  }
  EXPECT_TRUE(a.torque_scale_nm.isApprox(b.torque_scale_nm));
  EXPECT_DOUBLE_EQ(a.derivative_cutoff_hz, b.derivative_cutoff_hz);
}

TEST(ControlGains, FileRestatesTheDefaults) {
  const ControlGains f = load_control_gains_file(kFile);
  const ControlGains d{};
  const double tol = 1e-12;
  EXPECT_DOUBLE_EQ(f.mc.position.xy_p, d.mc.position.xy_p);
  EXPECT_DOUBLE_EQ(f.mc.position.z_p, d.mc.position.z_p);
  EXPECT_DOUBLE_EQ(f.mc.position.xy_vel_max, d.mc.position.xy_vel_max);
  EXPECT_DOUBLE_EQ(f.mc.position.z_vel_max_up, d.mc.position.z_vel_max_up);
  EXPECT_DOUBLE_EQ(f.mc.position.z_vel_max_down, d.mc.position.z_vel_max_down);
  EXPECT_DOUBLE_EQ(f.mc.position.acc_hor_max, d.mc.position.acc_hor_max);
  EXPECT_DOUBLE_EQ(f.mc.position.acc_up_max, d.mc.position.acc_up_max);
  EXPECT_DOUBLE_EQ(f.mc.position.acc_down_max, d.mc.position.acc_down_max);
  EXPECT_DOUBLE_EQ(f.mc.velocity.xy_p, d.mc.velocity.xy_p);
  EXPECT_DOUBLE_EQ(f.mc.velocity.xy_i, d.mc.velocity.xy_i);
  EXPECT_DOUBLE_EQ(f.mc.velocity.xy_d, d.mc.velocity.xy_d);
  EXPECT_DOUBLE_EQ(f.mc.velocity.z_p, d.mc.velocity.z_p);
  EXPECT_DOUBLE_EQ(f.mc.velocity.z_i, d.mc.velocity.z_i);
  EXPECT_DOUBLE_EQ(f.mc.velocity.z_d, d.mc.velocity.z_d);
  EXPECT_DOUBLE_EQ(f.mc.velocity.derivative_cutoff_hz, d.mc.velocity.derivative_cutoff_hz);
  EXPECT_DOUBLE_EQ(f.mc.velocity.integral_max_mps2, d.mc.velocity.integral_max_mps2);
  EXPECT_DOUBLE_EQ(f.mc.thrust.hover_thrust, d.mc.thrust.hover_thrust);
  EXPECT_DOUBLE_EQ(f.mc.thrust.thrust_min, d.mc.thrust.thrust_min);
  EXPECT_DOUBLE_EQ(f.mc.thrust.thrust_max, d.mc.thrust.thrust_max);
  EXPECT_NEAR(f.mc.thrust.tilt_max_rad, d.mc.thrust.tilt_max_rad, tol);
  EXPECT_DOUBLE_EQ(f.mc.thrust.xy_thrust_margin, d.mc.thrust.xy_thrust_margin);
  EXPECT_DOUBLE_EQ(f.mc.attitude.roll_p, d.mc.attitude.roll_p);
  EXPECT_DOUBLE_EQ(f.mc.attitude.pitch_p, d.mc.attitude.pitch_p);
  EXPECT_DOUBLE_EQ(f.mc.attitude.yaw_p, d.mc.attitude.yaw_p);
  EXPECT_DOUBLE_EQ(f.mc.attitude.yaw_weight, d.mc.attitude.yaw_weight);
  EXPECT_NEAR(f.mc.attitude.roll_rate_max, d.mc.attitude.roll_rate_max, tol);
  EXPECT_NEAR(f.mc.attitude.pitch_rate_max, d.mc.attitude.pitch_rate_max, tol);
  EXPECT_NEAR(f.mc.attitude.yaw_rate_max, d.mc.attitude.yaw_rate_max, tol);
  expect_rate_equal(f.mc.rate, d.mc.rate);
  expect_rate_equal(f.fw.rate, d.fw.rate);
  const auto& ft = f.fw.tecs;
  const auto& dt = d.fw.tecs;
  for (auto [a, b] : {std::pair{ft.airspeed_trim_mps, dt.airspeed_trim_mps},
                      {ft.airspeed_min_mps, dt.airspeed_min_mps},
                      {ft.airspeed_max_mps, dt.airspeed_max_mps},
                      {ft.altitude_gain, dt.altitude_gain},
                      {ft.airspeed_gain, dt.airspeed_gain},
                      {ft.climb_max_mps, dt.climb_max_mps},
                      {ft.sink_max_mps, dt.sink_max_mps},
                      {ft.acceleration_max_mps2, dt.acceleration_max_mps2},
                      {ft.thrust_trim_n, dt.thrust_trim_n},
                      {ft.thrust_max_n, dt.thrust_max_n},
                      {ft.thrust_damping, dt.thrust_damping},
                      {ft.thrust_integral, dt.thrust_integral},
                      {ft.speed_weight, dt.speed_weight},
                      {ft.pitch_trim_rad, dt.pitch_trim_rad},
                      {ft.pitch_damping, dt.pitch_damping},
                      {ft.pitch_integral, dt.pitch_integral},
                      {ft.pitch_min_rad, dt.pitch_min_rad},
                      {ft.pitch_max_rad, dt.pitch_max_rad},
                      {ft.mass_kg, dt.mass_kg},
                      {f.fw.l1.period_s, d.fw.l1.period_s},
                      {f.fw.l1.damping, d.fw.l1.damping},
                      {f.fw.l1.roll_max_rad, d.fw.l1.roll_max_rad},
                      {f.fw.attitude.roll_time_constant_s, d.fw.attitude.roll_time_constant_s},
                      {f.fw.attitude.pitch_time_constant_s, d.fw.attitude.pitch_time_constant_s},
                      {f.fw.attitude.roll_rate_max, d.fw.attitude.roll_rate_max},
                      {f.fw.attitude.pitch_rate_max, d.fw.attitude.pitch_rate_max},
                      {f.fw.attitude.yaw_rate_max, d.fw.attitude.yaw_rate_max},
                      {f.fw.navigation.loiter_radius_m, d.fw.navigation.loiter_radius_m},
                      {f.fw.navigation.velocity_deadband_mps, d.fw.navigation.velocity_deadband_mps},
                      {f.fw.navigation.target_change_m, d.fw.navigation.target_change_m},
                      {f.fw.navigation.course_lock_rad, d.fw.navigation.course_lock_rad}}) {
    EXPECT_NEAR(a, b, tol);
  }
  const auto& fv = f.vtol;
  const auto& dv = d.vtol;
  for (auto [a, b] : {std::pair{fv.tilt_mc, dv.tilt_mc},
                      {fv.tilt_trans, dv.tilt_trans},
                      {fv.tilt_fw, dv.tilt_fw},
                      {fv.f_trans_dur_s, dv.f_trans_dur_s},
                      {fv.arsp_blend_mps, dv.arsp_blend_mps},
                      {fv.arsp_trans_mps, dv.arsp_trans_mps},
                      {fv.trans_min_tm_s, dv.trans_min_tm_s},
                      {fv.f_tr_ol_tm_s, dv.f_tr_ol_tm_s},
                      {fv.trans_timeout_s, dv.trans_timeout_s},
                      {fv.trans_p2_dur_s, dv.trans_p2_dur_s},
                      {fv.bt_tilt_dur_s, dv.bt_tilt_dur_s},
                      {fv.b_trans_dur_s, dv.b_trans_dur_s},
                      {fv.b_trans_ramp_s, dv.b_trans_ramp_s},
                      {fv.b_dec_mss, dv.b_dec_mss},
                      {fv.b_dec_i, dv.b_dec_i},
                      {fv.b_pitch_max_rad, dv.b_pitch_max_rad},
                      {fv.b_exit_speed_mps, dv.b_exit_speed_mps},
                      {fv.transition_pitch_rad, dv.transition_pitch_rad},
                      {fv.tilt_tolerance, dv.tilt_tolerance}}) {
    EXPECT_NEAR(a, b, tol);
  }
  const auto& fa = f.allocation;
  const auto& da = d.allocation;
  for (auto [a, b] : {std::pair{fa.aileron_max_rad, da.aileron_max_rad},
                      {fa.elevator_max_rad, da.elevator_max_rad},
                      {fa.rudder_max_rad, da.rudder_max_rad},
                      {fa.differential_tilt_max_rad, da.differential_tilt_max_rad},
                      {fa.cl_delta_a, da.cl_delta_a},
                      {fa.cm_delta_e, da.cm_delta_e},
                      {fa.cn_delta_r, da.cn_delta_r},
                      {fa.wing_area_m2, da.wing_area_m2},
                      {fa.span_m, da.span_m},
                      {fa.chord_m, da.chord_m},
                      {f.lift.cl0, d.lift.cl0},
                      {f.lift.cl_alpha, d.lift.cl_alpha},
                      {f.lift.cl_max, d.lift.cl_max},
                      {f.lift.min_airspeed_mps, d.lift.min_airspeed_mps}}) {
    EXPECT_NEAR(a, b, tol);
  }
  EXPECT_EQ(f.fw.navigation.loiter_direction, d.fw.navigation.loiter_direction);
  const auto& fm = f.modes;
  const auto& dm = d.modes;
  for (auto [a, b] : {std::pair{fm.takeoff_speed_mps, dm.takeoff_speed_mps},
                      {fm.takeoff_done_m, dm.takeoff_done_m},
                      {fm.land_speed_mps, dm.land_speed_mps},
                      {fm.waypoint_acceptance_m, dm.waypoint_acceptance_m},
                      {fm.default_speed_mps, dm.default_speed_mps},
                      {fm.yaw_rate_max, dm.yaw_rate_max},
                      {fm.hold_lock_speed_mps, dm.hold_lock_speed_mps},
                      {fm.land_detector.vertical_speed_max_mps, dm.land_detector.vertical_speed_max_mps},
                      {fm.land_detector.horizontal_speed_max_mps, dm.land_detector.horizontal_speed_max_mps},
                      {fm.land_detector.thrust_fraction, dm.land_detector.thrust_fraction},
                      {fm.land_detector.ground_contact_time_s, dm.land_detector.ground_contact_time_s},
                      {fm.land_detector.landed_time_s, dm.land_detector.landed_time_s},
                      {fm.land_detector.takeoff_height_m, dm.land_detector.takeoff_height_m}}) {
    EXPECT_NEAR(a, b, tol);
  }
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("vdt_control_" + name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

TEST(ControlGains, AVariantChangesOnlyWhatItLists) {
  const auto p = write_temp("variant", "multicopter:\n  attitude:\n    roll_p: 6.5\n");
  const ControlGains g = load_control_gains_file(p);
  EXPECT_DOUBLE_EQ(g.mc.attitude.roll_p, 6.5);
  EXPECT_DOUBLE_EQ(g.mc.attitude.pitch_p, ControlGains{}.mc.attitude.pitch_p);
  std::filesystem::remove(p);
  const auto ccw = write_temp("ccw",
                              "fixed_wing:\n  navigation:\n    loiter_direction: counter-clockwise\n"
                              "    loiter_radius_m: 200\n");
  const ControlGains c = load_control_gains_file(ccw);
  EXPECT_EQ(c.fw.navigation.loiter_direction, LoiterDirection::kCounterClockwise);
  EXPECT_DOUBLE_EQ(c.fw.navigation.loiter_radius_m, 200.0);
  EXPECT_DOUBLE_EQ(c.fw.navigation.velocity_deadband_mps, ControlGains{}.fw.navigation.velocity_deadband_mps);
  std::filesystem::remove(ccw);
}

TEST(ControlGains, RejectsMisspeltOutOfRangeAndInconsistentKeys) {
  const auto misspelt = write_temp("misspelt", "multicopter:\n  attitude:\n    rol_p: 6.5\n");
  try {
    load_control_gains_file(misspelt);
    FAIL() << "a misspelt key was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rol_p"), std::string::npos) << e.what();
  }
  const auto range = write_temp("range", "multicopter:\n  thrust:\n    tilt_max_deg: 120\n");
  try {
    load_control_gains_file(range);
    FAIL() << "an out-of-range tilt was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tilt_max_deg"), std::string::npos) << e.what();
  }
  // Each value in range, together inconsistent: blend speed above transition speed.
  const auto inconsistent = write_temp("inconsistent", "vtol:\n  arsp_blend_mps: 20\n  arsp_trans_mps: 15\n");
  try {
    load_control_gains_file(inconsistent);
    FAIL() << "an inconsistent set was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("arsp_trans_mps"), std::string::npos) << e.what();
  }
  const auto scale = write_temp("scale", "multicopter:\n  rate:\n    torque_scale_nm: [1, 2]\n");
  EXPECT_THROW(load_control_gains_file(scale), config::ConfigError);
  const auto direction = write_temp("direction", "fixed_wing:\n  navigation:\n    loiter_direction: left\n");
  try {
    load_control_gains_file(direction);
    FAIL() << "an unknown loiter direction was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loiter_direction"), std::string::npos) << e.what();
  }
  const auto tilt = write_temp("tilt", "allocation:\n  differential_tilt_max_deg: 40\n");
  try {
    load_control_gains_file(tilt);
    FAIL() << "an out-of-range differential tilt was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("differential_tilt_max_deg"), std::string::npos) << e.what();
  }
  const auto radius = write_temp("radius", "fixed_wing:\n  navigation:\n    loiter_radius_m: 2\n");
  EXPECT_THROW(load_control_gains_file(radius), config::ConfigError);
  for (const auto& p : {misspelt, range, inconsistent, scale, direction, tilt, radius})
    std::filesystem::remove(p);
  ControlGains bad;
  bad.mc.velocity.xy_p = -1.0;
  EXPECT_THROW(bad.validate(), ControlParameterError);
}

// The surface derivatives of the allocation come from the AeroDB at alpha = beta = 0 (25 m/s): checked
// against the database by central differences, so a regenerated AeroDB that moves them fails here.
TEST(ControlGains, SurfaceDerivativesMatchTheAeroDb) {
  const auto db = vehicle::load_default_kp2_aerodb();
  const AllocatorParams a{};
  aero::AeroQuery q;
  q.mach = 25.0 / 340.294;
  const double h = 0.02;
  auto diff = [&](auto set, auto coefficient) {
    aero::AeroQuery p = q, m = q;
    set(p, h);
    set(m, -h);
    return (coefficient(db->evaluate(p)) - coefficient(db->evaluate(m))) / (2 * h);
  };
  const double cl_da = diff([](aero::AeroQuery& x, double v) { x.delta_a = v; }, [](const aero::Coefficients& c) { return c.Cl; });
  const double cm_de = diff([](aero::AeroQuery& x, double v) { x.delta_e = v; }, [](const aero::Coefficients& c) { return c.Cm; });
  const double cn_dr = diff([](aero::AeroQuery& x, double v) { x.delta_r = v; }, [](const aero::Coefficients& c) { return c.Cn; });
  std::printf("AeroDB: Cl_da %.4f Cm_de %.4f Cn_dr %.4f (allocation %.4f %.4f %.4f)\n", cl_da, cm_de, cn_dr,
              a.cl_delta_a, a.cm_delta_e, a.cn_delta_r);
  EXPECT_NEAR(a.cl_delta_a, cl_da, 0.1 * std::fabs(cl_da));
  EXPECT_NEAR(a.cm_delta_e, cm_de, 0.1 * std::fabs(cm_de));
  EXPECT_NEAR(a.cn_delta_r, cn_dr, 0.1 * std::fabs(cn_dr));
}

}  // namespace
