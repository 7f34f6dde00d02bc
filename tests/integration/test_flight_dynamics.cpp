// flight-dynamics as a real process on a real bus: it publishes the twin at its state rate, flies a takeoff,
// rejects malformed and out-of-envelope commands on the Event topic without applying them, jumps onto a
// re-anchor state from the D2P gateway, and flies several vehicles each from its own commands.
#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using vdt::testing::eventually;

namespace {

constexpr const char* kOneVehicle = "    - id: kp2-t\n      start_ned_m: [0, 0, 0]\n";

fs::path write_config(const std::string& extra = "", const std::string& vehicles = kOneVehicle) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("fd-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "fd.yaml")
      << "flight_dynamics:\n  aerodb_file: " << (fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json").string()
      << "\n  gains: " << (fs::path(VDT_SOURCE_DIR) / "config" / "control" / "kp2_gains.yaml").string()
      << "\n"
      << extra << "  vehicles:\n"
      << vehicles;
  return dir / "fd.yaml";
}

class FlightDynamics : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = vdt::testing::test_domain_id();
    vdt::testing::clean_shared_memory(domain_);
    bus::ParticipantOptions o;
    o.name = "test-operator";
    o.domain_id = domain_;
    participant_ = std::make_unique<bus::Participant>(o);
    states_ = std::make_unique<bus::Reader<msg::VehicleState>>(*participant_, bus::topics::twin_state,
                                                               [this](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                                                 if (!m.valid_data) return;
                                                                 std::lock_guard lock(mutex_);
                                                                 last_ = s;
                                                                 by_vehicle_[s.vehicle_id().c_str()] = s;
                                                                 ++count_;
                                                               });
    events_ = std::make_unique<bus::Reader<msg::Event>>(*participant_, bus::topics::event,
                                                        [this](const msg::Event& e, const bus::SampleMeta& m) {
                                                          if (!m.valid_data) return;
                                                          std::lock_guard lock(mutex_);
                                                          events_seen_.push_back(e);
                                                        });
    commands_ = std::make_unique<bus::Writer<msg::OperatorCommand>>(*participant_, bus::topics::operator_command);
  }
  void TearDown() override {
    commands_.reset();
    events_.reset();
    states_.reset();
    participant_.reset();
    vdt::testing::clean_shared_memory(domain_);
  }

  msg::OperatorCommand command(msg::CommandKind kind) {
    msg::OperatorCommand c;
    c.vehicle_id("kp2-t");
    c.operator_id("test");
    c.sequence_number(++sequence_);
    c.stamp_ns(sequence_);
    c.kind(kind);
    return c;
  }
  std::optional<msg::Event> event_for(uint32_t sequence, const std::string& code) {
    std::lock_guard lock(mutex_);
    for (const auto& e : events_seen_)
      if (e.related_sequence() == sequence && code == e.code().c_str()) return e;
    return std::nullopt;
  }
  msg::VehicleState last() {
    std::lock_guard lock(mutex_);
    return last_;
  }
  std::optional<msg::VehicleState> last_of(const std::string& vehicle) {
    std::lock_guard lock(mutex_);
    auto it = by_vehicle_.find(vehicle);
    return it == by_vehicle_.end() ? std::nullopt : std::optional(it->second);
  }

  int domain_ = 0;
  uint32_t sequence_ = 0;
  std::mutex mutex_;
  msg::VehicleState last_;
  std::map<std::string, msg::VehicleState> by_vehicle_;
  uint64_t count_ = 0;
  std::vector<msg::Event> events_seen_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::VehicleState>> states_;
  std::unique_ptr<bus::Reader<msg::Event>> events_;
  std::unique_ptr<bus::Writer<msg::OperatorCommand>> commands_;
};

}  // namespace

