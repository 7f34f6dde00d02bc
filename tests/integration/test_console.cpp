// console as a real process on the test's DDS domain, driven over its real WebSocket by a test-side client (the
// browser itself is tests/browser). The test plays the twin (VehicleState heading east) and reads the bus:
// malformed, oversized, binary, unknown and out-of-range messages are refused with a reason and publish
// nothing; a held dead-man gives VELOCITY commands at the command rate, turned by the twin's heading, and its
// release exactly one HOLD; a page that goes quiet or a connection that closes while holding gives a HOLD;
// a flood is cut by the rate limit; engagement needs a confirmation with the token, from the same connection;
// a foreign Origin cannot open the socket; files outside the web root are not served; a stale twin is reported
// stale; a non-loopback bind without allow_remote stops the start naming the key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <csignal>
#include <fstream>
#include <mutex>
#include <thread>

#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"
#include "web_client.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
using namespace std::chrono_literals;
using vdt::testing::eventually;
using Steady = std::chrono::steady_clock;
using nlohmann::json;

namespace {

std::int64_t wall_ns() { return vdt::testing::wall_clock_ns(); }

struct Recorded {
  msg::OperatorCommand command;
  Steady::time_point at;
};

class ConsoleTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    bus::ParticipantOptions o;
    o.name = "test-console";
    o.domain_id = vdt::testing::test_domain_id();
    participant = std::make_unique<bus::Participant>(o);
    commands = std::make_unique<bus::Reader<msg::OperatorCommand>>(
        *participant, bus::topics::operator_command, [](const msg::OperatorCommand& c, const bus::SampleMeta& m) {
          if (!m.valid_data) return;
          std::lock_guard lock(mutex);
          recorded.push_back({c, Steady::now()});
        });
    engagements = std::make_unique<bus::Reader<msg::EngagementCommand>>(
        *participant, bus::topics::engagement_command, [](const msg::EngagementCommand& c, const bus::SampleMeta& m) {
          if (!m.valid_data) return;
          std::lock_guard lock(mutex);
          engaged.push_back(c);
        });
    twin_writer = std::make_unique<bus::Writer<msg::VehicleState>>(*participant, bus::topics::twin_state);
    twin_thread = std::jthread([](std::stop_token st) {
      std::uint32_t seq = 0;
      while (!st.stop_requested()) {
        if (publish_twin.load()) {
          msg::VehicleState s;
          s.vehicle_id("kp2-1");
          s.sequence_number(++seq);
          s.stamp_ns(wall_ns());
          msg::Quaternion q;  // heading east: 90 degrees about down
          q.w(std::cos(0.7853981633974483));
          q.z(std::sin(0.7853981633974483));
          s.attitude(q);
          msg::Vector3 p;
          p.z(-10.0);
          s.position_ned_m(p);
          twin_writer->write(s);
        }
        std::this_thread::sleep_for(20ms);
      }
    });
    console = std::make_unique<vdt::testing::ChildProcess>(vdt::testing::program_path("console"),
                                                           std::vector<std::string>{"--port", "0", "--log-level", "info"});
    ASSERT_TRUE(console->wait_for_output("console: http://127.0.0.1:", 20s)) << console->stderr_text();
    port = *vdt::testing::printed_port(console->stdout_text(), "console");
    ASSERT_TRUE(commands->wait_for_writers(1, 10s));
    ASSERT_TRUE(engagements->wait_for_writers(1, 10s));
  }
  static void TearDownTestSuite() {
    console->signal(SIGTERM);
    EXPECT_EQ(console->wait(10s), 0) << console->stderr_text();
    console.reset();
    twin_thread.request_stop();
    twin_thread.join();
    twin_writer.reset();
    engagements.reset();
    commands.reset();
    participant.reset();
  }

  static std::vector<Recorded> since(Steady::time_point t) {
    std::lock_guard lock(mutex);
    std::vector<Recorded> r;
    for (const auto& x : recorded)
      if (x.at >= t) r.push_back(x);
    return r;
  }

  static std::string input(int seq, bool deadman, double forward = 0, double right = 0, double up = 0, double yaw = 0) {
    return json({{"type", "input"}, {"seq", seq}, {"deadman", deadman}, {"forward", forward}, {"right", right},
                 {"up", up}, {"yaw", yaw}}).dump();
  }

  static inline std::unique_ptr<bus::Participant> participant;
  static inline std::unique_ptr<bus::Reader<msg::OperatorCommand>> commands;
  static inline std::unique_ptr<bus::Reader<msg::EngagementCommand>> engagements;
  static inline std::unique_ptr<bus::Writer<msg::VehicleState>> twin_writer;
  static inline std::jthread twin_thread;
  static inline std::atomic<bool> publish_twin{true};
  static inline std::unique_ptr<vdt::testing::ChildProcess> console;
  static inline std::uint16_t port = 0;
  static inline std::mutex mutex;
  static inline std::vector<Recorded> recorded;
  static inline std::vector<msg::EngagementCommand> engaged;
};

