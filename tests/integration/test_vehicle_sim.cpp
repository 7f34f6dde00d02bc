// vehicle-sim as a real process on a kernel-chosen loopback port, driven by a test-side MAVLink client
// (libs/mavlink + a UdpSocket) the way a MAVSDK-style bridge drives PX4: heartbeat as a PX4 VTOL, Offboard
// refused without a setpoint stream, accepted with one, arming, an upward velocity setpoint takes off, the
// loss failsafe after the stream stops; signing required with a replayed frame rejected; the program edge.
// "Not received" is decided by a marker command sent after the frame in question: its ack must come first.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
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

std::uint16_t port_from_log(const std::string& log) {
  std::smatch m;
  const std::regex re("\"event\":\"link.open\"[^\\n]*\"port\":([0-9]+)");
  if (!std::regex_search(log, m, re)) return 0;
  return static_cast<std::uint16_t>(std::stoi(m[1].str()));
}

ml::CommandLong command(ml::MavCmd cmd, float p1 = 0, float p2 = 0) {
  ml::CommandLong c;
  c.target_system = 1;
  c.target_component = 1;
  c.command = cmd;
  c.param1 = p1;
  c.param2 = p2;
  return c;
}

ml::SetPositionTargetLocalNed climb(float vz) {
  ml::SetPositionTargetLocalNed sp;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = ml::MavFrame::local_ned;
  sp.type_mask = ml::typemask::velocity_yaw;
  sp.vz = vz;
  return sp;
}

// A ground station: heartbeat at 1 Hz as GCS, optional setpoint stream at 20 Hz, everything it hears parsed.
class Client : public vdt::testing::OffboardLink {
 public:
  Client(mr::Ipv4Address vehicle, std::optional<ml::SigningKey> key = std::nullopt)
      : OffboardLink(vehicle, key ? ml::Sender(255, 190, ml::Signer(*key, 1)) : ml::Sender(255, 190),
                     ml::StreamParser(ml::ParserConfig{}, key ? std::optional(ml::SignatureVerifier(*key)) : std::nullopt)) {
    setpoint = climb(0.0F);
  }

  // The first COMMAND_ACK that arrives within the timeout.
  std::optional<ml::CommandAck> next_ack(std::chrono::milliseconds timeout = 3s) {
    std::optional<ml::CommandAck> ack;
    pump(timeout, [&](const ml::Frame& f) {
      ack = ml::decode<ml::CommandAck>(f);
      return ack.has_value();
    });
    return ack;
  }
  std::optional<ml::MavResult> ack_of(const ml::CommandLong& c) {
    send(c);
    auto a = next_ack();
    if (!a) return std::nullopt;
    EXPECT_EQ(a->command, c.command);
    return a->result;
  }
  bool wait_mode(ml::Px4Mode mode, std::chrono::milliseconds timeout) {
    return pump(timeout, [&](const ml::Frame& f) {
      auto hb = ml::decode<ml::Heartbeat>(f);
      return hb && hb->custom_mode == ml::encode_px4_custom_mode(mode);
    });
  }

  std::optional<ml::Heartbeat> last_heartbeat;
  std::optional<ml::LocalPositionNed> last_position;
  std::uint64_t received = 0;
  std::uint64_t received_unsigned = 0;

 private:
  void on_frame(const ml::Frame& f) override {
    ++received;
    if (!f.is_signed()) ++received_unsigned;
    if (auto hb = ml::decode<ml::Heartbeat>(f)) last_heartbeat = *hb;
    if (auto lp = ml::decode<ml::LocalPositionNed>(f)) last_position = *lp;
  }
};

struct Sim {
  explicit Sim(const fs::path& config)
      : process(vdt::testing::program_path("vehicle-sim"),
                {"--config", config.string(), "--port", "0", "--log-format", "json"}) {
    ready = process.wait_for_output("vehicle_sim.ready", 30s);
    port = port_from_log(process.stderr_text());
  }
  mr::Ipv4Address address() const { return mr::loopback(port); }
  vdt::testing::ChildProcess process;
  bool ready = false;
  std::uint16_t port = 0;
};

