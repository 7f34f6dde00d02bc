// MAVLink 2 signing end to end over real loopback UDP (docs/MAVLINK.md "Signing"):
// 1. An aircraft (vehicle-sim, signing required, no key yet) is given its key as PX4 is: `vdt signing keygen`
//    makes the key file, `vdt signing provision` sends SETUP_SIGNING over the trusted link (the GCS link
//    standing for USB); the aircraft stores it (mode 600) and flies Offboard for a client that signs with it.
//    A stranger on the radio link (his frames arrive from the same address, as on a radio) injects unsigned
//    and replayed SET_POSITION_TARGET_LOCAL_NED and COMMAND_LONG (disarm, mode change) and a SETUP_SIGNING of
//    his own: nothing moves, the key file is unchanged, and the aircraft counts and reports it (STATUSTEXT,
//    its stop log).
// 2. d2p-gateway with that aircraft's key behind a radio the stranger also talks on: the gateway flies on, and
//    counts the unsigned, replayed and forged frames in LinkStatus and reports them by a rate-limited Event.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "vdt/bus/reader.hpp"
#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/files.hpp"
#include "vdt/testing/offboard_link.hpp"
#include "vdt/testing/eventually.hpp"

namespace {

namespace fs = std::filesystem;
namespace ml = vdt::mavlink;
namespace mr = vdt::mavlink_router;
namespace bus = vdt::bus;
namespace msg = vdt::msg;
using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using vdt::testing::eventually;

// The JSON log lines of `log` whose event is `event`.
std::vector<json> log_events(const std::string& log, const std::string& event) {
  std::vector<json> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"event\":\"" + event + "\"") == std::string::npos) continue;
    const json j = json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(j);
  }
  return out;
}

