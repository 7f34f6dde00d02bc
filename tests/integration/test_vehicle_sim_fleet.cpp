// Several aircraft in one vehicle-sim (PX4 multi-vehicle SITL's instance offsets), as a real process on
// kernel-chosen loopback ports, each driven by its own test-side MAVLink client: every instance answers only as
// its own system id on its own port, spawns at its own offset, and keeps its own Offboard state and failsafe
// (one aircraft losing its stream falls back to Hold while the others fly on); a per-instance parameter; the
// shared link (all on one port, told apart by system id); the fleet's configuration errors.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/files.hpp"
#include "vdt/testing/offboard_link.hpp"

namespace {

namespace fs = std::filesystem;
namespace ml = vdt::mavlink;
namespace mr = vdt::mavlink_router;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const fs::path kSource = VDT_SOURCE_DIR;

struct Opened {
  int instance, sysid;
  std::uint16_t port;
};

// Every offboard link.open line of the JSON log: instance, system id and port.
std::vector<Opened> opened_links(const std::string& log) {
  std::vector<Opened> out;
  std::istringstream in(log);
  std::string line;
  const std::regex instance("\"instance\":([0-9]+)"), sysid("\"sysid\":([0-9]+)"), port("\"port\":([0-9]+)");
  while (std::getline(in, line)) {
    if (line.find("\"event\":\"link.open\"") == std::string::npos || line.find("\"offboard\"") == std::string::npos)
      continue;
    std::smatch a, b, c;
    if (std::regex_search(line, a, instance) && std::regex_search(line, b, sysid) && std::regex_search(line, c, port))
      out.push_back({std::stoi(a[1]), std::stoi(b[1]), static_cast<std::uint16_t>(std::stoi(c[1]))});
  }
  // Worker threads open their aircraft's links in turn: instance 0, 2, .. on one, 1, 3, .. on the next.
  std::sort(out.begin(), out.end(), [](const Opened& x, const Opened& y) { return x.instance < y.instance; });
  return out;
}

ml::CommandLong command(std::uint8_t target, ml::MavCmd cmd, float p1 = 0) {
  ml::CommandLong c;
  c.target_system = target;
  c.target_component = 1;
  c.command = cmd;
  c.param1 = p1;
  return c;
}

ml::SetPositionTargetLocalNed climb(std::uint8_t target, float vz) {
  ml::SetPositionTargetLocalNed sp;
  sp.target_system = target;
  sp.target_component = 1;
  sp.coordinate_frame = ml::MavFrame::local_ned;
  sp.type_mask = ml::typemask::velocity_yaw;
  sp.vz = vz;
  return sp;
}

// A ground station for one aircraft: heartbeat at 1 Hz, optional setpoint stream at 20 Hz, and what it heard
// from each system id.
class Client : public vdt::testing::OffboardLink {
 public:
  Client(mr::Ipv4Address vehicle, std::uint8_t target_sysid)
      : OffboardLink(vehicle, ml::Sender(245, 190), ml::StreamParser(ml::ParserConfig{})), target(target_sysid) {
    setpoint = climb(target_sysid, 0.0F);
    poll = 2ms;
  }
  // The first COMMAND_ACK after sending `c`, with the system id that sent it.
  std::optional<std::pair<std::uint8_t, ml::CommandAck>> ack_of(const ml::CommandLong& c) {
    acks.clear();
    send(c);
    pump(3s, [&](const ml::Frame& f) { return ml::decode<ml::CommandAck>(f).has_value(); });
    if (acks.empty()) return std::nullopt;
    return acks.front();
  }
  bool in_mode(ml::Px4Mode mode, bool armed) const {
    auto it = heartbeats.find(target);
    return it != heartbeats.end() && it->second.custom_mode == ml::encode_px4_custom_mode(mode) &&
           ((it->second.base_mode & ml::mode_flag::safety_armed) != 0) == armed;
  }

  std::uint8_t target;
  std::map<std::uint8_t, std::uint64_t> from_sysid;
  std::map<std::uint8_t, ml::Heartbeat> heartbeats;
  std::map<std::uint8_t, ml::LocalPositionNed> positions;
  std::vector<std::pair<std::uint8_t, ml::CommandAck>> acks;

