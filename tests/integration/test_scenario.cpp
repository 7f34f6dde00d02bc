// The whole tele-operation loop with real processes: vdt-scenario starts vehicle-sim (on a free UDP port),
// aerodb-service, flight-dynamics, d2p-gateway and the recorder on the test's DDS domain, engages, flies a short
// square, lands, stops them all and writes its report. The test checks the report's figures against the seed's
// requirements and the stated bounds; three more runs break the loop on purpose (the twin killed, the radio link
// poor then cut, the gateway killed and restarted) and check what the aircraft and the gateway did about it, as measured at the aircraft's side of the link.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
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

// The runner names each part that exited 0 after its SIGTERM.
void expect_stopped_cleanly(const std::string& out, std::initializer_list<const char*> parts) {
  for (const char* part : parts)
    EXPECT_NE(out.find(std::string(part) + " stopped cleanly"), std::string::npos) << part << "\n" << out;
}

// A twin that went silent (killed or frozen), on the fault's figures: Hold accepted within COM_OF_LOSS_T
// (1.0 s) + the 0.5 s margin and shown by the 1 Hz HEARTBEAT, commanded at the gateway's own 0.3 s threshold
// and not before, no setpoint after the newest state went stale.
void expect_hold_for_a_silent_twin(const nlohmann::json& f) {
  ASSERT_FALSE(f["hold_accepted_after_kill_s"].is_null()) << f.dump(2);
  EXPECT_LE(f["hold_accepted_after_kill_s"].get<double>(), 1.0 + 0.5) << f.dump(2);
  EXPECT_LE(f["hold_shown_after_kill_s"].get<double>(), 1.0 + 0.5 + 1.0) << "a 1 Hz HEARTBEAT confirms it";
  EXPECT_GE(f["hold_commanded_after_last_twin_state_s"].get<double>(), 0.3 - 0.034);
  EXPECT_EQ(f["setpoints_after_stale"].get<int>(), 0);
  EXPECT_LE(f["last_setpoint_after_last_twin_state_s"].get<double>(), 0.3 + 0.02);
}

class ScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    vdt::testing::clean_shared_memory(vdt::testing::test_domain_id());
    dir_ = fs::temp_directory_path() / ("vdt_scenario_" + std::to_string(::getpid()) + "_" +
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
  }
  // A failed run keeps its directory (every part's log, the recording) for a look afterwards.
  void TearDown() override {
    if (HasFailure())
      std::cout << "kept for inspection: " << dir_.string() << "\n";
    else
      fs::remove_all(dir_);
  }

  fs::path write_scenario(const std::string& steps, const std::string& extra = "") {
    const auto p = dir_ / "scenario.yaml";
    std::ofstream(p) << "scenario:\n  vehicle_id: kp2-1\n  aircraft_port: 0\n  services:\n"
                        "    vehicle_sim: vehicle-sim.yaml\n    aerodb_service: aerodb-service.yaml\n"
                        "    flight_dynamics: flight-dynamics.yaml\n    d2p_gateway: d2p-gateway.yaml\n"
                        "    recorder: recorder.yaml\n"
                     << extra << "  steps:\n"
                     << steps;
    return p;
  }

  // Runs the scenario; its summary (the test fails on a non-zero exit).
  nlohmann::json run_scenario(const fs::path& scenario, vdt::testing::RunResult& r) {
    r = vdt::testing::run_program(program_path("vdt-scenario"),
                                  {"--config", scenario.string(), "--output-dir", (dir_ / "run").string()},
                                  std::chrono::seconds(200));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err << (r.exit_code == 0 ? "" : log_tails(dir_ / "run"));
    return nlohmann::json::parse(read_text(dir_ / "run" / "scenario_summary.json"));
  }

  // A fault run: the steps with the link relay; it must pass.
  nlohmann::json run_fault_scenario(const std::string& steps, vdt::testing::RunResult& r) {
    auto summary = run_scenario(write_scenario(steps, "  link: {relay: true}\n"), r);
    EXPECT_TRUE(summary["passed"].get<bool>()) << summary.dump(2);
    return summary;
  }

  fs::path dir_;
};

