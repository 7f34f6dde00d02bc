// A ground station connects to vehicle-sim as to PX4: node-mavlink (npm, an independent implementation;
// tests/interop/mavlink/gcs.js) does what QGroundControl does on connecting — heartbeat, AUTOPILOT_VERSION on
// REQUEST_MESSAGE, the whole parameter list, parameter sets (accepted, out of range, unknown), a mission
// upload and download, AUTO.MISSION flying the waypoints, a clear — directly on the vehicle's ground-station
// link and through mavlink-router's GCS endpoint, while an offboard client (as the D2P gateway) is attached
// to the other link / endpoint and must keep its telemetry stream and never see the GCS's transfers.
#include <gtest/gtest.h>

#include <bit>
#include <csignal>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
#include "vdt/px4sim/params.hpp"
#include "vdt/testing/child_process.hpp"

namespace {

namespace fs = std::filesystem;
namespace ml = vdt::mavlink;
namespace mr = vdt::mavlink_router;
using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const fs::path kSource = VDT_SOURCE_DIR;
const fs::path kGcsScript = kSource / "tests" / "interop" / "mavlink" / "gcs.js";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     (name + "-" + std::to_string(::getpid()) + "-" + std::to_string(vdt::testing::test_domain_id()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The "port" of the log line `event` whose `key` field is `value`.
std::uint16_t logged_port(const std::string& log, const std::string& event, const std::string& key,
                          const std::string& value) {
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"event\":\"" + event + "\"") == std::string::npos) continue;
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value(key, "") != value) continue;
    if (j.contains("port")) return static_cast<std::uint16_t>(j["port"].get<int>());
    const std::string local = j.value("local", "");
    const auto colon = local.rfind(':');
    if (colon != std::string::npos) return static_cast<std::uint16_t>(std::stoi(local.substr(colon + 1)));
  }
  return 0;
}

// The offboard side (as the D2P gateway, MAVSDK's ids 245/190): heartbeats at 1 Hz, counts what it hears.
class OffboardClient {
 public:
  explicit OffboardClient(mr::Ipv4Address to) : socket_(mr::loopback(0)), to_(to) {}
  void pump(std::chrono::milliseconds d) {
    const auto end = Clock::now() + d;
    while (Clock::now() < end) {
      if (Clock::now() >= next_heartbeat_) {
        ml::Heartbeat hb;
        hb.type = ml::MavType::gcs;
        hb.autopilot = ml::MavAutopilot::invalid;
        socket_.send_to(sender_.encode(hb).bytes(), to_);
        next_heartbeat_ = Clock::now() + 1s;
      }
      if (!socket_.wait_readable(5ms)) continue;
      std::array<std::uint8_t, 65536> buf{};
      for (;;) {
        const auto r = socket_.receive(buf);
        if (r.status != mr::IoStatus::done) break;
        parser_.feed_datagram(std::span<const std::uint8_t>(buf.data(), r.size), [&](const ml::Frame& f) {
          ++seen[f.msgid()];
          if (ml::decode<ml::LocalPositionNed>(f)) position_times.push_back(Clock::now());
        });
      }
    }
  }
  std::map<std::uint32_t, int> seen;
  std::vector<Clock::time_point> position_times;

 private:
  mr::UdpSocket socket_;
  mr::Ipv4Address to_;
  ml::Sender sender_{245, 190};
  ml::StreamParser parser_{ml::ParserConfig{}};
  Clock::time_point next_heartbeat_{};
};

json plan(bool fly) {
  json p;
  p["home"] = {{"lat_deg", 35.4}, {"lon_deg", 138.26}};  // config/vehicle-sim.yaml
  p["sets"] = json::array({
      {{"name", "COM_OF_LOSS_T"}, {"value", 2.0}, {"type", 9}},
      {{"name", "COM_OF_LOSS_T"}, {"value", 100.0}, {"type", 9}},
      {{"name", "COM_OBL_RC_ACT"}, {"value", 4}, {"type", 6}},
      {{"name", "COM_OBL_RC_ACT"}, {"value", 7}, {"type", 6}},
      {{"name", "NO_SUCH_PARAM"}, {"value", 1.0}, {"type", 9}},
  });
  // NAV_WAYPOINT 16 x2, NAV_LAND 21; relative altitudes; the climb to 4 m comes first on the ground.
  p["mission"] = json::array({
      {{"command", 16}, {"north_m", 6.0}, {"east_m", 0.0}, {"alt_m", 4.0}},
      {{"command", 16}, {"north_m", 6.0}, {"east_m", 6.0}, {"alt_m", 4.0}},
      {{"command", 21}, {"north_m", 0.0}, {"east_m", 6.0}, {"alt_m", 0.0}},
  });
  p["fly"] = fly;
  p["fly_timeout_s"] = 90;
  p["clear"] = true;
  return p;
}

