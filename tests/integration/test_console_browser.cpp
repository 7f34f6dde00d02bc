// The operator console in a real browser: headless Chromium driven by puppeteer-core (tests/browser/
// console_e2e.mjs) against the real console and vr-renderer processes on the test's DDS domain. This side plays
// the twin, the aircraft and the gateway's LinkStatus, reads OperatorCommand and EngagementCommand, and checks:
// the page shows the live twin and the rendered stream; holding W with the dead-man (Space) gives VELOCITY
// commands at the command rate, releasing them a HOLD and nothing after; the same with a gamepad (LB and the
// left stick, through a scripted navigator.getGamepads); the engage confirmation sends one
// ENGAGE; every viewpoint renders; a WebXR session under IWER's emulated headset switches the renderer to
// side-by-side stereo and gets two views, one per eye, IPD apart, and turning the emulated headset turns the
// rendered view (pose echoed in the frame header, picture changed); a stopped twin is shown stale. Screenshots go to <build>/browser-artefacts/.
#include <gtest/gtest.h>

#include <numbers>

#include <nlohmann/json.hpp>

#include <sys/stat.h>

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
using nlohmann::json;

namespace {

std::int64_t wall_ns() { return vdt::testing::wall_clock_ns(); }

struct Heard {
  msg::OperatorCommand command;
  std::int64_t wall_ns;
};

TEST(ConsoleBrowser, FlyEngageViewsXrAndStaleInHeadlessChromium) {
  if (!std::filesystem::exists("/usr/bin/chromium")) GTEST_SKIP() << "no /usr/bin/chromium";
  bus::ParticipantOptions o;
  o.name = "test-console-browser";
  o.domain_id = vdt::testing::test_domain_id();
  bus::Participant participant(o);
  std::mutex m;
  std::vector<Heard> heard;
  std::vector<msg::EngagementCommand> engagements;
  bus::Reader<msg::OperatorCommand> commands(participant, bus::topics::operator_command,
                                             [&](const msg::OperatorCommand& c, const bus::SampleMeta& meta) {
                                               if (!meta.valid_data) return;
                                               std::lock_guard lock(m);
                                               heard.push_back({c, wall_ns()});
                                             });
  bus::Reader<msg::EngagementCommand> engage(participant, bus::topics::engagement_command,
                                             [&](const msg::EngagementCommand& c, const bus::SampleMeta& meta) {
                                               if (!meta.valid_data) return;
                                               std::lock_guard lock(m);
                                               engagements.push_back(c);
                                             });
  bus::Writer<msg::VehicleState> twin_writer(participant, bus::topics::twin_state);
  bus::Writer<msg::VehicleState> physical_writer(participant, bus::topics::physical_state);
  bus::Writer<msg::LinkStatus> link_writer(participant, bus::topics::link_status);
  std::atomic<bool> twin_on{true};
  std::jthread twin([&](std::stop_token st) {
    std::uint32_t seq = 0;
    while (!st.stop_requested()) {
      const double t = seq * 0.02;
      msg::VehicleState s;
      s.vehicle_id("kp2-1");
      s.sequence_number(++seq);
      s.stamp_ns(wall_ns());
      const double yaw = 0.3 * t;  // a slow turn over the field
      msg::Quaternion q;
      q.w(std::cos(yaw / 2));
      q.z(std::sin(yaw / 2));
      s.attitude(q);
      msg::Vector3 p;
      p.x(10 * std::sin(0.1 * t));
      p.y(10 * (1 - std::cos(0.1 * t)));
      p.z(-12.0);
      s.position_ned_m(p);
      s.front_tilt_rad(1.3);
      s.airspeed_mps(4.0);
      s.flight_mode(msg::FLIGHT_MODE_VELOCITY);
      s.vtol_phase(msg::VTOL_PHASE_MULTICOPTER);
      s.armed(true);
      msg::BatteryState b;
      b.state_of_charge(0.81);
      b.voltage_v(24.3);
      s.battery(b);
      if (twin_on) twin_writer.write(s);
      p.x(p.x() - 1.2);
      p.z(-11.6);
      s.position_ned_m(p);
      s.source(msg::STATE_SOURCE_PHYSICAL);
      physical_writer.write(s);
      if (seq % 25 == 0) {
        msg::LinkStatus l;
        l.vehicle_id("kp2-1");
        l.stamp_ns(wall_ns());
        l.link_up(true);
        l.engagement(msg::ENGAGEMENT_ENGAGED);
        l.setpoint_rate_hz(30.0);
        l.round_trip_time_s(0.003);
        l.sync_position_error_m(1.2);
        link_writer.write(l);
      }
      std::this_thread::sleep_for(20ms);
    }
  });

  const auto artefacts = std::filesystem::path(VDT_BINARY_DIR) / "browser-artefacts";
  std::filesystem::create_directories(artefacts);
  // Stereo eyes of 480x540 (a 960x540 frame, like mono): the page decodes and uploads each frame in software.
  std::ofstream(artefacts / "vr.yaml") << "vr_renderer:\n  width: 960\n  height: 540\n  eye_width: 480\n  eye_height: 540\n  rate_hz: 30\n";
  vdt::testing::ChildProcess renderer(vdt::testing::program_path("vr-renderer"),
                                      {"--config", (artefacts / "vr.yaml").string(), "--port", "0"});
  ASSERT_TRUE(renderer.wait_for_output("vr-renderer: http://127.0.0.1:", 30s)) << renderer.stderr_text();
  const auto rport = *vdt::testing::printed_port(renderer.stdout_text(), "vr-renderer");
  vdt::testing::ChildProcess console(vdt::testing::program_path("console"),
                                     {"--port", "0", "--renderer-url", "http://127.0.0.1:" + std::to_string(rport)});
  ASSERT_TRUE(console.wait_for_output("console: http://127.0.0.1:", 30s)) << console.stderr_text();
  const auto cport = *vdt::testing::printed_port(console.stdout_text(), "console");
  ASSERT_TRUE(commands.wait_for_writers(1, 10s));

  // node reads "continue" lines from a pipe: the harness answers STOP_TWIN once the twin is stopped.
  const auto fifo = artefacts / "harness.fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  vdt::testing::ChildProcess node(
      "/bin/sh",
      {"-c", std::string("exec \"") + VDT_NODE_EXECUTABLE + "\" " + VDT_SOURCE_DIR + "/tests/browser/console_e2e.mjs --url http://127.0.0.1:" +
                 std::to_string(cport) + "/ --out " + artefacts.string() + " --xr < " + fifo.string()},
      {{"CHROMIUM", "/usr/bin/chromium"}});
  std::ofstream to_node(fifo);  // opens once node has opened its end
  // A deadline, not a speed target: the run takes 50-90 s, and longer when other work starves the two cores.
  ASSERT_TRUE(node.wait_for_output("STOP_TWIN", 180s)) << node.stdout_text() << node.stderr_text();
  twin_on = false;
  to_node << "continue" << std::endl;
  const auto rc = node.wait(60s);
  to_node.close();
  const std::string out = node.stdout_text();
  std::cout << out.substr(0, out.find("RESULT")) << std::flush;
  ASSERT_TRUE(rc.has_value()) << "node did not finish";
  if (*rc == 77) GTEST_SKIP() << out;
  const auto at = out.find("RESULT ");
  ASSERT_NE(at, std::string::npos) << out << node.stderr_text();
  const json r = json::parse(out.substr(at + 7, out.find('\n', at) - at - 7));
  ASSERT_EQ(*rc, 0) << r.dump(2);
  ASSERT_TRUE(r["ok"].get<bool>()) << r.dump(2);