TEST_F(FlightDynamics, FliesATakeoffAndRejectsBadCommandsWithoutApplyingThem) {
  vdt::testing::ChildProcess fd(vdt::testing::program_path("flight-dynamics"), {"--config", write_config().string()});
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(mutex_); return count_ > 0; }, 20s)) << fd.stderr_text();
  EXPECT_EQ(std::string(last().aerodb_version().c_str()), "kp2@1.0.0");
  EXPECT_EQ(last().source(), msg::STATE_SOURCE_TWIN);
  ASSERT_TRUE(commands_->wait_for_readers(1, 10s));

  // At rest the twin reports ~100 Hz (the state clock, whatever the control rate).
  { std::lock_guard lock(mutex_); count_ = 0; }
  std::this_thread::sleep_for(2s);
  { std::lock_guard lock(mutex_); EXPECT_NEAR(static_cast<double>(count_) / 2.0, 100.0, 10.0); }

  auto nan_velocity = command(msg::COMMAND_KIND_VELOCITY);
  nan_velocity.velocity_ned_mps().x(std::numeric_limits<double>::quiet_NaN());
  commands_->write(nan_velocity);
  auto too_fast = command(msg::COMMAND_KIND_VELOCITY);
  too_fast.velocity_ned_mps().x(80.0);
  commands_->write(too_fast);
  auto too_high = command(msg::COMMAND_KIND_TAKEOFF);
  too_high.takeoff_altitude_m(5000.0);
  commands_->write(too_high);
  ASSERT_TRUE(eventually([&] { return event_for(too_high.sequence_number(), "command.rejected").has_value(); }, 10s));
  EXPECT_NE(std::string(event_for(nan_velocity.sequence_number(), "command.rejected")->text().c_str()).find("not finite"),
            std::string::npos);
  EXPECT_NE(std::string(event_for(too_fast.sequence_number(), "command.rejected")->text().c_str()).find("80"),
            std::string::npos);
  EXPECT_FALSE(last().armed()) << "a rejected command must not be applied";
  EXPECT_NEAR(last().position_ned_m().z(), 0.0, 0.3);

  auto takeoff = command(msg::COMMAND_KIND_TAKEOFF);
  takeoff.takeoff_altitude_m(10.0);
  commands_->write(takeoff);
  ASSERT_TRUE(eventually([&] { return event_for(takeoff.sequence_number(), "command.accepted").has_value(); }, 10s));
  EXPECT_TRUE(eventually([&] { return -last().position_ned_m().z() > 9.5; }, 25s))
      << "altitude " << -last().position_ned_m().z();
  EXPECT_TRUE(last().armed());

  // The D2P gateway moves the twin onto the aircraft.
  bus::Writer<msg::VehicleState> reanchor(*participant_, bus::topics::twin_reanchor);
  ASSERT_TRUE(reanchor.wait_for_readers(1, 10s));
  msg::VehicleState aircraft = last();
  aircraft.position_ned_m().x(5.0);
  aircraft.position_ned_m().y(-3.0);
  aircraft.position_ned_m().z(-12.0);
  reanchor.write(aircraft);
  EXPECT_TRUE(eventually([&] {
    const auto p = last().position_ned_m();
    return std::hypot(p.x() - 5.0, p.y() + 3.0) < 0.5 && std::abs(p.z() + 12.0) < 0.5;
  }, 10s));

  fd.signal(SIGTERM);
  EXPECT_EQ(fd.wait(10s).value_or(-1), 0) << fd.stderr_text();
}