// Runs gcs.js to the end while the offboard client keeps its link busy; returns the script's answer.
json run_gcs(const std::vector<std::string>& args, const fs::path& dir, bool fly, OffboardClient& offboard) {
  std::ofstream(dir / "plan.json") << plan(fly).dump();
  std::vector<std::string> a{kGcsScript.string()};
  a.insert(a.end(), args.begin(), args.end());
  a.push_back((dir / "plan.json").string());
  a.push_back((dir / "answer.json").string());
  auto holder = std::make_unique<vdt::testing::ChildProcess>(VDT_NODE_EXECUTABLE, a);
  const auto end = Clock::now() + 150s;
  while (holder->running() && Clock::now() < end) offboard.pump(100ms);
  const auto rc = holder->wait(5s);
  EXPECT_EQ(rc, 0) << holder->stderr_text();
  std::ifstream in(dir / "answer.json");
  if (!in) return json::object();
  return json::parse(in);
}

// What QGroundControl would have shown without an error.
void check_ground_station_view(const json& a, bool flew) {
  ASSERT_TRUE(a.contains("heartbeat") && a["heartbeat"].is_object()) << a.dump();
  EXPECT_EQ(a["heartbeat"]["autopilot"], 12);  // PX4
  EXPECT_EQ(a["request_message_ack"], 0);
  ASSERT_TRUE(a["autopilot_version"].is_object()) << a.dump();
  const std::uint64_t caps = std::stoull(a["autopilot_version"]["capabilities"].get<std::string>());
  EXPECT_NE(caps & ml::capability::mavlink2, 0U);
  EXPECT_NE(caps & ml::capability::mission_int, 0U);
  EXPECT_NE(caps & ml::capability::param_encode_bytewise, 0U);

  // Every parameter of the table, once, with its index and the count; values at the shipped config's.
  const auto table = vdt::px4sim::px4_param_table();
  ASSERT_EQ(a["params"]["count"], table.size()) << a["params"].dump();
  ASSERT_EQ(a["params"]["values"].size(), table.size());
  std::set<std::string> names;
  for (const json& v : a["params"]["values"]) {
    const std::string name = v["param_id"];
    names.insert(name);
    const auto* d = vdt::px4sim::find_param(name);
    ASSERT_NE(d, nullptr) << name;
    EXPECT_EQ(v["param_type"], static_cast<int>(d->type)) << name;
    EXPECT_EQ(v["param_count"], table.size());
    EXPECT_EQ(table[v["param_index"].get<std::size_t>()].name, name);
  }
  EXPECT_EQ(names.size(), table.size());

  const json& s = a["sets"];
  ASSERT_EQ(s.size(), 5U);
  EXPECT_TRUE(s[0]["answered"]);
  EXPECT_FLOAT_EQ(s[0]["value"].get<float>(), 2.0F);
  EXPECT_TRUE(s[1]["answered"]);  // out of range: the unchanged value comes back, with the reason
  EXPECT_FLOAT_EQ(s[1]["value"].get<float>(), 2.0F);
  ASSERT_FALSE(s[1]["statustexts"].empty()) << s[1].dump();
  EXPECT_NE(s[1]["statustexts"][0].get<std::string>().find("outside"), std::string::npos) << s[1].dump();
  EXPECT_EQ(s[2]["value"], 4);  // COM_OBL_RC_ACT Land, an int32 byte-wise
  EXPECT_EQ(s[2]["type"], 6);
  EXPECT_EQ(s[3]["value"], 4);  // 7 (Disarm) is not offered
  EXPECT_FALSE(s[4]["answered"]);  // unknown: no PARAM_VALUE, as PX4
  ASSERT_FALSE(s[4]["statustexts"].empty());
  EXPECT_NE(s[4]["statustexts"][0].get<std::string>().find("unknown param: NO_SUCH_PARAM"), std::string::npos);

  // The mission went up and came back as it was sent.
  EXPECT_EQ(a["upload_ack"], 0) << a.dump();
  ASSERT_TRUE(a["download"].is_object()) << a.dump();
  ASSERT_EQ(a["download"]["count"], a["sent_items"].size());
  for (std::size_t i = 0; i < a["sent_items"].size(); ++i) {
    const json& sent = a["sent_items"][i];
    const json& got = a["download"]["items"][i];
    for (const char* k : {"seq", "frame", "command", "x", "y", "autocontinue"}) EXPECT_EQ(got[k], sent[k]) << i << k;
    EXPECT_FLOAT_EQ(got["z"].get<float>(), sent["z"].get<float>());
  }
  if (flew) {
    EXPECT_EQ(a["mode_ack"], 0);
    EXPECT_EQ(a["arm_ack"], 0);
    ASSERT_EQ(a["reached"].size(), 3U) << a.dump();
    const std::array<std::array<double, 2>, 3> targets{{{6.0, 0.0}, {6.0, 6.0}, {0.0, 6.0}}};
    for (std::size_t i = 0; i < 3; ++i) {
      const json& r = a["reached"][i];
      EXPECT_EQ(r["seq"], i);
      ASSERT_TRUE(r["at"].is_array()) << r.dump();
      const double dn = r["at"][0].get<double>() - targets[i][0], de = r["at"][1].get<double>() - targets[i][1];
      // NAV_ACC_RAD 2 m, plus what the vehicle moves between the last LOCAL_POSITION_NED and the report.
      EXPECT_LT(std::hypot(dn, de), 2.5) << "item " << i << " reached at " << r["at"].dump();
      if (i < 2) {
        EXPECT_LT(std::fabs(r["at"][2].get<double>() + 4.0 + 0.18), 1.2) << r.dump();  // CG ~0.18 m
      }
    }
  }
  EXPECT_GT(a["mission_current_samples"], 0);
  EXPECT_EQ(a["clear_ack"], 0);
  EXPECT_EQ(a["after_clear"]["count"], 0);
}