  // The page showed the live twin.
  EXPECT_EQ(r["twin"]["status"], "LIVE");
  EXPECT_EQ(r["twin"]["altitude"], "12.0");

  // Holding the dead-man: VELOCITY at ~20 Hz from the press; releasing: one HOLD and nothing more.
  const double press_ms = r["presses"][0]["press_ms"], release_ms = r["presses"][0]["release_ms"];
  std::vector<Heard> h;
  {
    std::lock_guard lock(m);
    h = heard;
  }
  int velocity = 0, holds = 0, velocity_after_hold = 0;
  double first_velocity_ms = 0;
  for (const auto& x : h) {
    const double t_ms = x.wall_ns / 1e6;
    if (x.command.kind() == msg::COMMAND_KIND_VELOCITY) {
      if (holds) ++velocity_after_hold;
      if (t_ms >= press_ms - 5 && t_ms <= release_ms + 100) {
        ++velocity;
        if (!first_velocity_ms) first_velocity_ms = t_ms;
      }
      EXPECT_GT(std::hypot(x.command.velocity_ned_mps().x(), x.command.velocity_ned_mps().y()), 2.9);
    } else if (x.command.kind() == msg::COMMAND_KIND_HOLD) {
      ++holds;
      EXPECT_GE(x.wall_ns / 1e6, release_ms - 5);
    }
  }
  const double held_s = (release_ms - press_ms) / 1000.0;
  EXPECT_GE(velocity, static_cast<int>(held_s * 20 * 0.6)) << "held " << held_s << " s";
  EXPECT_LE(velocity, static_cast<int>(held_s * 20 * 1.3) + 2);
  // Then the gamepad (LB held, stick half right and forward): its own stream and its own hold.
  const double pad_press_ms = r["gamepad"]["press_ms"], pad_release_ms = r["gamepad"]["release_ms"];
  // Between the two sticks, judged by order, not by a time window: the release may take more than 100 ms to
  // reach the console on a loaded machine, but once the HOLD that ends the keyboard's stream is on the bus no
  // VELOCITY may follow until the gamepad's press.
  int pad_velocity = 0, velocity_between = 0;
  bool keyboard_held = false;
  for (const auto& x : h) {
    const double t_ms = x.wall_ns / 1e6;
    if (x.command.kind() == msg::COMMAND_KIND_HOLD) keyboard_held = true;
    if (x.command.kind() != msg::COMMAND_KIND_VELOCITY) continue;
    if (t_ms >= pad_press_ms - 5 && t_ms <= pad_release_ms + 100) ++pad_velocity;
    if (keyboard_held && t_ms < pad_press_ms - 5) ++velocity_between;
  }
  const double pad_held_s = (pad_release_ms - pad_press_ms) / 1000.0;
  EXPECT_GE(pad_velocity, static_cast<int>(pad_held_s * 20 * 0.6)) << "gamepad held " << pad_held_s << " s";
  EXPECT_EQ(velocity_between, 0) << "commands between the keyboard's release and the gamepad's press";
  EXPECT_EQ(holds, 2);  // one per release
  EXPECT_EQ(velocity_after_hold, pad_velocity);  // after the first hold, only the gamepad's stream
  std::cout << "key press to first OperatorCommand on the bus: " << first_velocity_ms - press_ms << " ms\n";