TEST_F(ScenarioTest, SquareFlightEndToEnd) {
  const auto scenario = write_scenario(
      "    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}\n"
      "    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 5}\n"
      "    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 5}\n"
      "    - {name: south, kind: velocity, velocity_ned_mps: [-3, 0, 0], duration_s: 5}\n"
      "    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 5}\n"
      "    - {name: hold, kind: hold, duration_s: 3}\n"
      "    - {name: land, kind: land, duration_s: 20}\n");
  const auto run_dir = dir_ / "run";
  auto r = vdt::testing::run_program(program_path("vdt-scenario"),
                                     {"--config", scenario.string(), "--output-dir", run_dir.string()},
                                     std::chrono::seconds(200));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto summary = nlohmann::json::parse(read_text(run_dir / "scenario_summary.json"));
  EXPECT_TRUE(summary["passed"].get<bool>()) << summary.dump(2);
  const auto& m = summary["measured"];
  // The seed's D2P rate, measured at the bus over the engaged flight.
  EXPECT_NEAR(m["setpoint_rate_hz"].get<double>(), 30.0, 1.0) << m.dump(2);
  EXPECT_GE(m["setpoint_rate_min_1s_hz"].get<double>(), 29.0);
  EXPECT_LE(m["setpoint_rate_max_1s_hz"].get<double>(), 31.0);
  // No setpoint is made from a twin state older than the gateway's stale threshold (0.3 s).
  EXPECT_LE(m["twin_to_setpoint_latency_ms"]["max"].get<double>(), 300.0);
  EXPECT_GT(m["setpoints"].get<int>(), 30 * 30);
  // Synchronization: the gateway limits the position lead to 3 m and the speed to 3 m/s, so an aircraft that
  // follows stays within the lead plus its own response lag; a diverging aircraft exceeds these.
  EXPECT_GT(m["sync_samples"].get<int>(), 100);
  EXPECT_LT(m["sync_position_error_m"]["rms"].get<double>(), 2.0) << m.dump(2);
  EXPECT_LT(m["sync_position_error_m"]["max"].get<double>(), 4.5) << m.dump(2);
  EXPECT_LT(m["sync_velocity_error_mps"]["rms"].get<double>(), 1.5) << m.dump(2);
  // The aircraft follows behind, not ahead and not by seconds: its velocity loop's lag plus the stream's, and
  // lined up by that lag the velocities agree better than at zero.
  EXPECT_GT(m["aircraft_response_lag_s"].get<double>(), 0.0) << m.dump(2);
  EXPECT_LT(m["aircraft_response_lag_s"].get<double>(), 1.0) << m.dump(2);
  EXPECT_LT(m["sync_velocity_error_at_lag_mps"].get<double>(), m["sync_velocity_error_mps"]["rms"].get<double>());
  // The report: vdt report's plots beside the summary.
  EXPECT_TRUE(fs::exists(run_dir / "report" / "velocity_north.png"));
  EXPECT_TRUE(fs::exists(run_dir / "report" / "heading.png"));
  EXPECT_TRUE(fs::exists(run_dir / "scenario_summary.md"));
  // The recording covers the whole flight: the aircraft disarmed before the engagement, landed and disarmed
  // after it (as read from the recording by vdt report, not from the bus).
  const auto report = nlohmann::json::parse(read_text(run_dir / "report" / "summary.json"));
  bool aircraft_track = false;
  for (const auto& track : report["vehicle_tracks"]) {
    if (track["source"] != "physical") continue;
    aircraft_track = true;
    EXPECT_FALSE(track["first"]["armed"].get<bool>()) << track.dump(2);
    EXPECT_FALSE(track["last"]["armed"].get<bool>()) << track.dump(2);
    EXPECT_EQ(track["last"]["landed_state"], "LANDED_STATE_ON_GROUND") << track.dump(2);
  }
  EXPECT_TRUE(aircraft_track) << report.dump(2);
  EXPECT_NE(r.out.find("aircraft disarmed on the ground"), std::string::npos) << r.out;
  // Every part stopped cleanly (the runner checks the exit codes; its output names each).
  expect_stopped_cleanly(r.out, {"recorder", "d2p-gateway", "flight-dynamics", "aerodb-service", "vehicle-sim"});
}