 private:
  void on_frame(const ml::Frame& f) override {
    ++from_sysid[f.sysid()];
    if (auto hb = ml::decode<ml::Heartbeat>(f)) heartbeats[f.sysid()] = *hb;
    if (auto lp = ml::decode<ml::LocalPositionNed>(f)) positions[f.sysid()] = *lp;
    if (auto a = ml::decode<ml::CommandAck>(f)) acks.push_back({f.sysid(), *a});
  }
};

// Pumps every client in turn for `duration` (each keeps its heartbeat and stream going).
void pump_all(std::vector<Client*> clients, std::chrono::milliseconds duration) {
  const auto end = Clock::now() + duration;
  while (Clock::now() < end)
    for (Client* c : clients) c->pump(3ms);
}

struct Sim {
  Sim(const fs::path& config, std::vector<std::string> extra = {})
      : process(vdt::testing::program_path("vehicle-sim"), [&] {
          std::vector<std::string> a{"--config", config.string(), "--port", "0", "--log-format", "json"};
          a.insert(a.end(), extra.begin(), extra.end());
          return a;
        }()) {
    ready = process.wait_for_output("vehicle_sim.ready", 30s);
    links = opened_links(process.stderr_text());
  }
  vdt::testing::ChildProcess process;
  bool ready = false;
  std::vector<Opened> links;
};

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(VehicleSimFleet, EachInstanceItsOwnSysidPortSpawnAndFailsafe) {
  const fs::path dir = vdt::testing::fresh_temp_dir("vehicle-sim-fleet");
  // Instance 2 leaves Offboard to Land rather than Hold: its own parameters on top of the shared ones.
  const fs::path cfg = write(dir, "fleet.yaml", R"(vehicle_sim:
  px4: {MAV_SYS_ID: 1, COM_OF_LOSS_T: 1.0, COM_OBL_RC_ACT: hold}
  instances:
    count: 3
    spawn_step_ned_m: [0, 10, 0]
  vehicles:
    - {instance: 2, px4: {COM_OBL_RC_ACT: land}}
)");
  Sim sim(cfg);
  ASSERT_TRUE(sim.ready) << sim.process.stderr_text();
  ASSERT_EQ(sim.links.size(), 3U) << sim.process.stderr_text();
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < 3; ++i) {
    const Opened& o = sim.links[static_cast<size_t>(i)];
    EXPECT_EQ(o.instance, i);
    EXPECT_EQ(o.sysid, 1 + i);  // MAV_SYS_ID + instance
    clients.push_back(std::make_unique<Client>(mr::loopback(o.port), static_cast<std::uint8_t>(o.sysid)));
  }
  EXPECT_NE(sim.links[0].port, sim.links[1].port);
  EXPECT_NE(sim.links[1].port, sim.links[2].port);
  std::vector<Client*> all{clients[0].get(), clients[1].get(), clients[2].get()};
  pump_all(all, 2500ms);

  // Each port speaks for its own aircraft only, and each aircraft stands at its own spawn point.
  for (int i = 0; i < 3; ++i) {
    Client& c = *clients[static_cast<size_t>(i)];
    ASSERT_EQ(c.from_sysid.size(), 1U) << "instance " << i;
    EXPECT_EQ(c.from_sysid.begin()->first, c.target);
    ASSERT_TRUE(c.positions.count(c.target)) << "instance " << i;
    EXPECT_NEAR(c.positions[c.target].y, 10.0 * i, 0.5) << "instance " << i;
    EXPECT_NEAR(c.positions[c.target].x, 0.0, 0.5) << "instance " << i;
    EXPECT_TRUE(c.in_mode(ml::px4_mode::posctl, false)) << "instance " << i;
  }

  // A command for aircraft 2 sent to aircraft 1's port is not aircraft 1's: it is dropped (no ack, not armed);
  // the marker addressed to aircraft 1 is the first ack to come back.
  Client& c0 = *clients[0];
  c0.send(command(2, ml::MavCmd::component_arm_disarm, 1.0F));
  const auto marker = c0.ack_of(command(1, ml::MavCmd::request_message, static_cast<float>(ml::Heartbeat::kId)));
  ASSERT_TRUE(marker.has_value());
  EXPECT_EQ(marker->first, 1);
  EXPECT_EQ(marker->second.command, ml::MavCmd::request_message);

