// vr-renderer as a real process on the test's DDS domain: the test publishes the twin (VehicleState with its
// sequence and stamp) and reads the frames over the renderer's WebSocket and MJPEG stream. Checked: the EGL
// platform and GL renderer are logged; each frame's header and the code drawn into its pixels name a state
// the test published (sequence and stamp agree); a client that never reads does not slow a reading one;
// MJPEG parts carry X-Sequence; viewpoint and stereo switching are validated; --save-frames keeps the asked
// number of frames; a bad config stops the start naming the key; the version-2 header's stage stamps are in
// order and frames are drawn on the twin's arrival; a headset pose is checked field by field, refused when
// malformed or too fast, and echoed in the header of the frames drawn with it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <bit>
#include <csignal>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <thread>

#include "vdt/bus/writer.hpp"
#include "vdt/render/frame_code.hpp"
#include "vdt/render/jpeg_encoder.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"
#include "web_client.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

std::int64_t wall_ns() { return vdt::testing::wall_clock_ns(); }

struct Header {
  std::uint16_t version = 0, header_bytes = 0;
  std::uint32_t frame = 0, sequence = 0;
  std::int64_t stamp_ns = 0, sent_ns = 0, picked_ns = 0, rendered_ns = 0, encoded_ns = 0;
  std::uint16_t width = 0, height = 0, flags = 0;
  float head[4] = {0, 0, 0, 0};
};

template <class T>
T le(const std::string& s, std::size_t at) {
  T v{};
  for (std::size_t i = 0; i < sizeof(T); ++i)
    v = static_cast<T>(v | (static_cast<T>(static_cast<unsigned char>(s[at + i])) << (8 * i)));
  return v;
}

std::optional<Header> parse_header(const std::string& m) {
  if (m.size() < 40 || m.compare(0, 4, "VDTF") != 0) return std::nullopt;
  Header h;
  h.version = le<std::uint16_t>(m, 4);
  h.header_bytes = le<std::uint16_t>(m, 6);
  if (h.header_bytes < 40 || h.header_bytes > m.size()) return std::nullopt;
  h.frame = le<std::uint32_t>(m, 8);
  h.sequence = le<std::uint32_t>(m, 12);
  h.stamp_ns = static_cast<std::int64_t>(le<std::uint64_t>(m, 16));
  h.width = le<std::uint16_t>(m, 32);
  h.height = le<std::uint16_t>(m, 34);
  h.sent_ns = static_cast<std::int64_t>(le<std::uint64_t>(m, 24));
  h.flags = le<std::uint16_t>(m, 36);
  if (h.version >= 2 && h.header_bytes >= 80) {
    h.picked_ns = static_cast<std::int64_t>(le<std::uint64_t>(m, 40));
    h.rendered_ns = static_cast<std::int64_t>(le<std::uint64_t>(m, 48));
    h.encoded_ns = static_cast<std::int64_t>(le<std::uint64_t>(m, 56));
    for (int i = 0; i < 4; ++i) h.head[i] = std::bit_cast<float>(le<std::uint32_t>(m, 64 + 4 * i));
  }
  return h;
}

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    bus::ParticipantOptions o;
    o.name = "test-vr-renderer";
    o.domain_id = vdt::testing::test_domain_id();
    participant = std::make_unique<bus::Participant>(o);
    writer = std::make_unique<bus::Writer<msg::VehicleState>>(*participant, bus::topics::twin_state);
    twin = std::jthread([](std::stop_token st) {
      std::uint32_t seq = 1000;
      while (!st.stop_requested()) {
        msg::VehicleState s;
        s.vehicle_id("kp2-1");
        s.sequence_number(++seq);
        s.stamp_ns(wall_ns());
        msg::Quaternion q;
        q.w(1.0);
        s.attitude(q);
        msg::Vector3 p;
        p.x(0.01 * seq);
        p.z(-8.0);
        s.position_ned_m(p);
        s.front_tilt_rad(1.2);
        {
          std::lock_guard lock(mutex);
          published[seq] = s.stamp_ns();
        }
        writer->write(s);
        std::this_thread::sleep_for(10ms);
      }
    });
    dir = std::filesystem::temp_directory_path() / ("vdt-vr-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "vr.yaml") << "vr_renderer:\n  width: 640\n  height: 360\n  rate_hz: 20\n";
    renderer = std::make_unique<vdt::testing::ChildProcess>(
        vdt::testing::program_path("vr-renderer"),
        std::vector<std::string>{"--config", (dir / "vr.yaml").string(), "--port", "0"});
    ASSERT_TRUE(renderer->wait_for_output("vr-renderer: http://127.0.0.1:", 30s)) << renderer->stderr_text();
    port = *vdt::testing::printed_port(renderer->stdout_text(), "vr-renderer");
    ASSERT_TRUE(renderer->wait_for_output("vr.scene", 30s)) << renderer->stderr_text();
  }
  static void TearDownTestSuite() {
    renderer->signal(SIGTERM);
    EXPECT_EQ(renderer->wait(15s), 0) << renderer->stderr_text();
    renderer.reset();
    twin.request_stop();
    twin.join();
    writer.reset();
    participant.reset();
    std::filesystem::remove_all(dir);
  }
  static inline std::unique_ptr<bus::Participant> participant;
  static inline std::unique_ptr<bus::Writer<msg::VehicleState>> writer;
  static inline std::jthread twin;
  static inline std::mutex mutex;
  static inline std::map<std::uint32_t, std::int64_t> published;
  static inline std::unique_ptr<vdt::testing::ChildProcess> renderer;
  static inline std::filesystem::path dir;
  static inline std::uint16_t port = 0;
};