// The twin in lockstep (as fast as it can) through take-off, front transition and back transition, from
// operator commands on the bus: every VTOL phase is announced as an Event, the back transition with why it
// ended.
TEST_F(FlightDynamics, TransitionsToFixedWingAndBackAnnouncingEachPhase) {
  vdt::testing::ChildProcess fd(vdt::testing::program_path("flight-dynamics"),
                                {"--config", write_config("  mode: lockstep\n").string()});
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(mutex_); return count_ > 0; }, 20s)) << fd.stderr_text();
  ASSERT_TRUE(commands_->wait_for_readers(1, 10s));
  auto takeoff = command(msg::COMMAND_KIND_TAKEOFF);
  takeoff.takeoff_altitude_m(40.0);
  commands_->write(takeoff);
  ASSERT_TRUE(eventually([&] { return -last().position_ned_m().z() > 39.5 && last().flight_mode() == msg::FLIGHT_MODE_HOLD; }, 60s))
      << "altitude " << -last().position_ned_m().z() << "\n" << fd.stderr_text();
  auto has_event = [&](const std::string& code) -> std::optional<msg::Event> {
    std::lock_guard lock(mutex_);
    for (const auto& e : events_seen_)
      if (code == e.code().c_str()) return e;
    return std::nullopt;
  };
  auto to_fw = command(msg::COMMAND_KIND_TRANSITION_FW);
  commands_->write(to_fw);
  ASSERT_TRUE(eventually([&] { return has_event("vtol.fw").has_value(); }, 60s)) << fd.stderr_text();
  EXPECT_TRUE(has_event("vtol.transition_to_fw").has_value());
  // The event and the states travel on two topics: the state that shows the new phase may follow the event.
  EXPECT_TRUE(eventually([&] { return last().vtol_phase() == msg::VTOL_PHASE_FIXED_WING; }, 2s)) << last().vtol_phase();
  auto to_mc = command(msg::COMMAND_KIND_TRANSITION_MC);
  commands_->write(to_mc);
  ASSERT_TRUE(eventually([&] { return has_event("vtol.mc").has_value(); }, 60s)) << fd.stderr_text();
  EXPECT_TRUE(has_event("vtol.transition_to_mc").has_value());
  const std::string text = has_event("vtol.mc")->text().c_str();
  EXPECT_NE(text.find("back transition ended on speed reached"), std::string::npos) << text;
  EXPECT_GT(-last().position_ned_m().z(), 38.0) << "no altitude lost through both transitions";
  fd.signal(SIGTERM);
  EXPECT_EQ(fd.wait(10s).value_or(-1), 0) << fd.stderr_text();
}

// Several twins in one process, each an instance of the keyed topic: a command flies only the vehicle it
// names, and one for a vehicle this process does not fly is rejected, naming it.
TEST_F(FlightDynamics, FliesEachOfSeveralVehiclesOnlyFromItsOwnCommands) {
  vdt::testing::ChildProcess fd(
      vdt::testing::program_path("flight-dynamics"),
      {"--config",
       write_config("", std::string(kOneVehicle) + "    - id: kp2-u\n      start_ned_m: [20, 0, 0]\n")
           .string()});
  ASSERT_TRUE(eventually([&] { return last_of("kp2-t") && last_of("kp2-u"); }, 20s)) << fd.stderr_text();
  EXPECT_NEAR(last_of("kp2-u")->position_ned_m().x(), 20.0, 0.1);
  ASSERT_TRUE(commands_->wait_for_readers(1, 10s));
  auto stranger = command(msg::COMMAND_KIND_TAKEOFF);
  stranger.vehicle_id("kp2-x");
  stranger.takeoff_altitude_m(5.0);
  commands_->write(stranger);
  auto takeoff = command(msg::COMMAND_KIND_TAKEOFF);
  takeoff.vehicle_id("kp2-u");
  takeoff.takeoff_altitude_m(5.0);
  commands_->write(takeoff);
  ASSERT_TRUE(
      eventually([&] { return event_for(stranger.sequence_number(), "command.rejected").has_value(); }, 10s));
  EXPECT_NE(
      std::string(event_for(stranger.sequence_number(), "command.rejected")->text().c_str()).find("kp2-x"),
      std::string::npos);
  EXPECT_TRUE(eventually([&] { return -last_of("kp2-u")->position_ned_m().z() > 4.5; }, 25s))
      << "altitude " << -last_of("kp2-u")->position_ned_m().z();
  EXPECT_NEAR(last_of("kp2-u")->position_ned_m().x(), 20.0, 0.5) << "it climbs where it stood";
  const auto other = *last_of("kp2-t");
  EXPECT_FALSE(other.armed()) << "the other twin was not commanded";
  EXPECT_NEAR(other.position_ned_m().z(), 0.0, 0.3);
  fd.signal(SIGTERM);
  EXPECT_EQ(fd.wait(10s).value_or(-1), 0) << fd.stderr_text();
}