TEST(VehicleSimProcess, OffboardLikeMavsdkAgainstPx4) {
  // The shipped "real aircraft" configuration (noise, wind, delays) with Hold as the loss action.
  Sim sim(kSource / "config" / "vehicle-sim.yaml");
  ASSERT_TRUE(sim.ready) << sim.process.stderr_text();
  ASSERT_NE(sim.port, 0) << sim.process.stderr_text();
  Client gcs(sim.address());

  // 1. Heartbeat of a PX4 VTOL in Position mode, disarmed.
  ASSERT_TRUE(gcs.pump(5s, [](const ml::Frame& f) { return ml::decode<ml::Heartbeat>(f).has_value(); }))
      << sim.process.stderr_text();
  ASSERT_TRUE(gcs.last_heartbeat.has_value());
  EXPECT_EQ(gcs.last_heartbeat->autopilot, ml::MavAutopilot::px4);
  EXPECT_EQ(gcs.last_heartbeat->type, ml::MavType::vtol_tiltrotor);
  EXPECT_EQ(gcs.last_heartbeat->custom_mode, ml::encode_px4_custom_mode(ml::px4_mode::posctl));
  EXPECT_EQ(gcs.last_heartbeat->base_mode & ml::mode_flag::safety_armed, 0);

  // 2. Offboard without a stream: temporarily rejected.
  EXPECT_EQ(gcs.ack_of(ml::make_px4_set_mode(ml::px4_mode::offboard, false, 1, 1)), ml::MavResult::temporarily_rejected);

  // 3. Stream an upward velocity setpoint at 20 Hz, then Offboard, then arm (MAVSDK's order).
  gcs.setpoint = climb(-1.0F);
  gcs.stream = true;
  gcs.pump(1200ms, [](const ml::Frame&) { return false; });
  ASSERT_TRUE(gcs.last_position.has_value());
  const float z0 = gcs.last_position->z;
  EXPECT_EQ(gcs.ack_of(ml::make_px4_set_mode(ml::px4_mode::offboard, false, 1, 1)), ml::MavResult::accepted);
  EXPECT_EQ(gcs.ack_of(command(ml::MavCmd::component_arm_disarm, 1.0F)), ml::MavResult::accepted);
  ASSERT_TRUE(gcs.pump(2s, [](const ml::Frame& f) {
    auto hb = ml::decode<ml::Heartbeat>(f);
    return hb && (hb->base_mode & ml::mode_flag::safety_armed) != 0 &&
           hb->custom_mode == ml::encode_px4_custom_mode(ml::px4_mode::offboard);
  }));

  // 4. It takes off: LOCAL_POSITION_NED z decreases by more than a metre (noise is 2 cm).
  ASSERT_TRUE(gcs.pump(15s, [&](const ml::Frame& f) {
    auto lp = ml::decode<ml::LocalPositionNed>(f);
    return lp && lp->z < z0 - 1.0F;
  })) << "z0=" << z0 << " last z=" << (gcs.last_position ? gcs.last_position->z : 0.0F) << "\n"
      << sim.process.stderr_text();
  EXPECT_LT(gcs.last_position->vz, 0.0F);
  EXPECT_EQ(gcs.last_heartbeat->custom_mode, ml::encode_px4_custom_mode(ml::px4_mode::offboard));

  // 5. Stop the stream: within COM_OF_LOSS_T (1 s) + margin the heartbeat shows Hold.
  gcs.stream = false;
  const auto stopped = Clock::now();
  ASSERT_TRUE(gcs.wait_mode(ml::px4_mode::auto_loiter, 3s)) << sim.process.stderr_text();
  EXPECT_LT(Clock::now() - stopped, 3s);
  EXPECT_NE(gcs.last_heartbeat->base_mode & ml::mode_flag::safety_armed, 0);  // still armed, holding

  // 6. SIGTERM: clean exit with the counts in the final line.
  sim.process.signal(SIGTERM);
  EXPECT_EQ(sim.process.wait(10s), 0);
  const std::string log = sim.process.stderr_text();
  EXPECT_NE(log.find("vehicle_sim.stop"), std::string::npos) << log;
  EXPECT_NE(log.find("\"setpoints_rejected\":0"), std::string::npos) << log;
}

