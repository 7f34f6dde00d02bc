// State-to-photon and console key-to-bus latency, p50 and p99, with the real renderer and console processes and
// headless Chromium (tests/browser/latency_bench.mjs). This program plays the twin at 100 Hz (as flight-dynamics
// does) and reads OperatorCommand on the bus.
//   state-to-photon: the twin state's stamp, read from the code drawn in each frame, to the frame decoded and
//     drawn in the page (one host, one clock). Baseline in the same run: the renderer's own render + HUD + JPEG
//     time per frame (what a zero-cost transport and browser would leave).
//   key-to-bus: the page's keydown of the dead-man to the first OperatorCommand heard on the bus. Baseline in the
//     same run: half the page-to-console WebSocket round trip.
//   build/bench/bench_latency [--seconds 20] [--presses 30] [--stereo] [--rate 30]
#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/testing/child_process.hpp"
#include "web_client.hpp"  // tests/integration: printed_port, wall_clock_ns

namespace bus = vdt::bus;
namespace msg = vdt::msg;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {


double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::uint16_t port_of(const std::string& out, const std::string& name) {
  const auto p = vdt::testing::printed_port(out, name);
  if (!p) throw std::runtime_error(name + " printed no URL");
  return *p;
}

std::int64_t wall_ns() { return vdt::testing::wall_clock_ns(); }

}  // namespace