// The offboard side was not disturbed: its telemetry kept coming at the stream rate, and none of the
// GCS's transfers were addressed to it.
void check_offboard_undisturbed(const OffboardClient& c, bool own_link) {
  ASSERT_GT(c.position_times.size(), 100U);
  double worst_gap = 0.0;
  for (std::size_t i = 1; i < c.position_times.size(); ++i) {
    worst_gap = std::max(worst_gap, std::chrono::duration<double>(c.position_times[i] - c.position_times[i - 1]).count());
  }
  EXPECT_LT(worst_gap, 0.5) << "LOCAL_POSITION_NED stopped for " << worst_gap << " s";
  for (std::uint32_t id : {ml::MissionRequestInt::kId, ml::MissionItemInt::kId, ml::MissionCount::kId,
                           ml::MissionAck::kId}) {
    EXPECT_EQ(c.seen.count(id), 0U) << "the offboard side got message " << id;
  }
  // On its own link it gets no answer meant for the ground station at all (no target fields there either).
  if (own_link) {
    EXPECT_EQ(c.seen.count(ml::AutopilotVersion::kId) + c.seen.count(ml::ParamValue::kId), 0U);
  }
}

TEST(VehicleSimGcs, GroundStationOnItsOwnLinkBesideTheOffboardLink) {
  const fs::path dir = temp_dir("vehicle-sim-gcs");
  vdt::testing::ChildProcess sim(vdt::testing::program_path("vehicle-sim"),
                                 {"--config", (kSource / "config" / "vehicle-sim.yaml").string(), "--port", "0",
                                  "--gcs-port", "0", "--speed", "2", "--log-format", "json"});
  ASSERT_TRUE(sim.wait_for_output("vehicle_sim.ready", 30s)) << sim.stderr_text();
  const std::uint16_t offboard_port = logged_port(sim.stderr_text(), "link.open", "link", "offboard");
  const std::uint16_t gcs_port = logged_port(sim.stderr_text(), "link.open", "link", "gcs");
  ASSERT_NE(offboard_port, 0) << sim.stderr_text();
  ASSERT_NE(gcs_port, 0) << sim.stderr_text();
  OffboardClient offboard(mr::loopback(offboard_port));
  offboard.pump(500ms);
  const json answer = run_gcs({"connect", "127.0.0.1:" + std::to_string(gcs_port)}, dir, true, offboard);
  check_ground_station_view(answer, true);
  check_offboard_undisturbed(offboard, true);
  // PX4 sends status texts on every link: the offboard side heard the mission's progress too.
  EXPECT_GT(offboard.seen[ml::Statustext::kId], 0);
  EXPECT_GT(offboard.seen[ml::MissionItemReached::kId], 0);
  EXPECT_EQ(offboard.seen.count(ml::ParamValue::kId), 0U);

  sim.signal(SIGTERM);
  ASSERT_EQ(sim.wait(10s), 0) << sim.stderr_text();
  const std::string log = sim.stderr_text();
  EXPECT_NE(log.find("\"link\":\"gcs\""), std::string::npos);
  EXPECT_NE(log.find("\"param_sets\":2"), std::string::npos) << log;  // COM_OF_LOSS_T and COM_OBL_RC_ACT
  std::filesystem::remove_all(dir);
}

