// The fleet scenario end to end with real processes: vdt-scenario starts one vehicle-sim with four aircraft
// (free UDP ports), one flight-dynamics with four twins, one d2p-gateway streaming all four, the recorder and
// the vr-renderer (saving a few frames), engages all four, flies them side by side, and cuts the radio link of
// one of them (kp2-2) for 3 s. Judged per vehicle: kp2-2 fails safe on its own and is engaged again; the other
// three fly through it undisturbed (engaged, link up, 30 Hz every second); every vehicle's twin and aircraft
// stay in step at their own offset; the report has a row per vehicle and the fleet's worst case.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vdt/testing/child_process.hpp"
#include "vdt/testing/files.hpp"

namespace {
namespace fs = std::filesystem;
using vdt::testing::copy_config;
using vdt::testing::log_tails;
using vdt::testing::program_path;
using vdt::testing::read_text;

class FleetScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    vdt::testing::clean_shared_memory(vdt::testing::test_domain_id());
    dir_ = fs::temp_directory_path() / ("vdt_fleet_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string data = std::string(VDT_BINARY_DIR) + "/data/";
    const std::string cfg = std::string(VDT_SOURCE_DIR) + "/config/";
    copy_config(dir_, "flight-dynamics.yaml", {{"../build/data/", data}, {"gains: control/", "gains: " + cfg + "control/"}});
    copy_config(dir_, "aerodb-service.yaml", {{"../build/data/", data}, {"../data/", std::string(VDT_SOURCE_DIR) + "/data/"}});
    copy_config(dir_, "vehicle-sim.yaml", {{"vehicle_file: vehicles/", "vehicle_file: " + cfg + "vehicles/"}});
    copy_config(dir_, "d2p-gateway.yaml", {});
    copy_config(dir_, "recorder.yaml", {});
    // The view at 5 Hz and a small size: a few frames are the point, not the frame rate (bench/ has that).
    copy_config(dir_, "vr-renderer.yaml", {{"geometry_file: vehicles/", "geometry_file: " + cfg + "vehicles/"},
                                           {"rate_hz: 30", "rate_hz: 5"},
                                           {"width: 1280", "width: 640"},
                                           {"height: 720", "height: 360"}});
  }
  void TearDown() override {
    if (HasFailure())
      std::cout << "kept for inspection: " << dir_.string() << "\n";
    else
      fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(FleetScenarioTest, FourVehiclesAndALinkFaultIsolatedToOne) {
  const auto scenario = dir_ / "fleet.yaml";
  std::ofstream(scenario) << R"(scenario:
  vehicle_id: kp2-1
  aircraft_port: 0
  services:
    vehicle_sim: vehicle-sim.yaml
    aerodb_service: aerodb-service.yaml
    flight_dynamics: flight-dynamics.yaml
    d2p_gateway: d2p-gateway.yaml
    recorder: recorder.yaml
    vr_renderer: vr-renderer.yaml
  renderer: {save_max: 3}
  fleet: {count: 4, spacing_ned_m: [0, 30, 0], report_plots_max: 1}
  timing: {health_timeout_s: 60, engage_timeout_s: 40, stop_timeout_s: 15}
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 4, duration_s: 20}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 4}
    - {name: radio-drop, kind: link_outage, vehicle: 2, duration_s: 3}
    - {name: re-engage, kind: engage, vehicle: 2, duration_s: 25}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 4}
    - {name: hold, kind: hold, duration_s: 2}
    - {name: land, kind: land, duration_s: 30}
)";
  const auto run_dir = dir_ / "run";
  auto r = vdt::testing::run_program(program_path("vdt-scenario"),
                                     {"--config", scenario.string(), "--output-dir", run_dir.string()},
                                     std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << log_tails(run_dir);
  const auto summary = nlohmann::json::parse(read_text(run_dir / "scenario_summary.json"));
  EXPECT_TRUE(summary["passed"].get<bool>()) << summary.dump(2);
  const auto& vehicles = summary["vehicles"];
  ASSERT_EQ(vehicles.size(), 4u) << summary.dump(2);

  for (const auto& v : vehicles) {
    const std::string id = v["vehicle_id"];
    SCOPED_TRACE(id);
    // Own system id (1 + instance) and own port.
    EXPECT_EQ(v["sysid"].get<int>(), std::stoi(id.substr(4)));
    EXPECT_GT(v["aircraft_port"].get<int>(), 0);
    // Twin and aircraft in step at the vehicle's own offset (an aircraft spawned elsewhere than its twin
    // would show the 30 m spacing here).
    EXPECT_GT(v["sync_samples"].get<int>(), 100) << v.dump(2);
    EXPECT_LT(v["sync_position_error_m"]["rms"].get<double>(), 2.0) << v.dump(2);
    EXPECT_LT(v["sync_position_error_m"]["max"].get<double>(), 5.0) << v.dump(2);
    EXPECT_LE(v["twin_to_setpoint_latency_ms"]["max"].get<double>(), 300.0);
    EXPECT_NEAR(v["setpoint_rate_hz"].get<double>(), 30.0, 1.5) << v.dump(2);
    if (id == "kp2-2") {
      // The vehicle hit: its own failsafe, two engaged windows (before the fault, after the re-engage).
      ASSERT_EQ(v["faults"].size(), 1u) << v.dump(2);
      const auto& f = v["faults"][0];
      std::cout << "kp2-2 link cut: " << f.dump() << "\n";
      EXPECT_EQ(f["fault"], "link_outage");
      EXPECT_EQ(v["engaged_windows"].get<int>(), 2) << v.dump(2);
    } else {
      // The others: no fault of their own, flown through kp2-2's without a break, 30 Hz every second.
      EXPECT_TRUE(v["faults"].empty()) << v.dump(2);
      ASSERT_EQ(v["through_other_faults"].size(), 1u) << v.dump(2);
      const auto& u = v["through_other_faults"][0];
      EXPECT_TRUE(u["engaged_before"].get<bool>()) << u.dump();
      EXPECT_EQ(u["link_or_engagement_breaks"].get<int>(), 0) << u.dump();
      EXPECT_GE(u["setpoint_rate_min_1s_hz"].get<double>(), 27.0) << u.dump();
      EXPECT_EQ(v["engaged_windows"].get<int>(), 1) << v.dump(2);
      EXPECT_GE(v["setpoint_rate_min_1s_hz"].get<double>(), 27.0) << v.dump(2);
    }
  }
  // The fleet's worst case is one of the vehicles' figures.
  const auto& w = summary["worst"];
  EXPECT_EQ(w["vehicles"].get<int>(), 4);
  EXPECT_FALSE(w["sync_position_error_max_m"]["vehicle_id"].is_null()) << w.dump(2);
  // The renderer was attached and kept its frames (issue 14).
  ASSERT_TRUE(summary.contains("vr_renderer")) << summary.dump(2);
  EXPECT_GE(summary["vr_renderer"]["frames_saved"].get<int>(), 1);
  EXPECT_LE(summary["vr_renderer"]["frames_saved"].get<int>(), 3);
  // One recording holds the fleet; vdt report plotted kp2-1 and the faulted kp2-2.
  EXPECT_TRUE(fs::exists(run_dir / "report" / "kp2-1" / "velocity_north.png"));
  EXPECT_TRUE(fs::exists(run_dir / "report" / "kp2-2" / "velocity_north.png"));
  const std::string md = read_text(run_dir / "scenario_summary.md");
  EXPECT_NE(md.find("The fleet's worst case"), std::string::npos) << md;
  EXPECT_NE(md.find("| kp2-4 |"), std::string::npos) << md;
  for (const char* part : {"recorder", "d2p-gateway", "flight-dynamics", "aerodb-service", "vehicle-sim", "vr-renderer"})
    EXPECT_NE(r.out.find(std::string(part) + " stopped cleanly"), std::string::npos) << part << "\n" << r.out;
}