int main(int argc, char** argv) {
  int seconds = 20, presses = 30, rate = 30;
  bool stereo = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--presses") && i + 1 < argc) presses = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--rate") && i + 1 < argc) rate = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--stereo")) stereo = true;
    else {
      std::fprintf(stderr, "usage: bench_latency [--seconds N] [--presses N] [--stereo] [--rate HZ]\n");
      return 64;
    }
  }
  const char* domain_env = std::getenv("VDT_DOMAIN_ID");
  const int domain = domain_env ? std::atoi(domain_env) : 231;
  setenv("VDT_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  bus::ParticipantOptions o;
  o.name = "bench-latency";
  o.domain_id = domain;
  bus::Participant participant(o);
  std::mutex m;
  std::vector<std::int64_t> command_ns;
  bus::Reader<msg::OperatorCommand> commands(participant, bus::topics::operator_command,
                                             [&](const msg::OperatorCommand& c, const bus::SampleMeta& meta) {
                                               if (!meta.valid_data || c.kind() != msg::COMMAND_KIND_VELOCITY) return;
                                               std::lock_guard lock(m);
                                               command_ns.push_back(wall_ns());
                                             });
  bus::Writer<msg::VehicleState> twin_writer(participant, bus::topics::twin_state);
  std::jthread twin([&](std::stop_token st) {
    std::uint32_t seq = 0;
    auto next = std::chrono::steady_clock::now();
    while (!st.stop_requested()) {
      msg::VehicleState s;
      s.vehicle_id("kp2-1");
      s.sequence_number(++seq);
      s.stamp_ns(wall_ns());
      msg::Quaternion q;
      q.w(std::cos(seq * 0.001));
      q.z(std::sin(seq * 0.001));
      s.attitude(q);
      msg::Vector3 p;
      p.x(5 * std::sin(seq * 0.002));
      p.z(-10);
      s.position_ned_m(p);
      twin_writer.write(s);
      next += 10ms;
      std::this_thread::sleep_until(next);
    }
  });
  const auto dir = std::filesystem::temp_directory_path() / ("vdt-bench-latency-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "vr.yaml") << "vr_renderer:\n  rate_hz: " << rate << "\n  stereo: " << (stereo ? "true" : "false") << "\n";
  vdt::testing::ChildProcess renderer(vdt::testing::program_path("vr-renderer"), {"--config", (dir / "vr.yaml").string(), "--port", "0"});
  if (!renderer.wait_for_output("vr-renderer: http://", 30s)) {
    std::cerr << renderer.stderr_text();
    return 1;
  }
  const auto rport = port_of(renderer.stdout_text(), "vr-renderer");
  vdt::testing::ChildProcess console(vdt::testing::program_path("console"),
                                     {"--port", "0", "--renderer-url", "http://127.0.0.1:" + std::to_string(rport)});
  if (!console.wait_for_output("console: http://", 30s)) {
    std::cerr << console.stderr_text();
    return 1;
  }
  const auto cport = port_of(console.stdout_text(), "console");
  commands.wait_for_writers(1, 10s);
  const auto r = vdt::testing::run_program(
      VDT_NODE_EXECUTABLE,
      {std::string(VDT_SOURCE_DIR) + "/tests/browser/latency_bench.mjs", "--url", "http://127.0.0.1:" + std::to_string(cport) + "/",
       "--seconds", std::to_string(seconds), "--presses", std::to_string(presses)},
      std::chrono::seconds(seconds + presses + 120), {{"CHROMIUM", "/usr/bin/chromium"}});
  const auto status = vdt::testing::run_program("/usr/bin/curl", {"-s", "http://127.0.0.1:" + std::to_string(rport) + "/status.json"});
  console.signal(SIGTERM);
  renderer.signal(SIGTERM);
  console.wait(10s);
  renderer.wait(10s);
  std::filesystem::remove_all(dir);
  const auto at = r.out.find("RESULT ");
  if (r.exit_code != 0 || at == std::string::npos) {
    std::cerr << "browser half failed (" << r.exit_code << "): " << r.out << r.err;
    return r.exit_code == 77 ? 77 : 1;
  }
  const json res = json::parse(r.out.substr(at + 7));
  const auto lat = res["latency_ms"].get<std::vector<double>>();
  std::vector<double> key_to_bus;
  {
    std::lock_guard lock(m);
    for (double press_ms : res["presses"].get<std::vector<double>>()) {
      const auto it = std::find_if(command_ns.begin(), command_ns.end(), [&](std::int64_t t) { return t / 1e6 >= press_ms - 1.0; });
      if (it != command_ns.end() && *it / 1e6 - press_ms < 1000) key_to_bus.push_back(*it / 1e6 - press_ms);
    }
  }
  std::vector<double> one_way;
  for (double rtt : res["rtt_ms"].get<std::vector<double>>()) one_way.push_back(rtt / 2);
  json st = json::parse(status.out.empty() ? "{}" : status.out, nullptr, false);
  const double pipeline_ms = st.is_object() ? st.value("mean_pipeline_ms", std::nan("")) : std::nan("");
  std::printf("renderer: %s, %s %dx%d at %d Hz target, %.1f fps measured\n", st.value("gl", std::string("?")).c_str(),
              stereo ? "stereo" : "mono", st.value("width", 0), st.value("height", 0), rate, st.value("fps", 0.0));
  std::printf("state-to-photon  p50 %6.1f ms  p99 %6.1f ms  (%zu frames decoded in the page over %d s)\n", quantile(lat, 0.5),
              quantile(lat, 0.99), lat.size(), seconds);
  std::printf("  baseline: renderer pipeline (render+HUD+warp+JPEG), mean over the run %.1f ms; frame period %.1f ms; "
              "p50 ratio %.2fx\n", pipeline_ms, 1000.0 / rate, quantile(lat, 0.5) / pipeline_ms);
  std::printf("key-to-bus       p50 %6.1f ms  p99 %6.1f ms  (%zu presses)\n", quantile(key_to_bus, 0.5), quantile(key_to_bus, 0.99),
              key_to_bus.size());
  std::printf("  baseline: page-to-console WebSocket one way (RTT/2) p50 %.1f ms p99 %.1f ms (%zu pings); p50 ratio %.2fx\n",
              quantile(one_way, 0.5), quantile(one_way, 0.99), one_way.size(), quantile(key_to_bus, 0.5) / quantile(one_way, 0.5));
  return 0;
}
