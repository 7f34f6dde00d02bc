// State-to-photon and console key-to-bus latency, p50 and p99, with the real renderer and console processes and
// headless Chromium (tests/browser/latency_bench.mjs). This program plays the twin at 100 Hz (as flight-dynamics
// does) and reads OperatorCommand on the bus.
//   state-to-photon: the twin state's stamp, read from the code drawn in each frame, to the frame decoded and
//     drawn in the page (one host, one clock). Baseline in the same run: the renderer's own render + HUD + JPEG
//     time per frame (what a zero-cost transport and browser would leave).
//     Each frame's latency is split into its stages from the stamps in the frame header and the page's own:
//     state age when picked, GL render + read-back, HUD + JPEG, hand-off to the WebSocket, WebSocket to the page,
//     decode, draw + code read.
//     Three designs run one after the other with the same twin, console and browser script, so all figures come
//     from the same run on the same load: "before" (frame_trigger timer, stages sequential, the page decoding
//     with createImageBitmap: the renderer and page as they were), "bitmap" (twin_arrival, overlapped stages,
//     the page still on createImageBitmap) and "after" (the same renderer, the page on WebCodecs' ImageDecoder).
//   key-to-bus: the page's keydown of the dead-man to the first OperatorCommand heard on the bus. Baseline in the
//     same run: half the page-to-console WebSocket round trip. Measured in the last design's run.
//   build/bench/bench_latency [--seconds 20] [--presses 30] [--stereo] [--rate 30] [--designs before,bitmap,after]
#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "load_average.hpp"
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

using vdt::bench::load_average;

struct Design {
  std::string name, yaml;
  std::string page_query;  // appended to the console's URL: which decoder the page uses
};

