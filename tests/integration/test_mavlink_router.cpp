// mavlink-router as a real process on real UDP sockets on 127.0.0.1: three fake peers (a GCS on the server
// endpoint, two vehicles behind client endpoints) exchange HEARTBEAT, COMMAND_LONG, COMMAND_ACK and
// SET_POSITION_TARGET_LOCAL_NED through it. Targeted frames reach only their system, garbage between frames
// is counted without breaking the stream, the server endpoint replies to the peer it locked onto and refuses
// an intruder, and a bad configuration is refused with file, line, key and reason (exit 78).
//
// Ports: the router's server endpoint binds port 0 and the test reads the port from its "endpoint.open" log
// line; the fake peers bind port 0 too. No fixed port, so parallel tests cannot collide. "Not received" is
// never decided by waiting: a broadcast marker follows, and the peer's next frame must be the marker.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
#include "vdt/testing/child_process.hpp"

namespace fs = std::filesystem;
namespace mr = vdt::mavlink_router;
using namespace vdt::mavlink;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

constexpr std::chrono::milliseconds kWait = 5000ms;  // an upper bound for a datagram, never a figure

// A fake MAVLink peer with a socket and a MAVLink source of its own.
struct Peer {
  Peer(std::uint8_t sysid, std::uint8_t compid) : tx(sysid, compid) {}
  mr::UdpSocket socket{mr::loopback(0)};
  Sender tx;
  std::array<std::uint8_t, 65536> buf{};

  template <class M>
  Frame send(const M& msg, const mr::Ipv4Address& to) {
    const Frame f = tx.encode(msg);
    send_bytes(f.bytes(), to);
    return f;
  }
  void send_bytes(std::span<const std::uint8_t> bytes, const mr::Ipv4Address& to) {
    ASSERT_EQ(socket.send_to(bytes, to).status, mr::IoStatus::done);
  }
  // The one frame of the next datagram (the router sends one frame per datagram); nullopt on timeout.
  std::optional<Frame> next(mr::Ipv4Address* from = nullptr) {
    if (!socket.wait_readable(kWait)) {
      return std::nullopt;
    }
    const auto r = socket.receive(buf);
    EXPECT_EQ(r.status, mr::IoStatus::done);
    if (from != nullptr) {
      *from = r.from;
    }
    StreamParser parser;
    std::vector<Frame> frames;
    parser.feed_datagram(std::span(buf.data(), r.size), [&](const Frame& f) { frames.push_back(f); });
    EXPECT_EQ(frames.size(), 1U);
    EXPECT_EQ(parser.stats().errors(), 0U);
    if (frames.empty()) {
      return std::nullopt;
    }
    return frames.front();
  }
  mr::Ipv4Address address() const { return socket.local_address(); }
};

Heartbeat marker(std::uint32_t n) {
  Heartbeat hb;
  hb.type = MavType::gcs;
  hb.custom_mode = n;
  return hb;
}

// The next frame at `p` must be the marker n: whatever was sent before it and was meant for p has arrived.
void expect_marker_next(Peer& p, std::uint32_t n, const char* what) {
  const auto f = p.next();
  ASSERT_TRUE(f.has_value()) << what;
  ASSERT_EQ(f->msgid(), Heartbeat::kId) << what;
  EXPECT_EQ(decode<Heartbeat>(*f)->custom_mode, n) << what;
}

std::vector<json> log_events(const std::string& text, const std::string& event) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line.front() != '{') {
      continue;
    }
    const json j = json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.value("event", "") == event) {
      out.push_back(j);
    }
  }
  return out;
}