// The twin dies mid-flight (kill -9 of flight-dynamics): the gateway stops streaming and commands Hold; the
// aircraft must hold within COM_OF_LOSS_T (1.0 s in config/vehicle-sim.yaml) plus 0.5 s, and no setpoint may
// reach it after the twin's newest state went stale (0.3 s). Judged at the aircraft's side of the link.
TEST_F(ScenarioTest, TwinKilledMidFlightHoldsTheAircraftAndNothingStaleReachesIt) {
  vdt::testing::RunResult r;
  const auto summary = run_fault_scenario(
      "    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}\n"
      "    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 4}\n"
      "    - {name: twin-dies, kind: kill_twin, duration_s: 3}\n"
      "    - {name: down, kind: aircraft_land, duration_s: 30}\n",
      r);
  ASSERT_EQ(summary["faults"].size(), 1u) << summary.dump(2);
  const auto& f = summary["faults"][0];
  std::cout << "twin killed: " << f.dump() << "\n";
  expect_hold_for_a_silent_twin(f);
  EXPECT_NE(r.out.find("flight-dynamics was killed by the scenario"), std::string::npos) << r.out;
  expect_stopped_cleanly(r.out, {"recorder", "d2p-gateway", "aerodb-service", "vehicle-sim"});
}

// The twin stands still (SIGSTOP 3 s, longer than the stream's liveliness lease), then goes on: while it stands
// still the loop acts as for a dead twin, and after SIGCONT its states flow again but the gateway waits for an
// ENGAGE; engaged again, the aircraft follows the twin east and lands with it.
TEST_F(ScenarioTest, FrozenTwinHoldsTheAircraftAndOnlyAnEngageTakesItBack) {
  vdt::testing::RunResult r;
  const auto summary = run_fault_scenario(
      "    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}\n"
      "    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 3}\n"
      "    - {name: twin-stands-still, kind: freeze_twin, duration_s: 3}\n"
      "    - {name: engage-again, kind: engage, duration_s: 30}\n"
      "    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 3}\n"
      "    - {name: land, kind: land, duration_s: 25}\n",
      r);
  ASSERT_EQ(summary["faults"].size(), 1u) << summary.dump(2);
  const auto& f = summary["faults"][0];
  std::cout << "twin frozen: " << f.dump() << "\n";
  EXPECT_EQ(f["fault"], "freeze_twin");
  expect_hold_for_a_silent_twin(f);
  ASSERT_FALSE(f["twin_resumed_after_s"].is_null()) << f.dump(2);
  EXPECT_LE(f["twin_resumed_after_s"].get<double>(), 5.0);
  EXPECT_FALSE(f["engaged_without_engage"].get<bool>());
  EXPECT_NE(r.out.find("engaged again"), std::string::npos) << r.out;
  expect_stopped_cleanly(r.out, {"recorder", "d2p-gateway", "flight-dynamics", "aerodb-service", "vehicle-sim"});
}

