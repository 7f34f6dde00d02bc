// d2p-gateway as a real process on the test's DDS domain, against a minimal scripted PX4 on a loopback UDP
// socket (port chosen by the kernel, passed through a temporary config). The test plays the twin: VehicleState
// at 100 Hz and ServiceHealth as "flight-dynamics". Checked: PX4's engagement order (stream before DO_SET_MODE,
// ACKs, arm after Offboard), the stream rate at the aircraft over 10 s, a 10 m/s twin clamped to 3 m/s, the
// re-anchor, telemetry as the physical VehicleState, LinkStatus with a TIMESYNC round trip, a DEGRADED twin
// service that does not stop a vehicle whose own twin is fresh, and a twin that stops mid-flight: Hold commanded within the threshold plus a margin, no setpoint made from a stale state.
#include <gtest/gtest.h>

#include <sched.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace mav = vdt::mavlink;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;
using vdt::testing::eventually;

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Just enough PX4 for the gateway: locks onto the first sender, answers DO_SET_MODE / arm with ACCEPTED and
// shows the result in its HEARTBEAT, answers TIMESYNC, streams HEARTBEAT (2 Hz) and LOCAL_POSITION_NED /
// ATTITUDE_QUATERNION (20 Hz). Every frame it receives is logged with its arrival time.
class ScriptedPx4 {
 public:
  struct Rx {
    mav::Frame frame;
    std::int64_t wall_ns;
  };

  ScriptedPx4() : socket_(vdt::mavlink_router::loopback(0)), thread_([this](std::stop_token s) { loop(s); }) {}

  std::uint16_t port() const { return socket_.local_address().port; }
  std::vector<Rx> log() const {
    std::lock_guard lock(mutex_);
    return log_;
  }
  template <class M>
  std::vector<std::pair<M, std::int64_t>> received() const {
    std::vector<std::pair<M, std::int64_t>> r;
    for (const auto& x : log())
      if (auto m = mav::decode<M>(x.frame)) r.emplace_back(*m, x.wall_ns);
    return r;
  }
  bool armed() const { return armed_.load(); }
  std::uint32_t custom_mode() const { return custom_mode_.load(); }
  static constexpr float kX = 5.0F, kY = -2.0F, kZ = -0.5F;

 private:
  void loop(std::stop_token stop) {
    std::vector<std::uint8_t> buf(65536);
    auto next_hb = Steady::now();
    auto next_pos = Steady::now();
    while (!stop.stop_requested()) {
      if (socket_.wait_readable(5ms)) {
        for (;;) {
          const auto r = socket_.receive(buf);
          if (r.status != vdt::mavlink_router::IoStatus::done) break;
          // PX4 locks onto the first sender, and only with a datagram that holds a MAVLink frame whose CRC
          // checks: the test domain's DDS ports lie in the ephemeral range (7400 + 250 * domain), so a
          // discovery probe can reach this socket before the gateway does and must not capture the link.
          const std::span<const std::uint8_t> datagram(buf.data(), r.size);
          if (!peer_ && mav::holds_checked_frame(datagram)) peer_ = r.from;
          if (!peer_ || !(r.from == *peer_)) continue;
          const std::int64_t at = wall_ns();
          parser_.feed_datagram(std::span<const std::uint8_t>(buf.data(), r.size), [&](const mav::Frame& f) {
            {
              std::lock_guard lock(mutex_);
              log_.push_back({f, at});
            }
            handle(f);
          });
        }
      }
      if (!peer_) continue;
      const auto now = Steady::now();
      if (now >= next_hb) {
        mav::Heartbeat hb;
        hb.type = mav::MavType::vtol_tiltrotor;
        hb.autopilot = mav::MavAutopilot::px4;
        hb.base_mode = static_cast<std::uint8_t>(mav::mode_flag::custom_mode_enabled |
                                                 (armed_ ? mav::mode_flag::safety_armed : 0));
        hb.custom_mode = custom_mode_;
        send(hb);
        mav::ExtendedSysState es;
        es.vtol_state = mav::MavVtolState::mc;
        es.landed_state = mav::MavLandedState::on_ground;
        send(es);
        next_hb += 500ms;
      }
      if (now >= next_pos) {
        mav::LocalPositionNed p;
        p.x = kX;
        p.y = kY;
        p.z = kZ;
        send(p);
        mav::AttitudeQuaternion q;
        q.yawspeed = 0.25F;
        send(q);
        next_pos += 50ms;
      }
    }
  }