// A fleet file that is wrong names file, line and key (exit 78) before anything starts.
TEST_F(FleetScenarioTest, BadFleetFilesAreRefusedWithTheirKey) {
  const auto check = [&](const std::string& fleet, const std::string& steps, const std::string& expect) {
    const auto p = dir_ / "bad.yaml";
    std::ofstream(p) << "scenario:\n  vehicle_id: kp2-1\n  services:\n    vehicle_sim: vehicle-sim.yaml\n"
                        "    aerodb_service: aerodb-service.yaml\n    flight_dynamics: flight-dynamics.yaml\n"
                        "    d2p_gateway: d2p-gateway.yaml\n    recorder: recorder.yaml\n"
                     << fleet << "  steps:\n" << steps;
    auto r = vdt::testing::run_program(program_path("vdt-scenario"), {"--config", p.string(), "--check-config"});
    EXPECT_EQ(r.exit_code, 78) << r.out << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << expect << "\n" << r.err;
  };
  check("  fleet: {count: 3}\n", "    - {name: cut, kind: link_outage, duration_s: 2}\n", "needs vehicle: N");
  check("  fleet: {count: 3}\n", "    - {name: cut, kind: link_outage, vehicle: 4, duration_s: 2}\n", "vehicle");
  check("  fleet: {count: 3}\n", "    - {name: kill, kind: kill_twin, vehicle: 1, duration_s: 2}\n", "every vehicle");
  check("  fleet: {count: 3, spacing_ned_m: [1, 0, 0]}\n", "    - {name: h, kind: hold, duration_s: 1}\n",
        "spacing_ned_m");
  check("", "    - {name: h, kind: hold, vehicle: 1, duration_s: 1}\n", "only a fleet scenario");
}

}  // namespace