// First a poor radio for 4 s (20 % of the datagrams lost each way, 50 to 150 ms added, so they also overtake
// each other): the loop rides it out, the
// aircraft stays in Offboard, the gateway engaged. Then the link drops for 3 s and comes back: the aircraft's
// own offboard-loss failsafe within COM_OF_LOSS_T plus 0.5 s, the gateway sees the link go down and stops
// streaming (nothing sent while it knows the link is down), sees it come back, and only an explicit ENGAGE
// drives the aircraft again; after that the aircraft follows the twin as before and lands.
TEST_F(ScenarioTest, PoorAndLostLinksAreSurvivedAndTheAircraftIsReEngaged) {
  vdt::testing::RunResult r;
  const auto summary = run_fault_scenario(
      "    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}\n"
      "    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 4}\n"
      "    - {name: poor-radio, kind: link_degrade, loss_ratio: 0.2, delay_s: 0.05, jitter_s: 0.1, duration_s: 4}\n"
      "    - {name: radio-drop, kind: link_outage, duration_s: 3}\n"
      "    - {name: re-engage, kind: engage, duration_s: 20}\n"
      "    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 5}\n"
      "    - {name: hold, kind: hold, duration_s: 3}\n"
      "    - {name: land, kind: land, duration_s: 25}\n",
      r);
  ASSERT_EQ(summary["faults"].size(), 2u) << summary.dump(2);
  const auto& poor = summary["faults"][0];
  std::cout << "poor link: " << poor.dump() << "\n";
  EXPECT_EQ(poor["aircraft_mode_changes"].get<int>(), 0) << poor.dump(2);
  EXPECT_EQ(poor["gateway_link_down_reports"].get<int>(), 0) << poor.dump(2);
  // The gateway keeps its 30 Hz through the poor radio; what the aircraft misses is the relay's loss and only
  // that. The loss is drawn per datagram, so its share of ~120 setpoints is binomial: 20 % within 4.5 sigma.
  EXPECT_NEAR(poor["setpoint_rate_from_gateway_hz"].get<double>(), 30.0, 1.0) << poor.dump(2);
  const int offered = poor["setpoints_from_gateway"].get<int>(), lost = poor["setpoints_lost"].get<int>();
  // Counted at delivery, so the delay moves a few across the end of the window.
  EXPECT_NEAR(poor["setpoints_at_aircraft"].get<int>(), offered - lost, 30 * 0.15 + 1) << poor.dump(2);
  EXPECT_GT(poor["setpoints_out_of_order"].get<int>(), 0) << "the jitter reorders them" << poor.dump(2);
  ASSERT_GT(offered, 0) << poor.dump(2);
  const double share = static_cast<double>(lost) / offered, sigma = std::sqrt(0.2 * 0.8 / offered);
  EXPECT_NEAR(share, 0.2, 4.5 * sigma) << poor.dump(2);
  // The longest silence the aircraft heard: at least one lost period (runs of losses are certain at this
  // rate), and short of COM_OF_LOSS_T, or it would have failed safe.
  EXPECT_GE(poor["longest_setpoint_loss_run"].get<int>(), 1) << poor.dump(2);
  EXPECT_GT(poor["longest_setpoint_gap_at_aircraft_s"].get<double>(), 1.0 / 30) << poor.dump(2);
  EXPECT_LT(poor["longest_setpoint_gap_at_aircraft_s"].get<double>(), 1.0) << poor.dump(2);
  EXPECT_DOUBLE_EQ(poor["burst_length"].get<double>(), 1.0 / 0.8) << "independent losses by default";
  EXPECT_GT(poor["datagrams_lost_to_aircraft"].get<int>(), 0);
  EXPECT_GT(poor["datagrams_lost_from_aircraft"].get<int>(), 0);
  const auto& f = summary["faults"][1];
  std::cout << "link outage: " << f.dump() << "\nmeasured: " << summary["measured"].dump() << "\n";
  ASSERT_FALSE(f["failsafe_after_cut_s"].is_null()) << f.dump(2);
  // PX4 counts COM_OF_LOSS_T from the last setpoint it received: never sooner than that, and within the margin
  // of the cut. Right after the poor radio that last setpoint may be a few lost periods older than the cut.
  ASSERT_FALSE(f["failsafe_after_last_setpoint_s"].is_null()) << f.dump(2);
  EXPECT_GE(f["failsafe_after_last_setpoint_s"].get<double>(), 1.0 - 0.005) << f.dump(2);
  EXPECT_LE(f["failsafe_after_cut_s"].get<double>(), 1.0 + 0.5) << f.dump(2);
  EXPECT_LE(f["gateway_link_down_after_cut_s"].get<double>(), 1.5 + 0.5) << f.dump(2);
  EXPECT_LE(f["gateway_link_up_after_restore_s"].get<double>(), 1.5) << f.dump(2);
  EXPECT_EQ(f["setpoints_sent_while_link_down"].get<int>(), 0);
  EXPECT_GT(f["datagrams_lost_to_aircraft"].get<int>(), 0) << "the cut really dropped traffic";
  const auto& m = summary["measured"];
  EXPECT_EQ(m["engaged_windows"].get<int>(), 2) << "engaged before the drop and again after the ENGAGE";
  EXPECT_GE(m["setpoint_rate_min_1s_hz"].get<double>(), 29.0) << m.dump(2);
  EXPECT_LE(m["setpoint_rate_max_1s_hz"].get<double>(), 31.0) << m.dump(2);
  EXPECT_LT(m["sync_position_error_m"]["max"].get<double>(), 4.5) << "re-anchored: they start together again";
  expect_stopped_cleanly(r.out, {"recorder", "d2p-gateway", "flight-dynamics", "aerodb-service", "vehicle-sim"});
}