// A test team kills processes on purpose and starts them again. A subscriber killed with SIGKILL while the twin
// streams at 100 Hz, started again, must hear the twin again, every time. (Over Fast DDS 2.9's shared-memory
// transport it did not: after a few such kills new subscribers stayed deaf for good, which is why the default
// profile is UDP on loopback only; docs/ARCHITECTURE.md.)
TEST_F(FlightDynamics, ASubscriberKilledAndStartedAgainHearsTheTwinEveryTime) {
  vdt::testing::ChildProcess fd(vdt::testing::program_path("flight-dynamics"), {"--config", write_config().string()});
  ASSERT_TRUE(eventually([&] { return last_of("kp2-t").has_value(); }, 20s)) << fd.stderr_text();
  for (int i = 1; i <= 10; ++i) {
    vdt::testing::ChildProcess echo(vdt::testing::program_path("vdt"), {"echo", "vdt/twin/vehicle_state"});
    // Discovery plus the first sample take well under a second here; 3 s is a stall, not a slow start.
    ASSERT_TRUE(echo.wait_for_output("kp2-t", 3s))
        << "subscriber " << i << " heard nothing in 3 s\n" << echo.stderr_text();
    std::this_thread::sleep_for(1s);  // killed in the middle of the stream, not after its first sample
    echo.signal(SIGKILL);
    ASSERT_TRUE(echo.wait(5s).has_value());
  }
  fd.signal(SIGTERM);
  EXPECT_EQ(fd.wait(10s).value_or(-1), 0) << fd.stderr_text();
}