  void handle(const mav::Frame& f) {
    if (auto c = mav::decode<mav::CommandLong>(f)) {
      mav::CommandAck ack;
      ack.command = c->command;
      ack.result = mav::MavResult::accepted;
      ack.target_system = f.sysid();
      ack.target_component = f.compid();
      if (auto m = mav::px4_mode_from_command(*c)) custom_mode_ = mav::encode_px4_custom_mode(*m);
      if (c->command == mav::MavCmd::component_arm_disarm) armed_ = c->param1 == 1.0F;
      send(ack);
    } else if (auto ts = mav::decode<mav::Timesync>(f); ts && ts->tc1 == 0) {
      mav::Timesync a;
      a.tc1 = wall_ns();
      a.ts1 = ts->ts1;
      send(a);
    }
  }

  template <class M>
  void send(const M& m) {
    const mav::Frame f = sender_.encode(m);
    (void)socket_.send_to(f.bytes(), *peer_);
  }

  vdt::mavlink_router::UdpSocket socket_;
  mav::Sender sender_{1, 1};
  mav::StreamParser parser_;
  std::optional<vdt::mavlink_router::Ipv4Address> peer_;
  std::atomic<bool> armed_{false};
  std::atomic<std::uint32_t> custom_mode_{mav::encode_px4_custom_mode(mav::px4_mode::posctl)};
  mutable std::mutex mutex_;
  std::vector<Rx> log_;
  std::jthread thread_;  // last: stops before the members it uses go
};

// The twin: VehicleState at 100 Hz, its velocity settable, its publication stoppable.
class TwinPublisher {
 public:
  explicit TwinPublisher(bus::Participant& p)
      : writer_(p, bus::topics::twin_state), thread_([this](std::stop_token s) { loop(s); }) {}
  void set_velocity(double vn) { vn_ = vn; }
  void stop_publishing() { live_ = false; }
  std::int64_t last_stamp() const { return last_stamp_.load(); }
  size_t matched_readers() const { return writer_.matched_readers(); }

 private:
  void loop(std::stop_token stop) {
    auto next = Steady::now();
    double x = 0.0;
    std::uint32_t seq = 0;
    while (!stop.stop_requested()) {
      next += 10ms;
      std::this_thread::sleep_until(next);
      if (!live_) continue;
      x += vn_ * 0.01;
      msg::VehicleState s;
      s.vehicle_id("kp2-1");
      s.source(msg::STATE_SOURCE_TWIN);
      s.sequence_number(seq++);
      const std::int64_t stamp = wall_ns();
      s.stamp_ns(stamp);
      msg::Vector3 p;
      p.x(x);
      s.position_ned_m(p);
      msg::Vector3 v;
      v.x(vn_);
      s.velocity_ned_mps(v);
      msg::Quaternion q;
      q.w(1.0);
      s.attitude(q);
      writer_.write(s);
      last_stamp_ = stamp;
    }
  }

  bus::Writer<msg::VehicleState> writer_;
  std::atomic<double> vn_{0.0};
  std::atomic<bool> live_{true};
  std::atomic<std::int64_t> last_stamp_{0};
  std::jthread thread_;
};