// The bus itself lossy for 4 s: 20 % of the domain's RTPS packets dropped as they arrive on loopback (iptables,
// so root, as in CI). The streams are reliable with a 100 ms heartbeat (docs/DEPLOYMENT.md), so every loss is
// repaired well inside the gateway's 0.3 s stale threshold: the loop rides it out (the aircraft in Offboard, the
// gateway engaged, its link up), no setpoint carries a state older than the threshold, and once the rule is
// gone the twin reaches the observer at full rate again.
TEST_F(ScenarioTest, LossyBusIsRiddenOutWithNoStaleSetpointAndTheTwinBackAtFullRate) {
  if (::geteuid() != 0) GTEST_SKIP() << "iptables needs root (CI runs as root)";
  vdt::testing::RunResult r;
  const auto summary = run_fault_scenario(
      "    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}\n"
      "    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 3}\n"
      "    - {name: lossy-bus, kind: bus_loss, loss_ratio: 0.2, duration_s: 4}\n"
      "    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 3}\n"
      "    - {name: land, kind: land, duration_s: 25}\n",
      r);
  ASSERT_EQ(summary["faults"].size(), 1u) << summary.dump(2);
  const auto& f = summary["faults"][0];
  std::cout << "lossy bus: " << f.dump() << "\n";
  EXPECT_EQ(f["fault"], "bus_loss");
  ASSERT_FALSE(f["bus_packets_dropped"].is_null()) << f.dump(2);
  EXPECT_GT(f["bus_packets_dropped"].get<int>(), 100) << "the rule really dropped the bus's packets" << f.dump(2);
  EXPECT_EQ(f["aircraft_mode_changes"].get<int>(), 0) << f.dump(2);
  EXPECT_EQ(f["gateway_link_down_reports"].get<int>(), 0) << f.dump(2);
  EXPECT_LE(f["max_setpoint_twin_age_s"].get<double>(), 0.3) << f.dump(2);
  EXPECT_NEAR(f["setpoint_rate_from_gateway_hz"].get<double>(), 30.0, 3.0) << f.dump(2);
  EXPECT_GT(f["twin_rate_at_observer_hz"].get<double>(), 80.0) << "repaired, not lost" << f.dump(2);
  ASSERT_FALSE(f["twin_full_rate_again_after_s"].is_null()) << f.dump(2);
  EXPECT_LE(f["twin_full_rate_again_after_s"].get<double>(), 5.0) << f.dump(2);
  EXPECT_EQ(summary["measured"]["engaged_windows"].get<int>(), 1) << "never left ENGAGED" << summary["measured"].dump(2);
  // What the recorder kept, from its own summary in the MCAP: every sample it received written, none refused
  // for lack of room, a clean stop; a loss the writers' keep-last history could no longer repair is counted.
  const auto& kept = summary["recorder"];
  ASSERT_TRUE(kept.is_object()) << summary.dump(2);
  std::cout << "recorder kept: " << kept.dump() << "\n";
  EXPECT_TRUE(kept["clean_stop"].get<bool>());
  EXPECT_EQ(kept["total_overflow"].get<int>(), 0) << kept.dump(2);
  EXPECT_GT(kept["topics"]["vdt/twin/vehicle_state"]["written"].get<int>(), 2000) << kept.dump(2);
  EXPECT_GT(kept["topics"]["vdt/d2p/control_setpoint"]["written"].get<int>(), 500) << kept.dump(2);
  expect_stopped_cleanly(r.out, {"recorder", "d2p-gateway", "flight-dynamics", "aerodb-service", "vehicle-sim"});
}