TEST_F(ConsoleTest, MalformedMessagesAreRefusedWithAReasonAndPublishNothing) {
  vdt::testing::WsClient ws(port, "/ws");
  ASSERT_TRUE(ws.receive_type("hello", 5s));
  const auto t0 = Steady::now();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json at all", "not JSON"},
      {"[1,2,3]", "not a JSON object"},
      {R"({"kind":"input"})", "missing string field 'type'"},
      {R"({"type":"fly_to_the_moon"})", "unknown message type"},
      {input(1, true, 2.0), "'forward'"},
      {R"({"type":"input","seq":1,"deadman":"yes","forward":0,"right":0,"up":0,"yaw":0})", "'deadman'"},
      {R"({"type":"input","seq":1,"deadman":true,"forward":0,"right":0,"up":0})", "missing field 'yaw'"},
      {R"({"type":"input","seq":1,"deadman":true,"forward":0,"right":0,"up":0,"yaw":0,"throttle":1})", "unknown field 'throttle'"},
      {R"({"type":"action","action":"self_destruct"})", "unknown action"},
      {R"({"type":"action","action":"takeoff","altitude_m":5000})", "'altitude_m'"},
      {R"({"type":"action","action":"land","altitude_m":10})", "takeoff only"},
      {R"({"type":"engage_request","action":"launch"})", "unknown engagement action"},
      {R"({"type":"engage_confirm","token":"0123"})", "no engagement request"},
      {json({{"type", "ping"}, {"t", 1}, {"pad", std::string(5000, 'x')}}).dump(), "bytes; at most 4096"},
  };
  for (const auto& [text, reason] : cases) {
    ws.send(text);
    const auto r = ws.receive_type("refused", 5s);
    ASSERT_TRUE(r) << text.substr(0, 80);
    EXPECT_NE(json::parse(*r)["reason"].get<std::string>().find(reason), std::string::npos) << *r;
  }
  ws.send_binary("\x01\x02\x03");
  const auto r = ws.receive_type("refused", 5s);
  ASSERT_TRUE(r);
  EXPECT_NE(r->find("binary"), std::string::npos);
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(since(t0).empty()) << "a refused message published " << since(t0).size() << " commands";
}

TEST_F(ConsoleTest, DeadmanHeldStreamsVelocityAtTheRateAndReleaseHolds) {
  vdt::testing::WsClient ws(port, "/ws");
  ASSERT_TRUE(ws.receive_type("hello", 5s));
  ASSERT_TRUE(ws.receive_type("state", 5s));  // the console has heard the twin (heading east)
  std::this_thread::sleep_for(200ms);
  const auto t0 = Steady::now();
  int seq = 0;
  while (Steady::now() - t0 < 1500ms) {
    ws.send(input(++seq, true, 1.0));  // full forward
    std::this_thread::sleep_for(50ms);
  }
  const auto t_release = Steady::now();
  ws.send(input(++seq, false));
  std::this_thread::sleep_for(800ms);
  const auto all = since(t0);
  int velocity = 0, holds = 0, velocity_after_hold = 0;
  bool hold_seen = false;
  for (const auto& r : all) {
    if (r.command.kind() == msg::COMMAND_KIND_VELOCITY) {
      ++velocity;
      if (hold_seen) ++velocity_after_hold;
      // Forward on a twin heading east is east at the configured 3 m/s.
      EXPECT_NEAR(r.command.velocity_ned_mps().y(), 3.0, 1e-6);
      EXPECT_NEAR(r.command.velocity_ned_mps().x(), 0.0, 1e-6);
      EXPECT_EQ(std::string(r.command.operator_id().c_str()), "console");
    } else if (r.command.kind() == msg::COMMAND_KIND_HOLD) {
      ++holds;
      hold_seen = true;
      EXPECT_GE(r.at, t_release);
    }
  }
  // 20 Hz for 1.5 s is 30 (plus the immediate first one); generous for a loaded 2-core machine.
  EXPECT_GE(velocity, 22);
  EXPECT_LE(velocity, 36);
  EXPECT_EQ(holds, 1);
  EXPECT_EQ(velocity_after_hold, 0);
  // Sequence numbers increase.
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_GT(all[i].command.sequence_number(), all[i - 1].command.sequence_number());
}