  // Engage went out once, after the confirmation.
  EXPECT_EQ(r["engage"]["what"], "engage");
  {
    std::lock_guard lock(m);
    ASSERT_EQ(engagements.size(), 1u);
    EXPECT_EQ(engagements[0].action(), msg::ENGAGEMENT_ACTION_ENGAGE);
  }

  // Every viewpoint was streamed and shot; frames carried a readable code.
  for (const char* v : {"chase", "cockpit", "ground", "top"}) {
    EXPECT_TRUE(std::filesystem::exists(artefacts / (std::string("view-") + v + ".png"))) << v;
  }
  EXPECT_GT(r["frames_decoded"].get<int>(), 30);
  // Served from 127.0.0.1 the page is a secure context, so Chromium gives it WebCodecs' ImageDecoder: the page
  // must use it there (stream.mjs), and the WebXR views below draw its VideoFrames.
  EXPECT_EQ(r.value("decoder", std::string()), "webcodecs");
  ASSERT_FALSE(r["latency_p50_ms"].is_null());
  std::cout << "state-to-photon (state stamp to frame decoded in the page): p50 " << r["latency_p50_ms"] << " ms, p99 "
            << r["latency_p99_ms"] << " ms over " << r["latency_ms"].size() << " frames\n";

  // WebXR under IWER: two views, left and right, IPD apart.
  const auto& xr = r["xr"];
  EXPECT_EQ(xr["views"], 2);
  ASSERT_EQ(xr["eyes"].size(), 2u);
  EXPECT_EQ(xr["eyes"][0]["eye"], "left");
  EXPECT_EQ(xr["eyes"][1]["eye"], "right");
  const double ipd = xr["eyes"][1]["x"].get<double>() - xr["eyes"][0]["x"].get<double>();
  EXPECT_NEAR(ipd, 0.063, 0.005);
  EXPECT_EQ(xr["viewports"][0]["width"], xr["viewports"][1]["width"]);
  EXPECT_NE(xr["viewports"][0]["x"], xr["viewports"][1]["x"]);
  EXPECT_TRUE(xr["stereoSource"].get<bool>()) << "the session must have switched the renderer to stereo";
  // Head tracking: the turned headset's pose reached the renderer (echoed in the frame header) and changed the view
  // more than the scene's own motion between two frames of a still head.
  const auto& head = r["head"];
  EXPECT_GT(head["posesSent"].get<int>(), 3);
  EXPECT_NEAR(head["echo"]["orientation"][1].get<double>(), std::sin(20.0 * std::numbers::pi / 180), 0.02);
  EXPECT_GT(head["turnedDiff"].get<double>(), 8.0) << head.dump();
  // The scene keeps moving while the head is still (the twin and its trail; measured 1.8 to 6.5 against 13.9 to
  // 15.4 for the turn), so the turn must change the eye clearly more, not by a fixed large factor.
  EXPECT_GT(head["turnedDiff"].get<double>(), 1.5 * head["stillDiff"].get<double>()) << head.dump();
  std::cout << "head turn: view change " << head["turnedDiff"] << " (still head " << head["stillDiff"] << "), "
            << head["posesSent"] << " poses sent\n";
  EXPECT_TRUE(std::filesystem::exists(artefacts / "view-stereo.png"));

  // The stopped twin was shown stale.
  EXPECT_TRUE(r["stale"]["banner"].get<bool>());
  EXPECT_EQ(r["stale"]["status"].get<std::string>().rfind("STALE", 0), 0u);
  EXPECT_TRUE(r["refusals"].empty()) << r["refusals"].dump();

  console.signal(SIGTERM);
  renderer.signal(SIGTERM);
  EXPECT_EQ(console.wait(10s), 0);
  EXPECT_EQ(renderer.wait(10s), 0);
  std::filesystem::remove(fifo);
}

}  // namespace