// The gateway's machine dies mid-flight (kill -9 of d2p-gateway): nobody tells the aircraft, so it must leave
// Offboard on its own within COM_OF_LOSS_T of its last setpoint (and COM_OF_LOSS_T plus 0.5 s of the kill). A new
// gateway started 2 s later must hear the aircraft and then leave it alone (no setpoint, no mode command) until
// the operator's ENGAGE; after that the aircraft follows the twin again and lands.
TEST_F(ScenarioTest, GatewayCrashLeavesTheAircraftToItsFailsafeAndARestartedGatewayWaitsForEngage) {
  vdt::testing::RunResult r;
  const auto summary = run_fault_scenario(
      "    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}\n"
      "    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 4}\n"
      "    - {name: gateway-dies, kind: kill_gateway, restart: true, duration_s: 2}\n"
      "    - {name: re-engage, kind: engage, duration_s: 20}\n"
      "    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 4}\n"
      "    - {name: land, kind: land, duration_s: 25}\n",
      r);
  ASSERT_EQ(summary["faults"].size(), 1u) << summary.dump(2);
  const auto& f = summary["faults"][0];
  std::cout << "gateway killed: " << f.dump() << "\nmeasured: " << summary["measured"].dump() << "\n";
  ASSERT_FALSE(f["failsafe_after_last_setpoint_s"].is_null()) << f.dump(2);
  EXPECT_GE(f["failsafe_after_last_setpoint_s"].get<double>(), 1.0 - 0.005) << f.dump(2);
  EXPECT_LE(f["failsafe_after_kill_s"].get<double>(), 1.0 + 0.5) << f.dump(2);
  EXPECT_LE(f["failsafe_mode_shown_after_kill_s"].get<double>(), 1.0 + 0.5 + 1.0) << f.dump(2);
  EXPECT_EQ(f["setpoints_after_kill"].get<int>(), 0) << f.dump(2);
  ASSERT_FALSE(f["restarted_gateway_link_up_after_s"].is_null()) << f.dump(2);
  EXPECT_EQ(f["mode_commands_after_restart"].get<int>(), 0) << f.dump(2);
  const auto& m = summary["measured"];
  EXPECT_EQ(m["engaged_windows"].get<int>(), 2) << "engaged before the crash and again after the ENGAGE";
  EXPECT_GE(m["setpoint_rate_min_1s_hz"].get<double>(), 29.0) << m.dump(2);
  EXPECT_LT(m["sync_position_error_m"]["max"].get<double>(), 4.5) << "re-anchored: they start together again";
  EXPECT_NE(r.out.find("d2p-gateway was killed by the scenario"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "run" / "d2p-gateway.2.log")) << "the restarted gateway's own log";
  expect_stopped_cleanly(r.out, {"recorder", "d2p-gateway", "flight-dynamics", "aerodb-service", "vehicle-sim"});
}

// What the README and docs/SCENARIO.md tell a user to run must at least be a valid scenario.
TEST_F(ScenarioTest, ShippedScenariosAreValid) {
  int checked = 0;
  for (const auto& e : fs::directory_iterator(fs::path(VDT_SOURCE_DIR) / "config" / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const auto r = vdt::testing::run_program(program_path("vdt-scenario"), {"--config", e.path().string(), "--check-config"});
    EXPECT_EQ(r.exit_code, 0) << e.path() << "\n" << r.out << r.err;
    ++checked;
  }
  EXPECT_GE(checked, 6) << "square, twin-kill, twin-freeze, link-loss, bus-loss, gateway-crash";
}

TEST_F(ScenarioTest, BadScenarioIsRejectedNamingTheKey) {
  const auto scenario = write_scenario("    - {name: up, kind: teleport, duration_s: 1}\n");
  auto r = vdt::testing::run_program(program_path("vdt-scenario"), {"--config", scenario.string()});
  EXPECT_EQ(r.exit_code, 78) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("kind"), std::string::npos) << r.out << r.err;
  // A fault that is judged at the aircraft needs the relay.
  const auto no_relay = write_scenario("    - {name: cut, kind: link_outage, duration_s: 1}\n");
  r = vdt::testing::run_program(program_path("vdt-scenario"), {"--config", no_relay.string()});
  EXPECT_EQ(r.exit_code, 78) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("relay"), std::string::npos) << r.out << r.err;
  // Half the datagrams lost independently already come in runs of 2 on average; a mean burst of 1.5 cannot
  // be.
  const auto short_bursts = write_scenario(
      "    - {name: poor, kind: link_degrade, loss_ratio: 0.5, burst_length: 1.5, duration_s: 1}\n",
      "  link: {relay: true}\n");
  r = vdt::testing::run_program(program_path("vdt-scenario"), {"--config", short_bursts.string()});
  EXPECT_EQ(r.exit_code, 78) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("burst_length"), std::string::npos) << r.out << r.err;
}

}  // namespace