std::vector<std::string> split_list(const std::string& csv) {
  std::vector<std::string> out;
  std::istringstream s(csv);
  for (std::string x; std::getline(s, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

struct Run {
  json browser;
  json status;
};

void print_breakdown(const json& rows) {
  // Columns of each row: state stamp, picked, rendered, encoded, sent (renderer), received, decoded, read (page).
  static const char* names[] = {"state age when picked", "GL render + read-back", "HUD + JPEG", "to the WebSocket",
                                "WebSocket to the page", "page: wait + decode", "page: draw + code read"};
  std::printf("    %-24s %8s %8s %8s\n", "stage", "mean", "p50", "p99");
  for (int k = 0; k < 7; ++k) {
    std::vector<double> v;
    double sum = 0;
    for (const auto& r : rows) {
      const double d = r[k + 1].get<double>() - r[k].get<double>();
      v.push_back(d);
      sum += d;
    }
    std::printf("    %-24s %8.1f %8.1f %8.1f\n", names[k], v.empty() ? std::nan("") : sum / static_cast<double>(v.size()),
                quantile(v, 0.5), quantile(v, 0.99));
  }
}

}  // namespace

int main(int argc, char** argv) {
  int seconds = 20, presses = 30, rate = 30;
  bool stereo = false;
  std::string designs_arg = "before,bitmap,after";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--presses") && i + 1 < argc) presses = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--rate") && i + 1 < argc) rate = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--stereo")) stereo = true;
    else if (!std::strcmp(argv[i], "--designs") && i + 1 < argc) designs_arg = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_latency [--seconds N] [--presses N] [--stereo] [--rate HZ] [--designs before,bitmap,after]\n");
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
  const std::string common = "vr_renderer:\n  rate_hz: " + std::to_string(rate) + "\n  stereo: " + (stereo ? "true" : "false") + "\n";
  std::vector<Design> designs;
  for (const auto& d : split_list(designs_arg)) {
    if (d != "before" && d != "bitmap" && d != "after") {
      std::fprintf(stderr, "--designs: '%s' is not one of before, bitmap, after\n", d.c_str());
      return 64;
    }
    designs.push_back({d, common + (d == "before" ? "  frame_trigger: timer\n  overlap_stages: false\n"
                                                  : "  frame_trigger: twin_arrival\n  overlap_stages: true\n"),
                       d == "after" ? "" : "?decoder=bitmap"});
  }
  if (designs.empty()) {
    std::fprintf(stderr, "--designs: one or more of before, bitmap, after\n");
    return 64;
  }
  std::printf("load average at start %s (1/5/15 min)\n", load_average().c_str());
  std::vector<Run> runs;
  for (std::size_t di = 0; di < designs.size(); ++di) {
    const bool last = di + 1 == designs.size();
    std::ofstream(dir / "vr.yaml") << designs[di].yaml;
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
    {
      std::lock_guard lock(m);
      command_ns.clear();
    }
    const int p = last ? presses : 0;
    const auto r = vdt::testing::run_program(
        VDT_NODE_EXECUTABLE,
        {std::string(VDT_SOURCE_DIR) + "/tests/browser/latency_bench.mjs", "--url", "http://127.0.0.1:" + std::to_string(cport) + "/" + designs[di].page_query,
         "--seconds", std::to_string(seconds), "--presses", std::to_string(p)},
        std::chrono::seconds(seconds + p + 120), {{"CHROMIUM", "/usr/bin/chromium"}});
    const auto status = vdt::testing::run_program("/usr/bin/curl", {"-s", "http://127.0.0.1:" + std::to_string(rport) + "/status.json"});
    console.signal(SIGTERM);
    renderer.signal(SIGTERM);
    console.wait(10s);
    renderer.wait(10s);
    const auto at = r.out.find("RESULT ");
    if (r.exit_code != 0 || at == std::string::npos) {
      std::cerr << "browser half failed (" << r.exit_code << "): " << r.out << r.err;
      std::filesystem::remove_all(dir);
      return r.exit_code == 77 ? 77 : 1;
    }
    Run run;
    run.browser = json::parse(r.out.substr(at + 7));
    run.status = json::parse(status.out.empty() ? "{}" : status.out, nullptr, false);
    if (!run.status.is_object()) run.status = json::object();
    runs.push_back(std::move(run));
    std::printf("  %s: done, load average %s\n", designs[di].name.c_str(), load_average().c_str());
  }
  std::filesystem::remove_all(dir);

  double p50_first = 0;
  for (std::size_t di = 0; di < runs.size(); ++di) {
    const auto& res = runs[di].browser;
    const auto& st = runs[di].status;
    const auto lat = res["latency_ms"].get<std::vector<double>>();
    const double pipeline_ms = st.value("mean_pipeline_ms", std::nan(""));
    std::printf("\n%s (frame_trigger %s, overlap_stages %s, page decoder %s): renderer %s, %s %dx%d at %d Hz target, %.1f fps measured\n",
                designs[di].name.c_str(), st.value("frame_trigger", std::string("?")).c_str(),
                st.value("overlap_stages", false) ? "true" : "false", res.value("decoder", std::string("?")).c_str(),
                st.value("gl", std::string("?")).c_str(),
                stereo ? "stereo" : "mono", st.value("width", 0), st.value("height", 0), rate, st.value("fps", 0.0));
    std::printf("  state-to-photon  p50 %6.1f ms  p99 %6.1f ms  (%zu frames decoded in the page over %d s; frames on twin "
                "arrival %d, on the timer %d)\n",
                quantile(lat, 0.5), quantile(lat, 0.99), lat.size(), seconds, st.value("frames_on_twin_arrival", 0),
                st.value("frames_on_timer", 0));
    std::printf("    renderer pipeline (render+HUD+warp+JPEG) mean %.1f ms; frame period %.1f ms\n", pipeline_ms, 1000.0 / rate);
    if (di == 0) p50_first = quantile(lat, 0.5);
    else std::printf("    p50 against %s: %.2fx\n", designs[0].name.c_str(), quantile(lat, 0.5) / p50_first);
    if (res.contains("breakdown")) print_breakdown(res["breakdown"]);
  }
  const auto& res = runs.back().browser;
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
  std::printf("\nkey-to-bus       p50 %6.1f ms  p99 %6.1f ms  (%zu presses, %s run)\n", quantile(key_to_bus, 0.5),
              quantile(key_to_bus, 0.99), key_to_bus.size(), designs.back().name.c_str());
  std::printf("  baseline: page-to-console WebSocket one way (RTT/2) p50 %.1f ms p99 %.1f ms (%zu pings); p50 ratio %.2fx\n",
              quantile(one_way, 0.5), quantile(one_way, 0.99), one_way.size(), quantile(key_to_bus, 0.5) / quantile(one_way, 0.5));
  std::printf("load average at the end %s\n", load_average().c_str());
  return 0;
}