TEST_F(ConsoleTest, QuietPageOrClosedConnectionGivesAHold) {
  {
    vdt::testing::WsClient ws(port, "/ws");
    ASSERT_TRUE(ws.receive_type("hello", 5s));
    const auto t0 = Steady::now();
    ws.send(input(1, true, 0.0, 1.0));
    // No more input: the console's 0.3 s input timeout ends the stream.
    ASSERT_TRUE(eventually([&] {
      for (const auto& r : since(t0))
        if (r.command.kind() == msg::COMMAND_KIND_HOLD) return true;
      return false;
    }, 3s));
    std::this_thread::sleep_for(300ms);
    const auto after = since(Steady::now());
    EXPECT_TRUE(after.empty());
  }
  vdt::testing::WsClient ws(port, "/ws");
  ASSERT_TRUE(ws.receive_type("hello", 5s));
  ws.send(input(1, true, 0.5));
  std::this_thread::sleep_for(100ms);
  const auto t1 = Steady::now();
  ws.close();
  ASSERT_TRUE(eventually([&] {
    for (const auto& r : since(t1))
      if (r.command.kind() == msg::COMMAND_KIND_HOLD) return true;
    return false;
  }, 3s));
}

TEST_F(ConsoleTest, OnlyOneConnectionHoldsTheStick) {
  vdt::testing::WsClient a(port, "/ws"), b(port, "/ws");
  ASSERT_TRUE(a.receive_type("hello", 5s));
  ASSERT_TRUE(b.receive_type("hello", 5s));
  a.send(input(1, true, 1.0));
  std::this_thread::sleep_for(50ms);
  b.send(input(1, true, -1.0));
  const auto r = b.receive_type("refused", 5s);
  ASSERT_TRUE(r);
  EXPECT_NE(r->find("another console holds the stick"), std::string::npos);
  a.send(input(2, false));
  std::this_thread::sleep_for(200ms);
}

TEST_F(ConsoleTest, ActionsPublishTheirCommands) {
  vdt::testing::WsClient ws(port, "/ws");
  ASSERT_TRUE(ws.receive_type("hello", 5s));
  const auto t0 = Steady::now();
  for (const char* a : {"takeoff", "transition_fw", "transition_mc", "land", "hold"}) {
    ws.send(json({{"type", "action"}, {"action", a}}).dump());
    const auto ack = ws.receive_type("ack", 5s);
    ASSERT_TRUE(ack) << a;
    EXPECT_EQ(json::parse(*ack)["what"], a);
  }
  ASSERT_TRUE(eventually([&] { return since(t0).size() >= 5; }, 3s));
  const auto got = since(t0);
  EXPECT_EQ(got[0].command.kind(), msg::COMMAND_KIND_TAKEOFF);
  EXPECT_DOUBLE_EQ(got[0].command.takeoff_altitude_m(), 10.0);
  EXPECT_EQ(got[1].command.kind(), msg::COMMAND_KIND_TRANSITION_FW);
  EXPECT_EQ(got[2].command.kind(), msg::COMMAND_KIND_TRANSITION_MC);
  EXPECT_EQ(got[3].command.kind(), msg::COMMAND_KIND_LAND);
  EXPECT_EQ(got[4].command.kind(), msg::COMMAND_KIND_HOLD);
}