TEST_F(RendererTest, LogsItsExplicitEglPlatformAndRenderer) {
  const std::string log = renderer->stdout_text() + renderer->stderr_text();
  EXPECT_NE(log.find("vr.gl"), std::string::npos);
  if (!std::filesystem::exists("/dev/dri")) {
    EXPECT_NE(log.find("surfaceless"), std::string::npos) << log;
    EXPECT_NE(log.find("llvmpipe"), std::string::npos) << log;
  }
}

TEST_F(RendererTest, FramesCarryThePublishedStateInHeaderAndPixels) {
  vdt::testing::WsClient ws(port, "/ws");
  int checked = 0;
  for (int i = 0; i < 20; ++i) {
    bool binary = false;
    auto m = ws.receive(10s, &binary);
    ASSERT_TRUE(m);
    ASSERT_TRUE(binary);
    const auto h = parse_header(*m);
    ASSERT_TRUE(h);
    EXPECT_EQ(h->width, 640);
    EXPECT_EQ(h->height, 360);
    const cv::Mat img = vdt::render::decode_jpeg_rgba(m->substr(h->header_bytes));
    const auto code = vdt::render::read_frame_code(img);
    ASSERT_TRUE(code) << "frame " << h->frame;
    EXPECT_EQ(code->sequence, h->sequence);
    EXPECT_EQ(code->stamp_us, h->stamp_ns / 1000);
    if (h->sequence == 0) continue;  // before the first state arrived
    std::lock_guard lock(mutex);
    const auto it = published.find(h->sequence);
    ASSERT_NE(it, published.end()) << "sequence " << h->sequence << " was never published";
    EXPECT_EQ(it->second / 1000, code->stamp_us);
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST_F(RendererTest, AClientThatNeverReadsDoesNotSlowTheOthers) {
  // The slow client: a tiny receive buffer and no reads, so its socket fills after a frame or two.
  vdt::testing::WsClient slow(port, "/ws", {}, 4096);
  vdt::testing::WsClient fast(port, "/ws");
  std::this_thread::sleep_for(1s);
  int received = 0;
  std::uint32_t first = 0, last = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 3s) {
    const auto m = fast.receive(5s);
    ASSERT_TRUE(m);
    const auto h = parse_header(*m);
    ASSERT_TRUE(h);
    if (received++ == 0) first = h->frame;
    last = h->frame;
  }
  const auto now = json::parse(vdt::testing::http_get(port, "/status.json").body)["frames"].get<std::uint64_t>();
  const auto span = last - first + 1;
  EXPECT_GT(span, 10u);
  // The reading client gets nearly every frame and is current: its last frame is the newest or close to it.
  EXPECT_GE(received, static_cast<int>(span * 8 / 10)) << received << " of frames " << first << ".." << last;
  // (The status may count a frame after the client already has it: the difference can be -1.)
  EXPECT_LE(static_cast<std::int64_t>(now) - static_cast<std::int64_t>(last), 3) << "the reading client lags: frame "
                                                                                 << last << " of " << now;
  std::cout << "frames " << first << ".." << last << " rendered while a client was stuck; the reading client got "
            << received << "\n";
}

TEST_F(RendererTest, MjpegPartsNameTheirState) {
  namespace asio = boost::asio;
  asio::io_context io;
  asio::ip::tcp::socket s(io);
  s.connect({asio::ip::make_address("127.0.0.1"), port});
  const std::string req = "GET /stream.mjpg HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  asio::write(s, asio::buffer(req));
  std::string data;
  std::array<char, 65536> buf{};
  const auto t0 = std::chrono::steady_clock::now();
  while (std::count(data.begin(), data.end(), 'X') < 1000 && std::chrono::steady_clock::now() - t0 < 10s) {
    const auto n = s.read_some(asio::buffer(buf));
    data.append(buf.data(), n);
    if (data.find("--vdtframe", data.find("--vdtframe") + 1) != std::string::npos) break;
  }
  EXPECT_NE(data.find("multipart/x-mixed-replace; boundary=vdtframe"), std::string::npos);
  EXPECT_NE(data.find("Content-Type: image/jpeg"), std::string::npos);
  EXPECT_NE(data.find("X-Sequence: "), std::string::npos);
  EXPECT_NE(data.find("X-Timestamp: "), std::string::npos);
}

TEST_F(RendererTest, ViewpointSwitchingIsValidated) {
  vdt::testing::WsClient ws(port, "/ws");
  ws.send(R"({"view":"top"})");
  ASSERT_TRUE(vdt::testing::eventually([&] {
    return json::parse(vdt::testing::http_get(port, "/status.json").body)["viewpoint"] == "top";
  }, 5s));
  ws.send(R"({"view":"upside-down"})");
  EXPECT_TRUE(ws.receive_type("refused", 5s));
  vdt::testing::WsClient ws2(port, "/ws");
  ws2.send(R"({"view":"chase","zoom":3})");
  EXPECT_TRUE(ws2.receive_type("refused", 5s));
  vdt::testing::WsClient ws3(port, "/ws");
  ws3.send(R"({"stereo":"yes"})");
  EXPECT_TRUE(ws3.receive_type("refused", 5s));
  // Stereo on request: frames of 2 x eye_width (960 x 1080 by default) side by side, then mono again.
  vdt::testing::WsClient ws4(port, "/ws");
  ws4.send(R"({"view":"chase","stereo":true})");
  ASSERT_TRUE(vdt::testing::eventually([&] {
    return json::parse(vdt::testing::http_get(port, "/status.json").body)["width"] == 1920;
  }, 10s));
  ws4.send(R"({"stereo":false})");
  ASSERT_TRUE(vdt::testing::eventually([&] {
    return json::parse(vdt::testing::http_get(port, "/status.json").body)["width"] == 640;
  }, 10s));
}

TEST_F(RendererTest, HeaderStampsTheStagesInOrderAndFramesFollowTheTwinsArrival) {
  vdt::testing::WsClient ws(port, "/ws");
  int checked = 0;
  for (int i = 0; i < 20; ++i) {
    const auto m = ws.receive(10s);
    ASSERT_TRUE(m);
    const auto h = parse_header(*m);
    ASSERT_TRUE(h);
    EXPECT_EQ(h->version, 2);
    EXPECT_EQ(h->header_bytes, 80);
    if (h->sequence == 0) continue;
    EXPECT_LE(h->stamp_ns, h->picked_ns);
    EXPECT_LE(h->picked_ns, h->rendered_ns);
    EXPECT_LE(h->rendered_ns, h->encoded_ns);
    EXPECT_LE(h->encoded_ns, h->sent_ns);
    EXPECT_EQ(h->flags & 2, 0) << "no headset pose was sent";
    ++checked;
  }
  EXPECT_GE(checked, 10);
  const auto st = json::parse(vdt::testing::http_get(port, "/status.json").body);
  EXPECT_EQ(st["frame_trigger"], "twin_arrival");
  // The twin comes at 100 Hz, frames at 20 Hz: (nearly) every frame starts on a twin state's arrival.
  EXPECT_GT(st["frames_on_twin_arrival"].get<int>(), 4 * st["frames_on_timer"].get<int>()) << st.dump();
}

TEST_F(RendererTest, HeadsetPosesAreValidatedAndDrawnWith) {
  vdt::testing::WsClient ws(port, "/ws");
  for (const char* bad : {
           R"({"head":[0,0,0,1]})",                                                  // not an object
           R"({"head":{"orientation":[0,0,0,1]}})",                                  // no position
           R"({"head":{"orientation":[0,0,1],"position":[0,0,0]}})",                 // 3 numbers
           R"({"head":{"orientation":[0,0,0,"1"],"position":[0,0,0]}})",             // a string
           R"({"head":{"orientation":[0,0,0,0.5],"position":[0,0,0]}})",             // not unit
           R"({"head":{"orientation":[0,0,0,1e400],"position":[0,0,0]}})",           // infinite
           R"({"head":{"orientation":[0,0,0,1],"position":[0,0,9]}})",               // 9 m away
           R"({"head":{"orientation":[0,0,0,1],"position":[0,0,0],"fov":1}})",       // unknown field
       }) {
    ws.send(bad);
    const auto r = ws.receive_type("refused", 5s);
    EXPECT_TRUE(r) << bad;
  }
  EXPECT_FALSE(json::parse(vdt::testing::http_get(port, "/status.json").body)["head_pose"].get<bool>());
  // Turned 40 degrees to the left about the headset's up axis: the frames say so.
  const double half = 20.0 * std::numbers::pi / 180.0;
  const std::string pose = R"({"head":{"orientation":[0,)" + std::to_string(std::sin(half)) + ",0," +
                           std::to_string(std::cos(half)) + R"(],"position":[0,0,0]}})";
  ws.send(pose);
  bool echoed = false;
  for (int i = 0; i < 40 && !echoed; ++i) {
    const auto m = ws.receive(10s);
    ASSERT_TRUE(m);
    if (m->compare(0, 4, "VDTF") != 0) continue;  // a text reply
    const auto h = parse_header(*m);
    ASSERT_TRUE(h);
    echoed = (h->flags & 2) && std::abs(h->head[1] - std::sin(half)) < 1e-4 && std::abs(h->head[3] - std::cos(half)) < 1e-4;
  }
  EXPECT_TRUE(echoed) << "no frame was drawn with the pose";
  // Faster than max_head_pose_rate_hz (150/s, bursts of 30): some are refused, naming the rate.
  for (int i = 0; i < 100; ++i) ws.send(pose);
  const auto r = ws.receive_type("refused", 5s);
  ASSERT_TRUE(r);
  EXPECT_NE(r->find("per second"), std::string::npos) << *r;
  const auto st = json::parse(vdt::testing::http_get(port, "/status.json").body);
  EXPECT_TRUE(st["head_pose"].get<bool>());
  EXPECT_GT(st["head_poses_refused"].get<int>(), 0);
  ws.send(R"({"head":null})");
  ASSERT_TRUE(vdt::testing::eventually([&] {
    return !json::parse(vdt::testing::http_get(port, "/status.json").body)["head_pose"].get<bool>();
  }, 5s));
}

TEST_F(RendererTest, ReadsOnlyTheVehicleItShows) {
  // Another vehicle of a fleet on the same topic: the content-filtered reader never hands its states over.
  bus::Writer<msg::VehicleState> other(*participant, bus::topics::twin_state);
  const auto before = json::parse(vdt::testing::http_get(port, "/status.json").body)["twin_samples"].get<std::uint64_t>();
  for (std::uint32_t i = 1; i <= 50; ++i) {
    msg::VehicleState s;
    s.vehicle_id("kp2-other");
    s.sequence_number(i);
    s.stamp_ns(wall_ns());
    other.write(s);
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(300ms);
  const auto st = json::parse(vdt::testing::http_get(port, "/status.json").body);
  EXPECT_EQ(st["other_vehicle_samples"].get<std::uint64_t>(), 0u) << st.dump();
  EXPECT_GT(st["twin_samples"].get<std::uint64_t>(), before + 20) << "kp2-1's states kept coming";
}

// What a scenario run with the renderer attached does: keep a few frames, rendered though nobody watches.
TEST_F(RendererTest, SavesAFewFramesWhenAsked) {
  const auto frames = dir / "frames";
  vdt::testing::ChildProcess saver(vdt::testing::program_path("vr-renderer"),
                                   {"--config", (dir / "vr.yaml").string(), "--port", "0", "--save-frames",
                                    frames.string(), "--save-max", "3"});
  const auto count = [&] {
    std::size_t n = 0;
    if (std::filesystem::exists(frames))
      for (const auto& e : std::filesystem::directory_iterator(frames)) n += e.path().extension() == ".jpg";
    return n;
  };
  ASSERT_TRUE(vdt::testing::eventually([&] { return count() == 3; }, 30s)) << saver.stderr_text();
  std::this_thread::sleep_for(3s);  // every 30th frame at 20 Hz: a fourth would come within 1.5 s
  EXPECT_EQ(count(), 3u);
  for (const auto& e : std::filesystem::directory_iterator(frames)) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::string jpeg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(vdt::render::read_frame_code(vdt::render::decode_jpeg_rgba(jpeg)).has_value()) << e.path();
  }
  saver.signal(SIGTERM);
  EXPECT_EQ(saver.wait(10s), 0);
}

TEST(RendererConfig, BadValuesStopTheStartNamingTheKey) {
  const auto d = std::filesystem::temp_directory_path() / ("vdt-vr-bad-" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  std::ofstream(d / "a.yaml") << "vr_renderer:\n  bind_address: 192.168.1.5\n";
  auto r = vdt::testing::run_program(vdt::testing::program_path("vr-renderer"), {"--config", (d / "a.yaml").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("vr_renderer.bind_address"), std::string::npos) << r.err;
  std::ofstream(d / "b.yaml") << "vr_renderer:\n  viewpoint: sideways\n";
  r = vdt::testing::run_program(vdt::testing::program_path("vr-renderer"), {"--config", (d / "b.yaml").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("viewpoint"), std::string::npos) << r.err;
  std::ofstream(d / "c.yaml") << "vr_renderer:\n  jpeg_quality: 20\n";
  r = vdt::testing::run_program(vdt::testing::program_path("vr-renderer"), {"--config", (d / "c.yaml").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("jpeg_quality"), std::string::npos) << r.err;
  std::filesystem::remove_all(d);
}

}  // namespace