// The AeroDB over the bus: the twin waits until aerodb-service offers it, flies on the active one, swaps on an
// operator's selection on the ground, refuses it in flight unless forced.
TEST_F(FlightDynamics, FliesOnTheAeroDbFromAerodbServiceAndSwapsByTheRules) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("fd-bus-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path generated = fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json";
  const auto handbook = vdt::aero::read_aerodb(generated);
  std::vector<vdt::aero::Table> tables(handbook.tables().begin(), handbook.tables().end());
  vdt::aero::write_aerodb(vdt::aero::AeroDb({"kp2-alt", "2.0", "test copy"}, handbook.reference(), std::move(tables)),
                          dir / "alt.json");
  fs::copy_file(generated, dir / "kp2.json", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "aerodb.yaml") << "aerodb:\n  databases:\n    - {path: kp2.json, active: true}\n    - {path: alt.json}\n";
  std::ofstream(dir / "fd.yaml") << "flight_dynamics:\n  gains: "
                                 << (fs::path(VDT_SOURCE_DIR) / "config" / "control" / "kp2_gains.yaml").string()
                                 << "\n  vehicles:\n" << kOneVehicle;

  vdt::testing::ChildProcess fd(vdt::testing::program_path("flight-dynamics"), {"--config", (dir / "fd.yaml").string()});
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ([&] { std::lock_guard lock(mutex_); return count_; }(), 0u) << "no twin state before a database is offered";
  vdt::testing::ChildProcess aerodb(vdt::testing::program_path("aerodb-service"), {"--config", (dir / "aerodb.yaml").string()});
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(mutex_); return count_ > 10; }, 20s)) << fd.stderr_text();
  EXPECT_EQ(std::string(last().aerodb_version().c_str()), "kp2@" + handbook.info().version);

  bus::Writer<msg::AeroDbSelection> select(*participant_, bus::topics::aerodb_selection);
  ASSERT_TRUE(select.wait_for_readers(1, 10s));
  auto selection = [&](const std::string& db, bool force) {
    msg::AeroDbSelection s;
    s.vehicle_id("kp2-t");
    s.operator_id("test");
    s.sequence_number(++sequence_);
    s.db_id(db);
    s.force(force);
    select.write(s);
    return sequence_;
  };
  const auto on_ground = selection("kp2-alt", false);
  ASSERT_TRUE(eventually([&] { return event_for(on_ground, "aerodb.swapped").has_value(); }, 10s)) << fd.stderr_text();
  EXPECT_NE(std::string(event_for(on_ground, "aerodb.swapped")->text().c_str()).find("on the ground"), std::string::npos);
  EXPECT_TRUE(eventually([&] { return std::string(last().aerodb_version().c_str()) == "kp2-alt@2.0"; }, 5s));
  const auto unknown = selection("kp2-nope", false);
  EXPECT_TRUE(eventually([&] { return event_for(unknown, "aerodb.selection_rejected").has_value(); }, 10s));

  ASSERT_TRUE(commands_->wait_for_readers(1, 10s));
  auto takeoff = command(msg::COMMAND_KIND_TAKEOFF);
  takeoff.takeoff_altitude_m(10);
  commands_->write(takeoff);
  ASSERT_TRUE(eventually([&] { return -last().position_ned_m().z() > 3.0; }, 30s));
  const auto in_flight = selection("kp2", false);
  ASSERT_TRUE(eventually([&] { return event_for(in_flight, "aerodb.selection_rejected").has_value(); }, 10s));
  EXPECT_NE(std::string(event_for(in_flight, "aerodb.selection_rejected")->text().c_str()).find("refused in flight"),
            std::string::npos);
  EXPECT_EQ(std::string(last().aerodb_version().c_str()), "kp2-alt@2.0");
  const auto forced = selection("kp2", true);
  ASSERT_TRUE(eventually([&] { return event_for(forced, "aerodb.swapped").has_value(); }, 10s));
  EXPECT_TRUE(eventually([&] { return std::string(last().aerodb_version().c_str()) == "kp2@" + handbook.info().version; }, 5s));

  // The operator's tool: `vdt aerodb list` shows both offers and the twin's database; `vdt aerodb select` in
  // flight without --force comes back refused, with the reason and exit code 1, and with --force swaps.
  const auto vdt = vdt::testing::program_path("vdt");
  const auto listed = vdt::testing::run_program(vdt, {"aerodb", "list", "--json"}, 30s);
  EXPECT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_NE(listed.out.find("\"kp2-alt\""), std::string::npos) << listed.out.substr(0, 500);
  EXPECT_NE(listed.out.find("\"kp2-t\":\"kp2@"), std::string::npos) << listed.out.substr(0, 500);
  const auto refused = vdt::testing::run_program(vdt, {"aerodb", "select", "kp2-alt", "-v", "kp2-t"}, 30s);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.out.find("refused in flight"), std::string::npos) << refused.out;
  const auto forced_cli = vdt::testing::run_program(vdt, {"aerodb", "select", "kp2-alt", "-v", "kp2-t", "--force"}, 30s);
  EXPECT_EQ(forced_cli.exit_code, 0) << forced_cli.out << forced_cli.err;
  EXPECT_NE(forced_cli.out.find("swapped  kp2-t"), std::string::npos) << forced_cli.out;
  EXPECT_TRUE(eventually([&] { return std::string(last().aerodb_version().c_str()) == "kp2-alt@2.0"; }, 5s));

  fd.signal(SIGTERM);
  aerodb.signal(SIGTERM);
  EXPECT_EQ(fd.wait(10s).value_or(-1), 0) << fd.stderr_text();
  EXPECT_EQ(aerodb.wait(10s).value_or(-1), 0) << aerodb.stderr_text();
  fs::remove_all(dir);
}

TEST(FlightDynamicsConfig, BadConfigurationIsRejected) {
  const fs::path cfg = fs::path(::testing::TempDir()) / "fd-bad.yaml";
  std::ofstream(cfg) << "flight_dynamics:\n  aerodb_file: x.json\n  state_rate_hz: 5000\n  vehicles: []\n";
  auto r = vdt::testing::run_program(vdt::testing::program_path("flight-dynamics"), {"--config", cfg.string()});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("flight_dynamics.state_rate_hz"), std::string::npos) << r.err;
  std::ofstream(cfg) << "flight_dynamics:\n  aerodb_file: x.json\n  vehicles: []\n";
  r = vdt::testing::run_program(vdt::testing::program_path("flight-dynamics"), {"--config", cfg.string()});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("at least one vehicle"), std::string::npos) << r.err;
}