TEST(VehicleSimProcess, SigningRequiredAndReplayRejected) {
  const fs::path dir = vdt::testing::fresh_temp_dir("vehicle-sim-signing");
  const auto key = ml::SigningKey::from_passphrase("vehicle-sim integration");
  {
    std::ofstream k(dir / "key.hex");
    for (std::uint8_t b : key.bytes()) {
      constexpr char kHex[] = "0123456789abcdef";
      k << kHex[b >> 4U] << kHex[b & 15U];
    }
    k << "\n";
  }
  // A signing key file is the aircraft's secret: vehicle-sim refuses one that others can read.
  fs::permissions(dir / "key.hex", fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  std::ofstream(dir / "sim.yaml") << "vehicle_sim:\n"
                                     "  link: {address: 127.0.0.1, port: 0}\n"
                                     "  signing: {mode: required, key_file: key.hex}\n"
                                     "  px4: {COM_OBL_RC_ACT: land}\n";
  Sim sim(dir / "sim.yaml");
  ASSERT_TRUE(sim.ready) << sim.process.stderr_text();
  ASSERT_NE(sim.port, 0);

  // Unsigned: everything the client sends (heartbeats, the command) is dropped; no ack ever comes, and the
  // vehicle's own frames are signed.
  Client plain(sim.address());
  plain.send(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, false, 1, 1));
  EXPECT_FALSE(plain.next_ack(1500ms).has_value());
  EXPECT_GT(plain.received, 0U);
  EXPECT_EQ(plain.received_unsigned, 0U);
  ASSERT_TRUE(plain.last_heartbeat.has_value());
  EXPECT_EQ(plain.last_heartbeat->custom_mode, ml::encode_px4_custom_mode(ml::px4_mode::posctl));
  sim.process.signal(SIGTERM);
  ASSERT_EQ(sim.process.wait(10s), 0);
  {
    std::smatch m;
    const std::string log = sim.process.stderr_text();
    ASSERT_TRUE(std::regex_search(log, m, std::regex("\"unsigned_rejected\":([0-9]+)"))) << log;
    EXPECT_GE(std::stoi(m[1].str()), 2);  // at least the heartbeat and the command
    EXPECT_NE(log.find("\"commands\":0"), std::string::npos) << log;
  }

  // A fresh vehicle, the signed client first: signed commands obeyed, a replay dropped.
  Sim sim2(dir / "sim.yaml");
  ASSERT_TRUE(sim2.ready) << sim2.process.stderr_text();
  Client signed_gcs(sim2.address(), key);
  const ml::Frame hold = signed_gcs.send(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, false, 1, 1));
  auto ack = signed_gcs.next_ack();
  ASSERT_TRUE(ack.has_value()) << sim2.process.stderr_text();
  EXPECT_EQ(ack->result, ml::MavResult::accepted);
  EXPECT_EQ(signed_gcs.ack_of(ml::make_px4_set_mode(ml::px4_mode::posctl, false, 1, 1)), ml::MavResult::accepted);
  signed_gcs.send_frame(hold);  // the captured Hold frame again, byte for byte
  const auto marker = signed_gcs.ack_of(command(ml::MavCmd::set_message_interval, 32.0F, 0.0F));
  EXPECT_EQ(marker, ml::MavResult::accepted);  // its ack came first: the replay got none
  ASSERT_TRUE(signed_gcs.wait_mode(ml::px4_mode::posctl, 3s));  // still Position, not Hold
  EXPECT_EQ(signed_gcs.received_unsigned, 0U);  // every vehicle frame signed and verified
  sim2.process.signal(SIGTERM);
  ASSERT_EQ(sim2.process.wait(10s), 0);
  const std::string log = sim2.process.stderr_text();
  EXPECT_NE(log.find("\"replay\":1"), std::string::npos) << log;
  EXPECT_NE(log.find("\"bad_signature\":0"), std::string::npos) << log;
  fs::remove_all(dir);
}

TEST(VehicleSimProcess, ProgramEdge) {
  using vdt::testing::run_program;
  const auto program = vdt::testing::program_path("vehicle-sim");
  const auto help = run_program(program, {"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--port"), std::string::npos);
  EXPECT_EQ(run_program(program, {"--version"}).exit_code, 0);
  const auto check = run_program(program, {"--config", (kSource / "config/vehicle-sim.yaml").string(), "--check-config"});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  const fs::path dir = vdt::testing::fresh_temp_dir("vehicle-sim-bad");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"vehicle_sim:\n  link: {port: 14580, colour: red}\n", "colour"},
      {"vehicle_sim:\n  px4: {COM_OF_LOSS_T: 100}\n", "COM_OF_LOSS_T"},
      {"vehicle_sim:\n  px4: {COM_OBL_RC_ACT: terminate}\n", "COM_OBL_RC_ACT"},
      {"vehicle_sim:\n  link: {address: 10.0.0.1}\n", "address"},
      {"vehicle_sim:\n  telemetry: {noise: {position_m: -1}}\n", "position_m"},
      {"vehicle_sim:\n  signing: {mode: required}\n", "key_file"},
  };
  for (const auto& [text, key] : bad) {
    std::ofstream(dir / "bad.yaml") << text;
    const auto r = run_program(program, {"--config", (dir / "bad.yaml").string(), "--check-config"});
    EXPECT_EQ(r.exit_code, 78) << text << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
  }
  fs::remove_all(dir);
}

}  // namespace