  // Aircraft 1 and 3 go Offboard and climb; aircraft 2 stays on the ground, disarmed.
  for (Client* c : {clients[0].get(), clients[2].get()}) {
    c->setpoint = climb(c->target, -1.0F);
    c->stream = true;
  }
  pump_all(all, 1200ms);
  for (Client* c : {clients[0].get(), clients[2].get()}) {
    const auto mode = c->ack_of(ml::make_px4_set_mode(ml::px4_mode::offboard, false, c->target, 1));
    ASSERT_TRUE(mode.has_value());
    EXPECT_EQ(mode->first, c->target);
    EXPECT_EQ(mode->second.result, ml::MavResult::accepted);
    const auto arm = c->ack_of(command(c->target, ml::MavCmd::component_arm_disarm, 1.0F));
    ASSERT_TRUE(arm.has_value());
    EXPECT_EQ(arm->second.result, ml::MavResult::accepted);
  }
  const auto climbed = [&](Client& c) { return c.positions.count(c.target) && c.positions[c.target].z < -1.0F; };
  const auto until = Clock::now() + 15s;
  while (Clock::now() < until && !(climbed(*clients[0]) && climbed(*clients[2]))) pump_all(all, 200ms);
  ASSERT_TRUE(climbed(*clients[0])) << sim.process.stderr_text();
  ASSERT_TRUE(climbed(*clients[2])) << sim.process.stderr_text();
  EXPECT_TRUE(clients[0]->in_mode(ml::px4_mode::offboard, true));
  EXPECT_TRUE(clients[1]->in_mode(ml::px4_mode::posctl, false));
  EXPECT_TRUE(clients[2]->in_mode(ml::px4_mode::offboard, true));

  // Aircraft 1's stream stops: it alone falls back to Hold (COM_OF_LOSS_T 1 s); aircraft 3 keeps Offboard.
  clients[0]->stream = false;
  const auto stopped = Clock::now();
  while (Clock::now() - stopped < 3s && !clients[0]->in_mode(ml::px4_mode::auto_loiter, true)) pump_all(all, 100ms);
  EXPECT_TRUE(clients[0]->in_mode(ml::px4_mode::auto_loiter, true)) << sim.process.stderr_text();
  pump_all(all, 1500ms);  // a heartbeat of each after the change
  EXPECT_TRUE(clients[2]->in_mode(ml::px4_mode::offboard, true));
  EXPECT_TRUE(clients[1]->in_mode(ml::px4_mode::posctl, false));

  // Then aircraft 3's stream stops: its own loss action (Land) rather than the shared Hold.
  clients[2]->stream = false;
  const auto stopped3 = Clock::now();
  while (Clock::now() - stopped3 < 3s && !clients[2]->in_mode(ml::px4_mode::auto_land, true)) pump_all(all, 100ms);
  EXPECT_TRUE(clients[2]->in_mode(ml::px4_mode::auto_land, true)) << sim.process.stderr_text();
  EXPECT_TRUE(clients[0]->in_mode(ml::px4_mode::auto_loiter, true));

  sim.process.signal(SIGTERM);
  EXPECT_EQ(sim.process.wait(10s), 0);
  const std::string log = sim.process.stderr_text();
  EXPECT_NE(log.find("\"event\":\"vehicle_sim.stop\""), std::string::npos) << log;
  // Counters per aircraft: instance 0 ignored the command for system 2.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("\"event\":\"vehicle_sim.link\"[^\\n]*\"instance\":0[^\\n]*\"ignored_target\":([0-9]+)")))
      << log;
  EXPECT_GE(std::stoi(m[1]), 1);
}

TEST(VehicleSimFleet, InstancesFromTheCommandLineOnTheShippedConfig) {
  Sim sim(kSource / "config" / "vehicle-sim.yaml", {"--instances", "2"});
  ASSERT_TRUE(sim.ready) << sim.process.stderr_text();
  ASSERT_EQ(sim.links.size(), 2U) << sim.process.stderr_text();
  EXPECT_EQ(sim.links[0].sysid, 1);
  EXPECT_EQ(sim.links[1].sysid, 2);
  Client c(mr::loopback(sim.links[1].port), 2);
  ASSERT_TRUE(c.pump(5s, [](const ml::Frame& f) { return ml::decode<ml::Heartbeat>(f).has_value(); }));
  EXPECT_EQ(c.heartbeats.begin()->first, 2);
  sim.process.signal(SIGTERM);
  EXPECT_EQ(sim.process.wait(10s), 0);
}