std::uint16_t link_port(const std::string& log, const std::string& link) {
  for (const json& j : log_events(log, "link.open"))
    if (j.value("link", "") == link) return static_cast<std::uint16_t>(j.value("port", 0));
  return 0;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

unsigned mode_bits(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? (st.st_mode & 0777U) : 0xFFFFU;
}

ml::SetPositionTargetLocalNed velocity(float vx, float vz) {
  ml::SetPositionTargetLocalNed sp;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = ml::MavFrame::local_ned;
  sp.type_mask = ml::typemask::velocity_yaw;
  sp.vx = vx;
  sp.vz = vz;
  return sp;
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

// The radio link's ground end: the legitimate client signs with the key; the stranger's frames leave from the
// same socket, because on a radio the aircraft cannot tell who transmitted.
class RadioClient : public vdt::testing::OffboardLink {
 public:
  RadioClient(mr::Ipv4Address vehicle, const ml::SigningKey& key)
      : OffboardLink(vehicle, ml::Sender(245, 190, ml::Signer(key, 0)),
                     ml::StreamParser(ml::ParserConfig{}, ml::SignatureVerifier(key))) {
    setpoint = velocity(0.0F, 0.0F);
  }
  // The stranger's frames leave from the same socket.
  void inject(const ml::Frame& f) { send_frame(f); }

  std::optional<ml::MavResult> ack_of(const ml::CommandLong& c, std::chrono::milliseconds timeout = 3s) {
    send(c);
    std::optional<ml::MavResult> result;
    pump(timeout, [&](const ml::Frame& f) {
      auto a = ml::decode<ml::CommandAck>(f);
      if (a && a->command == c.command) result = a->result;
      return result.has_value();
    });
    return result;
  }
  [[nodiscard]] bool armed() const {
    return last_heartbeat && (last_heartbeat->base_mode & ml::mode_flag::safety_armed) != 0;
  }
  [[nodiscard]] bool in(ml::Px4Mode mode) const {
    return last_heartbeat && last_heartbeat->custom_mode == ml::encode_px4_custom_mode(mode);
  }

  std::optional<ml::Heartbeat> last_heartbeat;
  std::optional<ml::LocalPositionNed> last_position;
  std::vector<std::string> texts;

 private:
  void on_frame(const ml::Frame& f) override {
    if (auto hb = ml::decode<ml::Heartbeat>(f)) last_heartbeat = *hb;
    if (auto lp = ml::decode<ml::LocalPositionNed>(f)) last_position = *lp;
    if (auto t = ml::decode<ml::Statustext>(f)) texts.emplace_back(t->text.data(), ::strnlen(t->text.data(), t->text.size()));
  }
};

std::string sim_yaml(const std::string& key_file, bool trusted_gcs) {
  return "vehicle_sim:\n"
         "  link: {address: 127.0.0.1, port: 0}\n"
         "  gcs_link: {enabled: true, address: 127.0.0.1, port: 0}\n"
         "  signing: {mode: required, key_file: " + key_file + (trusted_gcs ? ", trusted_link: gcs" : "") + "}\n"
         "  px4: {COM_OBL_RC_ACT: hold}\n";
}

// The vehicle_sim.link stop-log line of one link.
json link_counters(const std::string& log, const std::string& link) {
  for (const json& j : log_events(log, "vehicle_sim.link"))
    if (j.value("link", "") == link) return j;
  return json::object();
}

TEST(SigningLink, ProvisionedOverUsbThenAStrangerOnTheRadioMovesNothing) {
  const fs::path dir = vdt::testing::fresh_temp_dir("signing-link");
  fs::create_directories(dir / "aircraft");
  const fs::path ground_key = dir / "kp2-1.key";
  const fs::path aircraft_key = dir / "aircraft" / "kp2-1.key";
  const auto vdt = vdt::testing::program_path("vdt");

  // The key: 64 hex digits, owner-only; keygen refuses to overwrite it.
  auto r = vdt::testing::run_program(vdt, {"signing", "keygen", ground_key.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(mode_bits(ground_key), 0600U);
  EXPECT_EQ(file_text(ground_key).size(), 65U);
  EXPECT_EQ(file_text(ground_key).find_first_not_of("0123456789abcdef"), 64U);
  r = vdt::testing::run_program(vdt, {"signing", "keygen", ground_key.string()});
  EXPECT_NE(r.exit_code, 0);
  const ml::SigningKey key = ml::read_key_file(ground_key);

  std::ofstream(dir / "sim.yaml") << sim_yaml("aircraft/kp2-1.key", true);
  vdt::testing::ChildProcess sim(vdt::testing::program_path("vehicle-sim"),
                                 {"--config", (dir / "sim.yaml").string(), "--log-format", "json"});
  ASSERT_TRUE(sim.wait_for_output("vehicle_sim.ready", 30s)) << sim.stderr_text();
  const std::uint16_t radio_port = link_port(sim.stderr_text(), "offboard");
  const std::uint16_t usb_port = link_port(sim.stderr_text(), "gcs");
  ASSERT_NE(radio_port, 0) << sim.stderr_text();
  ASSERT_NE(usb_port, 0) << sim.stderr_text();

  // Not provisioned, signing required: the radio link obeys nobody, signed or not.
  RadioClient radio(mr::loopback(radio_port), key);
  EXPECT_FALSE(radio.ack_of(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, false, 1, 1), 1500ms).has_value());

  // A SETUP_SIGNING over the radio is refused (the stranger would make himself the owner).
  {
    ml::SetupSigning s;
    s.target_system = 1;
    s.target_component = 1;
    s.secret_key.fill(0x5A);
    ml::Sender stranger(200, 190);
    radio.inject(stranger.encode(s));
    radio.pump(300ms);
    EXPECT_FALSE(fs::exists(aircraft_key));
  }

  // Provisioned over the trusted link: stored owner-only, byte for byte the ground's key.
  r = vdt::testing::run_program(vdt, {"signing", "provision", "--key", ground_key.string(), "--to",
                                      "127.0.0.1:" + std::to_string(usb_port), "--timeout", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << sim.stderr_text();
  EXPECT_NE(r.out.find("took the key"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(aircraft_key));
  EXPECT_EQ(mode_bits(aircraft_key), 0600U);
  EXPECT_EQ(file_text(aircraft_key), file_text(ground_key));

  // The legitimate client: a signed Hold (captured for the stranger), then Offboard, armed, climbing.
  ASSERT_EQ(radio.ack_of(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, false, 1, 1)), ml::MavResult::accepted)
      << sim.stderr_text();
  radio.pump(100ms);  // the last unsigned telemetry from before the key is through
  const auto refused_before = radio.parser().stats().bad_signature + radio.parser().stats().unsigned_rejected;
  const ml::Frame captured_hold = radio.send(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, false, 1, 1));
  radio.stream = true;
  radio.setpoint = velocity(0.0F, 0.0F);
  radio.pump(1200ms);
  const ml::Frame captured_descend = radio.send(velocity(0.0F, 1.5F));  // a signed "down", for the replay
  ASSERT_EQ(radio.ack_of(ml::make_px4_set_mode(ml::px4_mode::offboard, false, 1, 1)), ml::MavResult::accepted);
  ASSERT_EQ(radio.ack_of(command(ml::MavCmd::component_arm_disarm, 1.0F)), ml::MavResult::accepted);
  radio.setpoint = velocity(0.0F, -1.0F);
  ASSERT_TRUE(radio.pump(10s, [&](const ml::Frame&) { return radio.last_position && radio.last_position->z < -2.0F; }))
      << "the aircraft did not climb to 2 m";
  ASSERT_TRUE(radio.armed() && radio.in(ml::px4_mode::offboard));

  // The stranger, for 3 s while the client streams on: unsigned disarm (forced) and Hold, unsigned
  // setpoints flying off at 8 m/s, the captured signed Hold and "down" again, a frame signed with his key.
  ml::Sender stranger(245, 190);  // he even claims the client's ids
  ml::Sender forger(245, 190, ml::Signer(ml::SigningKey::from_passphrase("a stranger's key"), 0));
  int unsigned_sent = 0, replayed = 0, forged = 0;
  auto next_injection = Clock::now();
  radio.every_tick = [&] {
    if (Clock::now() < next_injection) return;
    next_injection = Clock::now() + 50ms;
    radio.inject(stranger.encode(velocity(8.0F, 2.0F)));
    radio.inject(stranger.encode(command(ml::MavCmd::component_arm_disarm, 0.0F, 21196.0F)));
    radio.inject(stranger.encode(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, true, 1, 1)));
    unsigned_sent += 3;
    radio.inject(captured_hold);
    radio.inject(captured_descend);
    replayed += 2;
    radio.inject(forger.encode(command(ml::MavCmd::component_arm_disarm, 0.0F, 21196.0F)));
    ++forged;
  };
  float lowest = -1e9F, fastest_north = 0.0F;
  bool left_offboard = false, disarmed = false;
  radio.pump(3s, [&](const ml::Frame& f) {
    if (ml::decode<ml::Heartbeat>(f)) {
      left_offboard = left_offboard || !radio.in(ml::px4_mode::offboard);
      disarmed = disarmed || !radio.armed();
    }
    if (auto lp = ml::decode<ml::LocalPositionNed>(f)) {
      fastest_north = std::max(fastest_north, lp->vx);
      lowest = std::max(lowest, lp->z);  // NED: larger z is lower
    }
    return false;
  });
  radio.every_tick = nullptr;
  EXPECT_FALSE(left_offboard) << "a stranger's mode change was obeyed";
  EXPECT_FALSE(disarmed) << "a stranger's disarm was obeyed";
  EXPECT_LT(fastest_north, 1.0F) << "the stranger's 8 m/s setpoints were followed";
  EXPECT_LT(lowest, -2.0F) << "the aircraft went down (replayed descend setpoints?)";
  ASSERT_TRUE(radio.last_position.has_value());
  EXPECT_LT(radio.last_position->vz, -0.5F) << "no longer climbing as the legitimate client asks";

  // The aircraft says so on the link: a STATUSTEXT with the counts, at most one per 5 s.
  radio.pump(6s, [&](const ml::Frame&) {
    return std::any_of(radio.texts.begin(), radio.texts.end(), [](const std::string& t) { return t.starts_with("Refused:"); });
  });
  const auto reports = std::count_if(radio.texts.begin(), radio.texts.end(), [](const std::string& t) { return t.starts_with("Refused:"); });
  EXPECT_GE(reports, 1) << "no rejection STATUSTEXT";
  EXPECT_LE(reports, 3) << "rejection reports are not rate-limited";
  // The key is still the aircraft's and still works.
  EXPECT_EQ(file_text(aircraft_key), file_text(ground_key));
  EXPECT_EQ(radio.ack_of(command(ml::MavCmd::set_message_interval, 32.0F, 0.0F)), ml::MavResult::accepted);
  EXPECT_EQ(radio.parser().stats().bad_signature + radio.parser().stats().unsigned_rejected, refused_before)
      << "the aircraft sent a frame not signed with the key";

  sim.signal(SIGTERM);
  ASSERT_EQ(sim.wait(10s), 0) << sim.stderr_text();
  const json offboard = link_counters(sim.stderr_text(), "offboard");
  const json gcs = link_counters(sim.stderr_text(), "gcs");
  ASSERT_FALSE(offboard.empty()) << sim.stderr_text();
  EXPECT_GE(offboard.value("unsigned_rejected", 0), unsigned_sent) << offboard.dump();
  EXPECT_GE(offboard.value("replay", 0), replayed) << offboard.dump();
  EXPECT_GE(offboard.value("bad_signature", 0), forged) << offboard.dump();
  EXPECT_GE(offboard.value("setup_signing_refused", 0), 0);
  EXPECT_EQ(offboard.value("setup_signing_accepted", -1), 0) << offboard.dump();
  EXPECT_GE(gcs.value("setup_signing_accepted", 0), 1) << gcs.dump();
  fs::remove_all(dir);
}

// Between the gateway and the aircraft: forwards both ways, and lets the test inject towards the gateway
// from the radio's own address (the aircraft's address as the gateway knows it).
class Radio {
 public:
  explicit Radio(mr::Ipv4Address aircraft)
      : socket_(mr::loopback(0)), aircraft_(aircraft), thread_([this](std::stop_token s) { loop(s); }) {}
  ~Radio() {
    thread_.request_stop();
    thread_.join();
  }
  std::uint16_t port() const { return socket_.local_address().port; }
  // Frames the aircraft sent so far, as they went to the gateway (for replaying).
  std::vector<ml::Frame> from_aircraft() const {
    std::lock_guard lock(mutex_);
    return captured_;
  }
  bool inject(const ml::Frame& f) {
    std::lock_guard lock(mutex_);
    if (!gateway_) return false;
    socket_.send_to(f.bytes(), *gateway_);
    return true;
  }

 private:
  void loop(std::stop_token stop) {
    std::vector<std::uint8_t> buf(65536);
    ml::StreamParser parser(ml::ParserConfig{});
    while (!stop.stop_requested()) {
      if (!socket_.wait_readable(5ms)) continue;
      for (;;) {
        const auto r = socket_.receive(buf);
        if (r.status != mr::IoStatus::done) break;
        const std::span<const std::uint8_t> d(buf.data(), r.size);
        std::lock_guard lock(mutex_);
        if (r.from == aircraft_) {
          if (gateway_) socket_.send_to(d, *gateway_);
          if (captured_.size() < 200) parser.feed_datagram(d, [&](const ml::Frame& f) { captured_.push_back(f); });
        } else if (ml::holds_checked_frame(d)) {
          gateway_ = r.from;
          socket_.send_to(d, aircraft_);
        }
      }
    }
  }
  mr::UdpSocket socket_;
  mr::Ipv4Address aircraft_;
  mutable std::mutex mutex_;
  std::optional<mr::Ipv4Address> gateway_;
  std::vector<ml::Frame> captured_;
  std::jthread thread_;
};

TEST(SigningLink, GatewayCountsRejectedFramesInLinkStatusAndEvents) {
  const int domain = vdt::testing::test_domain_id();
  vdt::testing::clean_shared_memory(domain);
  const fs::path dir = vdt::testing::fresh_temp_dir("signing-gateway");
  const fs::path key_file = dir / "kp2-1.key";
  ml::write_key_file(key_file, ml::random_key());
  const ml::SigningKey key = ml::read_key_file(key_file);

  std::ofstream(dir / "sim.yaml") << sim_yaml("kp2-1.key", false);
  vdt::testing::ChildProcess sim(vdt::testing::program_path("vehicle-sim"),
                                 {"--config", (dir / "sim.yaml").string(), "--log-format", "json"});
  ASSERT_TRUE(sim.wait_for_output("vehicle_sim.ready", 30s)) << sim.stderr_text();
  const std::uint16_t sim_port = link_port(sim.stderr_text(), "offboard");
  ASSERT_NE(sim_port, 0) << sim.stderr_text();
  Radio radio(mr::loopback(sim_port));

  bus::ParticipantOptions o;
  o.name = "test-signing-observer";
  o.domain_id = domain;
  bus::Participant participant(o);
  std::mutex m;
  std::optional<msg::LinkStatus> status;
  std::vector<msg::Event> signing_events;
  bus::Reader<msg::LinkStatus> ls_reader(participant, bus::topics::link_status, [&](const auto& s, const auto& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) status = s;
  });
  bus::Reader<msg::Event> ev_reader(participant, bus::topics::event, [&](const auto& e, const auto& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data && std::string(e.code().c_str()) == "signing.rejected") signing_events.push_back(e);
  });
  // The aircraft's own key file, given per vehicle.
  std::ofstream(dir / "d2p.yaml") << "d2p_gateway:\n  vehicles:\n    - vehicle_id: kp2-1\n"
                                     "      aircraft: {address: 127.0.0.1, port: " << radio.port() << "}\n"
                                     "      signing: {key_file: " << key_file.string() << "}\n"
                                     "  link_status_rate_hz: 10\n";
  vdt::testing::ChildProcess gateway(vdt::testing::program_path("d2p-gateway"), {"--config", (dir / "d2p.yaml").string()});
  const auto snapshot = [&] {
    std::lock_guard lock(m);
    return status;
  };
  ASSERT_TRUE(eventually([&] { auto s = snapshot(); return s && s->link_up(); }, 30s))
      << gateway.stderr_text() << sim.stderr_text();
  {
    const auto s = *snapshot();
    EXPECT_TRUE(s.signing_enabled());
    EXPECT_EQ(s.signing_unsigned_rejected() + s.signing_bad_signature() + s.signing_replayed(), 0U);
  }

  // The stranger, towards the gateway for 3 s: an unsigned HEARTBEAT claiming the aircraft is armed in Land,
  // the aircraft's own earlier frames again, and a frame signed with another key.
  ml::Sender spoof(1, 1);
  ml::Sender forger(1, 1, ml::Signer(ml::SigningKey::from_passphrase("a stranger's key"), 0));
  ml::Heartbeat lie;
  lie.type = ml::MavType::vtol_tiltrotor;
  lie.autopilot = ml::MavAutopilot::px4;
  lie.base_mode = ml::mode_flag::custom_mode_enabled | ml::mode_flag::safety_armed;
  lie.custom_mode = ml::encode_px4_custom_mode(ml::px4_mode::auto_land);
  ASSERT_TRUE(eventually([&] { return radio.from_aircraft().size() >= 20U; }, 10s));
  const auto old = radio.from_aircraft();
  std::uint64_t unsigned_sent = 0, replayed = 0, forged = 0;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(radio.inject(spoof.encode(lie)));
    ++unsigned_sent;
    radio.inject(old[static_cast<std::size_t>(i) % 20]);
    ++replayed;
    radio.inject(forger.encode(lie));
    ++forged;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(eventually([&] {
    auto s = snapshot();
    return s && s->signing_unsigned_rejected() >= unsigned_sent && s->signing_replayed() + s->signing_other_rejected() >= replayed &&
           s->signing_bad_signature() >= forged;
  }, 5s)) << [&] {
    auto s = snapshot();
    std::ostringstream why;
    if (s) why << "unsigned " << s->signing_unsigned_rejected() << " replayed " << s->signing_replayed() << " other "
               << s->signing_other_rejected() << " bad " << s->signing_bad_signature();
    return why.str();
  }();
  const auto s = *snapshot();
  EXPECT_TRUE(s.link_up());
  EXPECT_FALSE(s.aircraft_armed()) << "the gateway believed the stranger's heartbeat";
  EXPECT_NE(s.aircraft_custom_mode(), ml::encode_px4_custom_mode(ml::px4_mode::auto_land));
  // 3 s of rejections: one event (at most one per 10 s), naming the counts.
  std::this_thread::sleep_for(500ms);
  {
    std::lock_guard lock(m);
    ASSERT_EQ(signing_events.size(), 1U);
    EXPECT_EQ(std::string(signing_events[0].vehicle_id().c_str()), "kp2-1");
    EXPECT_NE(std::string(signing_events[0].text().c_str()).find("frames refused"), std::string::npos);
  }
  gateway.signal(SIGINT);
  EXPECT_EQ(gateway.wait(15s), 0) << gateway.stderr_text();
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), 0);
  fs::remove_all(dir);
}

}  // namespace