json endpoint_event(const std::string& text, const std::string& event, const std::string& endpoint) {
  for (const auto& j : log_events(text, event)) {
    if (j.value("endpoint", "") == endpoint) {
      return j;
    }
  }
  ADD_FAILURE() << "no " << event << " line for " << endpoint << " in:\n" << text;
  return json::object();
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / (name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string client(const std::string& name, const mr::Ipv4Address& to) {
  return "    - name: " + name +
         "\n      mode: client\n      address: 127.0.0.1\n      port: " + std::to_string(to.port) + "\n";
}

}  // namespace

TEST(MavlinkRouterProcess, RoutesBetweenRealPeers) {
  Peer gcs(255, 190);
  Peer v1(1, 1);
  Peer v2(2, 1);
  Peer intruder(200, 1);
  const fs::path dir = temp_dir("mavlink-router");
  const fs::path cfg = dir / "router.yaml";
  std::ofstream(cfg) << "mavlink_router:\n"
                        "  stats_period_s: 0.2\n"
                        "  endpoints:\n"
                        "    - name: gcs\n      mode: server\n      address: 127.0.0.1\n      port: 0\n"
                        "      peer_timeout_s: 3600\n"
                     << client("v1", v1.address()) << client("v2", v2.address());

  vdt::testing::ChildProcess router(vdt::testing::program_path("mavlink-router"),
                                    {"--config", cfg.string(), "--log-format", "json"});
  ASSERT_TRUE(router.wait_for_output("router.ready", 10s)) << router.stderr_text();
  const std::string startup = router.stderr_text();
  const auto server = mr::parse_ipv4("127.0.0.1", 0);
  ASSERT_TRUE(server.has_value());
  mr::Ipv4Address to_router = *server;
  {
    const std::string local = endpoint_event(startup, "endpoint.open", "gcs").value("local", "");
    const auto colon = local.find(':');
    ASSERT_NE(colon, std::string::npos) << startup;
    ASSERT_EQ(local.substr(0, colon), "127.0.0.1");
    to_router.port = static_cast<std::uint16_t>(std::stoi(local.substr(colon + 1)));
    ASSERT_NE(to_router.port, 0);
  }
  // The client endpoints send from ephemeral ports; the vehicles answer to where their frames come from.
  mr::Ipv4Address v1_router{};
  mr::Ipv4Address v2_router{};

  // 1. The GCS speaks first: the server endpoint locks onto it; its heartbeat is a broadcast.
  const Frame gcs_hb = gcs.send(marker(0), to_router);
  for (auto [peer, from] : {std::pair{&v1, &v1_router}, std::pair{&v2, &v2_router}}) {
    const auto f = peer->next(from);
    ASSERT_TRUE(f.has_value()) << router.stderr_text();
    EXPECT_TRUE(
        std::equal(f->bytes().begin(), f->bytes().end(), gcs_hb.bytes().begin(), gcs_hb.bytes().end()));
  }
  EXPECT_TRUE(v1_router.is_loopback());

  // 2. The vehicles announce themselves; the server endpoint replies to the peer it learned.
  Heartbeat vehicle_hb;
  vehicle_hb.type = MavType::vtol_tiltrotor;
  vehicle_hb.autopilot = MavAutopilot::px4;
  v1.send(vehicle_hb, v1_router);
  v2.send(vehicle_hb, v2_router);
  for (int i = 0; i < 2; ++i) {
    const auto f = gcs.next();
    ASSERT_TRUE(f.has_value()) << "the server endpoint did not reply to its peer\n" << router.stderr_text();
    EXPECT_EQ(f->msgid(), Heartbeat::kId);
    EXPECT_TRUE(f->sysid() == 1 || f->sysid() == 2);
  }
  ASSERT_TRUE(v2.next().has_value());  // v1's heartbeat
  ASSERT_TRUE(v1.next().has_value());  // v2's heartbeat

  // 3. Targeted frames reach only their system.
  CommandLong arm;
  arm.target_system = 1;
  arm.target_component = 1;
  arm.command = MavCmd::component_arm_disarm;
  arm.param1 = 1.0F;
  gcs.send(arm, to_router);
  SetPositionTargetLocalNed sp;
  sp.target_system = 2;
  sp.target_component = 1;
  sp.coordinate_frame = MavFrame::local_ned;
  sp.type_mask = typemask::velocity_yaw;
  sp.vx = 1.5F;
  gcs.send(sp, to_router);
  gcs.send(marker(1), to_router);
  auto f = v1.next();
  ASSERT_TRUE(f.has_value());
  ASSERT_EQ(f->msgid(), CommandLong::kId);
  EXPECT_EQ(decode<CommandLong>(*f), arm);
  expect_marker_next(v1, 1, "v1 received the setpoint for system 2");
  f = v2.next();
  ASSERT_TRUE(f.has_value());
  ASSERT_EQ(f->msgid(), SetPositionTargetLocalNed::kId);
  EXPECT_EQ(decode<SetPositionTargetLocalNed>(*f), sp);
  expect_marker_next(v2, 1, "v2 received the command for system 1");

  // 4. The answer goes back to the GCS only.
  CommandAck ack;
  ack.command = MavCmd::component_arm_disarm;
  ack.result = MavResult::accepted;
  ack.target_system = 255;
  ack.target_component = 190;
  v1.send(ack, v1_router);
  v1.send(marker(2), v1_router);
  f = gcs.next();
  ASSERT_TRUE(f.has_value());
  ASSERT_EQ(f->msgid(), CommandAck::kId);
  EXPECT_EQ(decode<CommandAck>(*f), ack);
  expect_marker_next(gcs, 2, "marker from v1");
  expect_marker_next(v2, 2, "v2 received the COMMAND_ACK for the GCS");

  // 5. Garbage between frames in one datagram: counted, and the frames around it still get through.
  const Frame a = Sender(255, 190).encode(sp);
  sp.vx = -2.0F;
  const Frame b = Sender(255, 190).encode(sp);
  const std::vector<std::uint8_t> junk1{0x00, 0x11, 0xFD, 0x09, 0x00, 0x00, 0x05};
  const std::vector<std::uint8_t> junk2{0xAA, 0xBB, 0xCC, 0xFE};
  std::vector<std::uint8_t> dgram(junk1);
  dgram.insert(dgram.end(), a.bytes().begin(), a.bytes().end());
  dgram.insert(dgram.end(), junk2.begin(), junk2.end());
  dgram.insert(dgram.end(), b.bytes().begin(), b.bytes().end());
  dgram.push_back(0xFD);
  gcs.send_bytes(dgram, to_router);
  for (const float vx : {1.5F, -2.0F}) {
    f = v2.next();
    ASSERT_TRUE(f.has_value());
    ASSERT_EQ(f->msgid(), SetPositionTargetLocalNed::kId);
    EXPECT_EQ(decode<SetPositionTargetLocalNed>(*f)->vx, vx);
  }
  const std::size_t garbage = junk1.size() + junk2.size() + 1;

  // 6. An intruder on the locked server endpoint is refused; its heartbeat goes nowhere.
  intruder.send(marker(99), to_router);
  gcs.send(marker(3), to_router);
  expect_marker_next(v1, 3, "the intruder's frame was forwarded");
  expect_marker_next(v2, 3, "the intruder's frame was forwarded");

  // 7. Periodic stats while running, then a clean stop on SIGTERM with the final counts.
  EXPECT_TRUE(router.wait_for_output("\"router.stats\"", 10s));
  router.signal(SIGTERM);
  const auto rc = router.wait(10s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << router.stderr_text();
  const std::string log = router.stderr_text();
  const json g = endpoint_event(log, "router.final_stats", "gcs");
  // gcs sent: heartbeat, arm, setpoint, marker 1, the garbage datagram (2 frames), marker 3.
  EXPECT_EQ(g.value("rx_frames", -1), 7) << log;
  EXPECT_EQ(g.value("rx_discarded_bytes", -1), static_cast<int>(garbage)) << log;
  EXPECT_GE(g.value("parse_errors", -1), 1) << log;
  EXPECT_GE(g.value("truncated", -1), 1) << log;  // the final start byte, cut off by the datagram's end
  // The intruder at least: this host's DDS discovery (maxInitialPeersRange 64 ports per domain) can reach an
  // ephemeral port like the gcs endpoint's, and such strays are foreign too (and cannot take the lock).
  EXPECT_GE(g.value("rx_foreign", -1), 1) << log;
  EXPECT_EQ(g.value("peer_locks", -1), 1) << log;
  EXPECT_EQ(g.value("peer", ""), mr::to_string(gcs.address())) << log;
  EXPECT_EQ(g.value("tx_frames", -1), 4) << log;  // two heartbeats, the ack, marker 2
  const json e1 = endpoint_event(log, "router.final_stats", "v1");
  EXPECT_EQ(e1.value("tx_frames", -1), 5) << log;  // gcs hb, v2 hb, arm, marker 1, marker 3
  EXPECT_EQ(e1.value("drops", -1), 0) << log;
  const json e2 = endpoint_event(log, "router.final_stats", "v2");
  EXPECT_EQ(e2.value("tx_frames", -1), 8) << log;  // gcs hb, v1 hb, sp, marker 1, marker 2, a, b, marker 3
  const auto routing = log_events(log, "router.final_routing");
  ASSERT_EQ(routing.size(), 1U) << log;
  EXPECT_EQ(routing[0].value("targeted", -1), 5) << log;  // arm, setpoint, ack, and the setpoints a and b
  EXPECT_EQ(log_events(log, "router.stop").size(), 1U);
  fs::remove_all(dir);
}

TEST(MavlinkRouterProcess, BadConfigurationsAreRefusedWithWhereAndWhy) {
  const fs::path dir = temp_dir("mavlink-router-bad");
  const std::string head =
      "mavlink_router:\n  endpoints:\n"
      "    - name: vehicle\n      mode: server\n      address: 127.0.0.1\n      port: 0\n";
  struct Case {
    std::string name;
    std::string tail;
    std::string expect;  // in stderr: where and why
  };
  const Case cases[] = {
      {"unknown_key",
       "    - name: gcs\n      mode: client\n      address: 127.0.0.1\n      port: 14550\n"
       "      colour: red\n",
       ":11:15: key 'mavlink_router.endpoints[1].colour': unknown key"},
      {"bad_port", "    - name: gcs\n      mode: client\n      address: 127.0.0.1\n      port: 70000\n",
       ":10:13: key 'mavlink_router.endpoints[1].port': port 70000 is outside 1..65535"},
      {"remote", "    - name: gcs\n      mode: client\n      address: 192.168.1.20\n      port: 14550\n",
       ":9:16: key 'mavlink_router.endpoints[1].address': '192.168.1.20' is outside 127.0.0.0/8; set "
       "allow_remote: true"},
  };
  for (const auto& c : cases) {
    const fs::path file = dir / (c.name + ".yaml");
    std::ofstream(file) << head << c.tail;
    const auto r =
        vdt::testing::run_program(vdt::testing::program_path("mavlink-router"), {"--config", file.string()});
    EXPECT_EQ(r.exit_code, 78) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(file.string() + c.expect), std::string::npos) << c.name << ": " << r.err;
  }
  // With allow_remote the same address passes the check (validated only; nothing is sent).
  const fs::path ok = dir / "remote_allowed.yaml";
  std::ofstream(ok) << head << cases[2].tail << "      allow_remote: true\n";
  const auto r = vdt::testing::run_program(vdt::testing::program_path("mavlink-router"),
                                           {"--config", ok.string(), "--check-config"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  fs::remove_all(dir);
}

TEST(MavlinkRouterProcess, HelpVersionAndShippedConfig) {
  const auto help = vdt::testing::run_program(vdt::testing::program_path("mavlink-router"), {"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--config"), std::string::npos) << help.out;
  const auto version = vdt::testing::run_program(vdt::testing::program_path("mavlink-router"), {"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find('.'), std::string::npos) << version.out;
  const auto check = vdt::testing::run_program(
      vdt::testing::program_path("mavlink-router"),
      {"--config", std::string(VDT_SOURCE_DIR) + "/config/mavlink-router.yaml", "--check-config"});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  const auto usage =
      vdt::testing::run_program(vdt::testing::program_path("mavlink-router"), {"--no-such-flag"});
  EXPECT_EQ(usage.exit_code, 64);
}