TEST(VehicleSimFleet, SharedLinkEachAnswersAsItsOwnSysid) {
  const fs::path dir = vdt::testing::fresh_temp_dir("vehicle-sim-shared");
  const fs::path cfg = write(dir, "shared.yaml", R"(vehicle_sim:
  instances: {count: 2, shared_link: true, spawn_step_ned_m: [5, 0, 0]}
)");
  Sim sim(cfg);
  ASSERT_TRUE(sim.ready) << sim.process.stderr_text();
  ASSERT_EQ(sim.links.size(), 1U) << sim.process.stderr_text();  // one socket for both
  Client c(mr::loopback(sim.links[0].port), 1);
  c.pump(2500ms);
  EXPECT_EQ(c.from_sysid.size(), 2U);
  ASSERT_TRUE(c.heartbeats.count(1) && c.heartbeats.count(2));
  ASSERT_TRUE(c.positions.count(1) && c.positions.count(2));
  EXPECT_NEAR(c.positions[2].x - c.positions[1].x, 5.0, 0.5);
  // Arm aircraft 2 only: the ack comes from system 2, and only aircraft 2 shows armed.
  const auto arm = c.ack_of(command(2, ml::MavCmd::component_arm_disarm, 1.0F));
  ASSERT_TRUE(arm.has_value());
  EXPECT_EQ(arm->first, 2);
  EXPECT_EQ(arm->second.result, ml::MavResult::accepted);
  c.pump(1500ms);
  EXPECT_NE(c.heartbeats[2].base_mode & ml::mode_flag::safety_armed, 0);
  EXPECT_EQ(c.heartbeats[1].base_mode & ml::mode_flag::safety_armed, 0);
  const auto to1 = c.ack_of(command(1, ml::MavCmd::request_message, static_cast<float>(ml::Heartbeat::kId)));
  ASSERT_TRUE(to1.has_value());
  EXPECT_EQ(to1->first, 1);
  sim.process.signal(SIGTERM);
  EXPECT_EQ(sim.process.wait(10s), 0);
}

TEST(VehicleSimFleet, BadFleetConfigurationNamesFileLineAndKey) {
  const fs::path dir = vdt::testing::fresh_temp_dir("vehicle-sim-fleet-bad");
  const auto check = [&](const std::string& name, const std::string& text, const std::vector<std::string>& extra,
                         int code, const std::string& expect) {
    const fs::path cfg = write(dir, name, text);
    std::vector<std::string> args{"--config", cfg.string(), "--check-config"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = vdt::testing::run_program(vdt::testing::program_path("vehicle-sim"), args);
    EXPECT_EQ(r.exit_code, code) << name << ": " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << name << ": " << r.err;
  };
  // System ids past 255.
  check("sysid.yaml", "vehicle_sim:\n  px4: {MAV_SYS_ID: 250}\n  instances:\n    count: 10\n", {}, 78,
        "vehicle_sim.instances");
  check("sysid.yaml", "vehicle_sim:\n  px4: {MAV_SYS_ID: 250}\n  instances:\n    count: 10\n", {}, 78, "past 255");
  // Ports past 65535.
  check("port.yaml", "vehicle_sim:\n  link: {port: 65530}\n  instances: {count: 10}\n", {}, 78, "past 65535");
  // Two entries for one instance, with the line of the second.
  check("twice.yaml",
        "vehicle_sim:\n  instances: {count: 2}\n  vehicles:\n    - {instance: 1}\n    - {instance: 1}\n", {}, 78,
        "listed twice");
  check("twice.yaml",
        "vehicle_sim:\n  instances: {count: 2}\n  vehicles:\n    - {instance: 1}\n    - {instance: 1}\n", {}, 78,
        ":5");
  // An unknown key in an entry.
  check("unknown.yaml", "vehicle_sim:\n  vehicles:\n    - {instance: 0, colour: red}\n", {}, 78, "colour");
  // --instances that the file's system id cannot take: a usage error.
  check("cli.yaml", "vehicle_sim:\n  px4: {MAV_SYS_ID: 250}\n", {"--instances", "10"}, 64, "past 255");
}

}  // namespace