long index_of_first(const std::vector<ScriptedPx4::Rx>& log, mav::MavCmd cmd) {
  for (std::size_t i = 0; i < log.size(); ++i) {
    auto c = mav::decode<mav::CommandLong>(log[i].frame);
    if (c && c->command == cmd) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace

// The test plays a 100 Hz twin and checks the gateway's 300 ms stale threshold to tens of milliseconds, with a
// real gateway process. On the shared 2-core machine beside a full suite (load ~10) a thread of the twin
// publisher, of Fast DDS or of the gateway was starved for over 300 ms about once in eight runs: the gateway
// then did what it must — "twin state stale: newest is 323.8 ms old (threshold 300.0 ms)", Hold — and the
// engagement never completed ("never armed within 30 s") or ended early (23 Hz in the 10 s window, the Hold
// 2.2 s before the twin stopped). nice -10 made it rarer, not rare enough: a nice level only weighs CFS's
// shares, and the suite's other timing tests run at -10 too. Time-critical processes run at a real-time
// priority in a deployment (PX4's modules are SCHED_FIFO), so every thread this test starts, and the gateway
// it forks, runs SCHED_RR 10 where permitted (root here and in CI; the kernel's RT throttling still leaves 5%
// to the rest), else at nice -10. Linux applies the policy per thread and new threads and children inherit
// it, so this must run before any thread is created.
void raise_priority_for_timing() {
  const sched_param rt{10};
  if (::sched_setscheduler(0, SCHED_RR, &rt) == 0) return;
  const int rt_errno = errno;
  errno = 0;
  if (::setpriority(PRIO_PROCESS, 0, -10) != 0) {
    std::cout << "note: could not raise the priority (SCHED_RR: " << std::strerror(rt_errno)
              << "; nice: " << std::strerror(errno) << "); timing may suffer under load\n";
  }
}

// flight-dynamics' ServiceHealth, RUNNING, at 1 Hz as the real service publishes it: one sample alone would
// be erased for good by a liveliness lapse of the writer under load, and the gateway would never engage.
class TwinHealth {
 public:
  explicit TwinHealth(bus::Participant& p) : writer_(p, bus::topics::service_health), thread_([this](std::stop_token s) {
    msg::ServiceHealth h;
    h.instance_id("flight-dynamics/test/" + std::to_string(::getpid()));
    h.service("flight-dynamics");
    h.pid(::getpid());
    h.state(msg::SERVICE_STATE_RUNNING);
    std::mutex m;
    std::condition_variable_any cv;
    while (!s.stop_requested()) {
      h.stamp_ns(wall_ns());
      const bool degraded = degraded_.load();
      h.state(degraded ? msg::SERVICE_STATE_DEGRADED : msg::SERVICE_STATE_RUNNING);
      h.detail(degraded ? "twins behind their grid: kp2-9 (late 12 ms)" : "");
      writer_.write(h);
      std::unique_lock lock(m);
      cv.wait_for(lock, s, 1s, [] { return false; });
    }
  }) {}
  size_t matched_readers() const { return writer_.matched_readers(); }
  // From the next publication on (within 1 s).
  void set_degraded(bool degraded) { degraded_ = degraded; }

 private:
  std::atomic<bool> degraded_{false};
  bus::Writer<msg::ServiceHealth> writer_;
  std::jthread thread_;  // last: stops before the writer goes
};

TEST(D2pGateway, EngagesStreamsClampsAndHoldsWhenTheTwinStops) {
  raise_priority_for_timing();
  const int domain = vdt::testing::test_domain_id();
  vdt::testing::clean_shared_memory(domain);
  const fs::path dir = fs::path(::testing::TempDir()) / ("d2p-gateway-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ScriptedPx4 px4;
  std::ofstream(dir / "d2p.yaml") << "d2p_gateway:\n  vehicles:\n    - vehicle_id: kp2-1\n      aircraft:\n"
                                     "        address: 127.0.0.1\n        port: " << px4.port()
                                  << "\n  auto_engage: true\n  stale_threshold_s: 0.3\n";

  bus::ParticipantOptions o;
  o.name = "test-twin";
  o.domain_id = domain;
  bus::Participant participant(o);
  std::mutex m;
  std::vector<msg::ControlSetpoint> setpoints;
  std::vector<msg::VehicleState> physical, reanchors;
  std::vector<msg::LinkStatus> statuses;
  std::vector<msg::Event> events;
  bus::Reader<msg::ControlSetpoint> sp_reader(participant, bus::topics::control_setpoint, [&](const auto& s, const auto& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) setpoints.push_back(s);
  });
  bus::Reader<msg::VehicleState> phys_reader(participant, bus::topics::physical_state, [&](const auto& s, const auto& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) physical.push_back(s);
  });
  bus::Reader<msg::VehicleState> re_reader(participant, bus::topics::twin_reanchor, [&](const auto& s, const auto& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) reanchors.push_back(s);
  });
  bus::Reader<msg::LinkStatus> ls_reader(participant, bus::topics::link_status, [&](const auto& s, const auto& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) statuses.push_back(s);
  });
  bus::Reader<msg::Event> ev_reader(participant, bus::topics::event, [&](const auto& e, const auto& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) events.push_back(e);
  });
  TwinHealth health(participant);
  TwinPublisher twin(participant);

  vdt::testing::ChildProcess gateway(vdt::testing::program_path("d2p-gateway"), {"--config", (dir / "d2p.yaml").string()});

  // 1. Engagement in PX4's order.
  ASSERT_TRUE(eventually([&] { return px4.armed(); }, 30s))
      << gateway.stderr_text() << "\n" << [&] {
           // Which side of the gateway went quiet: the aircraft link, the bus into it, or the bus out of it.
           std::lock_guard lock(m);
           std::ostringstream why;
           why << "datagrams from the gateway at the aircraft: " << px4.log().size()
               << "; LinkStatus samples from the gateway: " << statuses.size();
           if (!statuses.empty())
             why << " (last: link_up " << statuses.back().link_up() << ", engagement "
                 << msg::reflect::enum_name(statuses.back().engagement()) << ", twin age "
                 << statuses.back().twin_state_age_s() << " s)";
           why << "; twin readers matched: " << twin.matched_readers()
               << "; health readers matched: " << health.matched_readers();
           // The gateway's own account (safety.stop, engage.failed, link.lost, ... name the cause).
           for (const auto& e : events) why << "\n  event " << e.code() << ": " << e.text();
           return why.str();
         }();
  {
    const auto log = px4.log();
    const long mode = index_of_first(log, mav::MavCmd::do_set_mode);
    const long arm = index_of_first(log, mav::MavCmd::component_arm_disarm);
    ASSERT_GE(mode, 0);
    ASSERT_GT(arm, mode) << "arm only after the Offboard switch";
    long streamed = 0;
    for (long i = 0; i < mode; ++i) streamed += mav::decode<mav::SetPositionTargetLocalNed>(log[static_cast<std::size_t>(i)].frame).has_value();
    EXPECT_GE(streamed, 28) << "about 1 s of setpoints at 30 Hz before DO_SET_MODE";
    const auto c = mav::decode<mav::CommandLong>(log[static_cast<std::size_t>(mode)].frame);
    EXPECT_EQ(mav::px4_mode_from_command(*c), mav::px4_mode::offboard);
    EXPECT_EQ(log[static_cast<std::size_t>(mode)].frame.sysid(), 245);
    EXPECT_EQ(log[static_cast<std::size_t>(mode)].frame.compid(), 190);
    const auto hbs = px4.received<mav::Heartbeat>();
    ASSERT_FALSE(hbs.empty());
    EXPECT_EQ(hbs[0].first.type, mav::MavType::gcs);
    EXPECT_EQ(hbs[0].first.autopilot, mav::MavAutopilot::invalid);
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(m);
    return !statuses.empty() && statuses.back().engagement() == msg::ENGAGEMENT_ENGAGED &&
           statuses.back().round_trip_time_s() > 0.0;
  }, 10s)) << gateway.stderr_text();
  {
    std::lock_guard lock(m);
    const auto& s = statuses.back();
    EXPECT_TRUE(s.link_up());
    EXPECT_TRUE(s.aircraft_armed());
    EXPECT_EQ(s.aircraft_custom_mode(), mav::encode_px4_custom_mode(mav::px4_mode::offboard));
    EXPECT_LT(s.round_trip_time_s(), 0.5);
    EXPECT_EQ(std::string(s.endpoint().c_str()), "udp:127.0.0.1:" + std::to_string(px4.port()));
    ASSERT_FALSE(reanchors.empty()) << "the twin is told where the aircraft is";
    EXPECT_DOUBLE_EQ(reanchors[0].position_ned_m().x(), ScriptedPx4::kX);
    ASSERT_FALSE(physical.empty());
    const auto& p = physical.back();
    EXPECT_EQ(p.source(), msg::STATE_SOURCE_PHYSICAL);
    EXPECT_DOUBLE_EQ(p.position_ned_m().y(), ScriptedPx4::kY);
    EXPECT_DOUBLE_EQ(p.position_ned_m().z(), ScriptedPx4::kZ);
    EXPECT_NEAR(p.body_rates_radps().z(), 0.25, 1e-6);
    EXPECT_TRUE(p.armed());
    EXPECT_EQ(p.flight_mode(), msg::FLIGHT_MODE_OFFBOARD);
    EXPECT_EQ(p.landed_state(), msg::LANDED_STATE_ON_GROUND);
  }

  // 2. The twin flies 10 m/s north: the aircraft gets 3 m/s; the rate over 10 s at the aircraft. Meanwhile
  // flight-dynamics turns DEGRADED for another vehicle's twin (kp2-9 behind its grid): this vehicle's own twin
  // is fresh, so its stream goes on (a late twin is held by its own state age, not the fleet by it).
  twin.set_velocity(10.0);
  health.set_degraded(true);
  std::this_thread::sleep_for(1300ms);
  const std::int64_t t_begin = wall_ns();
  std::this_thread::sleep_for(10s);
  const std::int64_t t_end = wall_ns();
  {
    std::size_t in_window = 0;
    for (const auto& [sp, at] : px4.received<mav::SetPositionTargetLocalNed>()) {
      if (at < t_begin || at >= t_end) continue;
      ++in_window;
      EXPECT_EQ(sp.vx, 3.0F) << "10 m/s clamped to the 3 m/s limit";
      EXPECT_EQ(sp.type_mask, 0x09C0);
      EXPECT_EQ(sp.coordinate_frame, mav::MavFrame::local_ned);
      EXPECT_LE(std::hypot(sp.x - ScriptedPx4::kX, sp.y - ScriptedPx4::kY), 3.0F + 1e-5F) << "lead bounded";
    }
    const double rate = static_cast<double>(in_window) / (static_cast<double>(t_end - t_begin) * 1e-9);
    EXPECT_NEAR(rate, 30.0, 1.0) << in_window << " setpoints in 10 s";
    std::cout << "stream rate at the aircraft: " << rate << " Hz (" << in_window << " setpoints)\n";
    std::lock_guard lock(m);
    std::size_t clamped = 0;
    for (const auto& c : setpoints) clamped += c.clamped();
    EXPECT_GT(clamped, 250u) << "the ControlSetpoint records say so too";
  }
  EXPECT_NE(gateway.stderr_text().find("flight-dynamics DEGRADED"), std::string::npos) << "the gateway saw it";

  // 3. The twin stops mid-flight: Hold within the threshold plus a margin, nothing stale sent.
  twin.stop_publishing();
  std::this_thread::sleep_for(20ms);  // the publisher's loop has seen the flag
  const std::int64_t last = twin.last_stamp();
  ASSERT_TRUE(eventually([&] { return px4.custom_mode() == mav::encode_px4_custom_mode(mav::px4_mode::auto_loiter); }, 5s));
  {
    std::int64_t hold_at = 0;
    for (const auto& [c, at] : px4.received<mav::CommandLong>()) {
      if (mav::px4_mode_from_command(c) == mav::px4_mode::auto_loiter) {
        hold_at = at;
        break;
      }
    }
    ASSERT_GT(hold_at, 0);
    const double delay_ms = static_cast<double>(hold_at - last) * 1e-6;
    EXPECT_LE(delay_ms, 300.0 + 150.0) << "Hold commanded " << delay_ms << " ms after the last twin state";
    EXPECT_GE(delay_ms, 300.0 - 34.0) << "not before the state went stale";
    std::cout << "Hold commanded " << delay_ms << " ms after the last twin state\n";
    for (const auto& [sp, at] : px4.received<mav::SetPositionTargetLocalNed>()) {
      EXPECT_LE(at, last + std::chrono::nanoseconds(300ms + 20ms).count()) << "a setpoint left after the state went stale";
    }
  }
  std::this_thread::sleep_for(600ms);
  {
    std::lock_guard lock(m);
    for (const auto& c : setpoints) {
      EXPECT_LE(c.stamp_ns() - c.twin_stamp_ns(), std::chrono::nanoseconds(300ms).count()) << c.sequence_number();
    }
    bool stop_event = false;
    for (const auto& e : events) stop_event = stop_event || std::string(e.code().c_str()) == "safety.stop";
    EXPECT_TRUE(stop_event);
    ASSERT_FALSE(statuses.empty());
    EXPECT_EQ(statuses.back().engagement(), msg::ENGAGEMENT_HOLDING);
    EXPECT_GT(statuses.back().setpoints_withheld(), 0u);
  }

  gateway.signal(SIGTERM);
  EXPECT_EQ(gateway.wait(10s).value_or(-1), 0) << gateway.stderr_text();
  if (HasFailure()) {  // the gateway's own account of the run: a safety.stop names what it saw
    std::lock_guard lock(m);
    for (const auto& e : events) std::cout << "event " << e.code() << ": " << e.text() << "\n";
  }
  fs::remove_all(dir);
  vdt::testing::clean_shared_memory(domain);
}