TEST(VehicleSimGcs, GroundStationThroughTheRoutersGcsEndpoint) {
  const fs::path dir = temp_dir("vehicle-sim-gcs-router");
  vdt::testing::ChildProcess sim(vdt::testing::program_path("vehicle-sim"),
                                 {"--config", (kSource / "config" / "vehicle-sim.yaml").string(), "--port", "0",
                                  "--log-format", "json"});
  ASSERT_TRUE(sim.wait_for_output("vehicle_sim.ready", 30s)) << sim.stderr_text();
  const std::uint16_t vehicle_port = logged_port(sim.stderr_text(), "link.open", "link", "offboard");
  ASSERT_NE(vehicle_port, 0);

  // The ground station listens like QGC on 14550 (here a kernel port it prints); the router's GCS endpoint
  // is a client to it, the vehicle endpoint a client to vehicle-sim, the offboard endpoint a server.
  std::unique_ptr<vdt::testing::ChildProcess> holder;
  std::unique_ptr<vdt::testing::ChildProcess> router;
  std::unique_ptr<OffboardClient> offboard;
  std::ofstream(dir / "plan.json") << plan(false).dump();
  holder = std::make_unique<vdt::testing::ChildProcess>(
      VDT_NODE_EXECUTABLE, std::vector<std::string>{kGcsScript.string(), "listen", "0", (dir / "plan.json").string(),
                                                    (dir / "answer.json").string()});
  ASSERT_TRUE(holder->wait_for_output("listening", 20s)) << holder->stderr_text();
  std::smatch m;
  const std::string out = holder->stdout_text();
  ASSERT_TRUE(std::regex_search(out, m, std::regex("listening ([0-9]+)")));
  const std::string gcs_port = m[1].str();
  std::ofstream(dir / "router.yaml") << "mavlink_router:\n  stats_period_s: 0\n  endpoints:\n"
                                        "    - name: vehicle\n      mode: client\n      address: 127.0.0.1\n      port: "
                                     << vehicle_port
                                     << "\n    - name: offboard\n      mode: server\n      address: 127.0.0.1\n"
                                        "      port: 0\n"
                                        "    - name: gcs\n      mode: client\n      address: 127.0.0.1\n      port: "
                                     << gcs_port << "\n";
  router = std::make_unique<vdt::testing::ChildProcess>(
      vdt::testing::program_path("mavlink-router"),
      std::vector<std::string>{"--config", (dir / "router.yaml").string(), "--log-format", "json"});
  ASSERT_TRUE(router->wait_for_output("router.ready", 10s)) << router->stderr_text();
  const std::uint16_t offboard_port = logged_port(router->stderr_text(), "endpoint.open", "endpoint", "offboard");
  ASSERT_NE(offboard_port, 0) << router->stderr_text();
  offboard = std::make_unique<OffboardClient>(mr::loopback(offboard_port));
  const auto end = Clock::now() + 120s;
  while (holder->running() && Clock::now() < end) offboard->pump(100ms);
  ASSERT_EQ(holder->wait(5s), 0) << holder->stderr_text() << router->stderr_text();
  std::ifstream in(dir / "answer.json");
  ASSERT_TRUE(in);
  const json answer = json::parse(in);
  check_ground_station_view(answer, false);
  // Through the router the vehicle has one link: PARAM_VALUE has no target and is broadcast to every
  // endpoint (as mavlink-router does); the targeted mission transfer reaches only the ground station.
  check_offboard_undisturbed(*offboard, false);
  router->signal(SIGTERM);
  router->wait(5s);
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