TEST_F(ConsoleTest, EngagementNeedsItsConfirmationFromTheSameConnection) {
  vdt::testing::WsClient ws(port, "/ws"), other(port, "/ws");
  ASSERT_TRUE(ws.receive_type("hello", 5s));
  ASSERT_TRUE(other.receive_type("hello", 5s));
  std::size_t before = 0;
  {
    std::lock_guard lock(mutex);
    before = engaged.size();
  }
  ws.send(R"({"type":"engage_request","action":"engage"})");
  const auto c = ws.receive_type("confirm", 5s);
  ASSERT_TRUE(c);
  const std::string token = json::parse(*c)["token"];
  EXPECT_GE(token.size(), 16u);
  std::this_thread::sleep_for(300ms);
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(engaged.size(), before) << "a request alone must not engage";
  }
  other.send(json({{"type", "engage_confirm"}, {"token", token}}).dump());
  const auto r = other.receive_type("refused", 5s);
  ASSERT_TRUE(r);
  EXPECT_NE(r->find("another console"), std::string::npos);
  ws.send(json({{"type", "engage_confirm"}, {"token", token}}).dump());
  ASSERT_TRUE(ws.receive_type("ack", 5s));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return engaged.size() == before + 1;
  }, 3s));
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(engaged.back().action(), msg::ENGAGEMENT_ACTION_ENGAGE);
  }
  // The token is spent.
  ws.send(json({{"type", "engage_confirm"}, {"token", token}}).dump());
  EXPECT_TRUE(ws.receive_type("refused", 5s));
}

TEST_F(ConsoleTest, AFloodIsCutByTheRateLimit) {
  vdt::testing::WsClient ws(port, "/ws");
  ASSERT_TRUE(ws.receive_type("hello", 5s));
  for (int i = 0; i < 200; ++i) ws.send(json({{"type", "ping"}, {"t", i}}).dump());
  const auto r = ws.receive_type("refused", 5s);
  ASSERT_TRUE(r);
  EXPECT_NE(r->find("too many messages"), std::string::npos);
}

TEST_F(ConsoleTest, ForeignOriginCannotOpenTheSocket) {
  EXPECT_THROW(vdt::testing::WsClient(port, "/ws", "http://evil.example.com"), std::exception);
  vdt::testing::WsClient ok(port, "/ws", "http://127.0.0.1:" + std::to_string(port));
  EXPECT_TRUE(ok.receive_type("hello", 5s));
}

TEST_F(ConsoleTest, ServesThePageAndNothingOutsideIt) {
  const auto page = vdt::testing::http_get(port, "/");
  EXPECT_EQ(page.status, 200u);
  EXPECT_NE(page.body.find("app.mjs"), std::string::npos);
  const auto js = vdt::testing::http_get(port, "/app.mjs");
  EXPECT_EQ(js.status, 200u);
  EXPECT_NE(js.content_type.find("javascript"), std::string::npos);
  EXPECT_GE(vdt::testing::http_get(port, "/../../../etc/passwd").status, 400u);
  EXPECT_GE(vdt::testing::http_get(port, "/%2e%2e/CMakeLists.txt").status, 400u);
  EXPECT_EQ(vdt::testing::http_get(port, "/missing.html").status, 404u);
}

TEST_F(ConsoleTest, StaleTwinIsReportedStale) {
  auto status = json::parse(vdt::testing::http_get(port, "/status.json").body);
  EXPECT_FALSE(status["twin_stale"].get<bool>());
  EXPECT_EQ(status["twin"]["vehicle_id"], "kp2-1");
  EXPECT_NEAR(status["twin"]["derived"]["heading_deg"].get<double>(), 90.0, 1e-6);
  publish_twin = false;
  std::this_thread::sleep_for(900ms);
  status = json::parse(vdt::testing::http_get(port, "/status.json").body);
  publish_twin = true;
  EXPECT_TRUE(status["twin_stale"].get<bool>());
  EXPECT_GT(status["twin"]["derived"]["age_s"].get<double>(), 0.5);
  EXPECT_TRUE(status["link_stale"].get<bool>());  // no gateway on this bus
}

TEST(ConsoleConfig, NonLoopbackBindNeedsAllowRemote) {
  const auto dir = std::filesystem::temp_directory_path() / ("vdt-console-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "c.yaml") << "console:\n  bind_address: 0.0.0.0\n";
  auto r = vdt::testing::run_program(vdt::testing::program_path("console"), {"--config", (dir / "c.yaml").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("console.bind_address"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("allow_remote"), std::string::npos) << r.err;
  std::ofstream(dir / "d.yaml") << "console:\n  command_rate_hz: 1000\n";
  r = vdt::testing::run_program(vdt::testing::program_path("console"), {"--config", (dir / "d.yaml").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("command_rate_hz"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