TEST(D2pGateway, RejectsABadConfig) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("d2p-gateway-bad-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "d2p_gateway:\n  type_mask: acceleration\n";
  const auto r = vdt::testing::run_program(vdt::testing::program_path("d2p-gateway"),
                                           {"--config", (dir / "bad.yaml").string(), "--check-config"});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("type_mask"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:2"), std::string::npos) << r.err;

  // The lead: an unknown mode, and a lead beyond its own bound, each named with its line.
  std::ofstream(dir / "lead.yaml") << "d2p_gateway:\n  lead:\n    mode: sideways\n";
  const auto mode = vdt::testing::run_program(vdt::testing::program_path("d2p-gateway"),
                                              {"--config", (dir / "lead.yaml").string(), "--check-config"});
  EXPECT_EQ(mode.exit_code, 78);
  EXPECT_NE(mode.err.find("lead.mode"), std::string::npos) << mode.err;
  EXPECT_NE(mode.err.find("lead.yaml:3"), std::string::npos) << mode.err;
  std::ofstream(dir / "lead.yaml") << "d2p_gateway:\n  lead:\n    max_lead_s: 0.2\n    lead_s: 0.5\n";
  const auto bound = vdt::testing::run_program(vdt::testing::program_path("d2p-gateway"),
                                               {"--config", (dir / "lead.yaml").string(), "--check-config"});
  EXPECT_EQ(bound.exit_code, 78);
  EXPECT_NE(bound.err.find("lead.lead_s"), std::string::npos) << bound.err;
  EXPECT_NE(bound.err.find("lead.yaml:4"), std::string::npos) << bound.err;
  // The shipped configuration loads (its lead is adaptive).
  const auto shipped = vdt::testing::run_program(vdt::testing::program_path("d2p-gateway"),
                                                 {"--config", VDT_SOURCE_DIR "/config/d2p-gateway.yaml", "--check-config"});
  EXPECT_EQ(shipped.exit_code, 0) << shipped.err;
  fs::remove_all(dir);
}
