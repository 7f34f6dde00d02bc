// The services on four hosts (network namespaces on one bridge, addresses only inside them), run from an
// installation by vdt-launch with the installed launch files: twin (flight-dynamics, aerodb-service, recorder),
// gateway (d2p-gateway with vehicle-sim as the aircraft), operator (commands by `vdt pub`), observer (`vdt`).
// The square is flown across them, on the LAN profile (with MAVLink 2 signing on the gateway host's radio link),
// on the Discovery Server profile and with DDS Security (every participant its own certificate and
// least-privilege permissions), and judged from the observer host.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "flight.hpp"
#include "vdt/faults/command.hpp"

namespace vdt::netns_test {
namespace {

class Multihost : public ::testing::TestWithParam<std::string> {};

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string replaced(std::string text, const std::string& what, const std::string& with, const fs::path& where) {
  const auto at = text.find(what);
  if (at == std::string::npos) throw std::runtime_error(where.string() + " no longer holds '" + what + "'");
  return text.replace(at, what.size(), with);
}

// The gateway host with MAVLink 2 signing on its radio link, as a site would set it up: a key made by the
// installed `vdt signing keygen` beside the installed configs, the aircraft (vehicle-sim) requiring it, the
// gateway signing with it. The installed files are left as they are: copies of the two configs and of the
// host's launch file point to the key. Returns the launch file to start the host with.
fs::path signed_gateway_host(const fs::path& prefix, const fs::path& work) {
  const fs::path etc = prefix / "etc" / "vdt";
  const fs::path key = etc / "kp2-1.key";
  fs::remove(key);
  faults::must_run({(prefix / "bin" / "vdt").string(), "signing", "keygen", key.string()});
  const fs::path sim = etc / "vehicle-sim.yaml", gateway = etc / "d2p-gateway.yaml";
  write_text(etc / "vehicle-sim.signed.yaml",
             replaced(read_text(sim), "    mode: off ", "    key_file: kp2-1.key\n    mode: required ", sim));
  write_text(etc / "d2p-gateway.signed.yaml",
             replaced(read_text(gateway), "  # signing:\n  #   key_file: /etc/vdt/d2p-signing.key",
                      "  signing:\n    key_file: kp2-1.key", gateway));
  const fs::path installed = prefix / "share" / "vdt" / "hosts" / "lan" / "gateway.yaml";
  std::string launch = read_text(installed);
  launch = replaced(launch, "{etc}/vehicle-sim.yaml", "{etc}/vehicle-sim.signed.yaml", installed);
  launch = replaced(launch, "{etc}/d2p-gateway.yaml", "{etc}/d2p-gateway.signed.yaml", installed);
  fs::create_directories(work);
  write_text(work / "gateway-signed.yaml", launch);
  return work / "gateway-signed.yaml";
}

// The line of a service's log under `dir` that holds `event` (empty if none).
std::string log_line_with(const fs::path& dir, const std::string& event) {
  if (!fs::exists(dir)) return "";
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path());
    for (std::string line; std::getline(in, line);)
      if (line.find(event) != std::string::npos) return line;
  }
  return "";
}

TEST_P(Multihost, FliesTheSquareAcrossFourHosts) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root (network namespaces)";
  const std::string mode = GetParam();
  const fs::path base = fs::path(VDT_BINARY_DIR) / "netns-test";
  const fs::path prefix = base / "install-multihost";  // each test binary its own installation
  ASSERT_NO_THROW(install_to(prefix));
  ASSERT_TRUE(fs::exists(prefix / "share" / "vdt" / "hosts" / mode / "twin.yaml"));
  const std::string lab = "vdtmh";
  if (mode == "secure") {
    // The site's PKI by the installed script: a certificate and permissions per service and host.
    fs::remove_all(prefix / "etc" / "vdt" / "pki");
    ASSERT_NO_THROW(faults::must_run({(prefix / "share" / "vdt" / "pki" / "make-pki.sh").string(),
                                      (prefix / "etc" / "vdt" / "pki").string(), "--transport", "site"}));
  }
  // The LAN profile flies with MAVLink 2 signing on the gateway host's radio link.
  const fs::path gateway_launch = mode == "lan" ? signed_gateway_host(prefix, base / "multihost-lan-signing") : fs::path();
  {
    Site site(lab, base / ("multihost-" + mode), prefix, mode);
    Observer observer(site);
    if (mode == "ds") site.launch("operator");  // discovery server 1 (BACKUP)
    site.launch("twin");
    if (gateway_launch.empty()) {
      site.launch("gateway");
    } else {
      site.launch_file("gateway", gateway_launch);
    }
    Operator op(site);
    const auto r = fly_square(site, observer, op);
    SCOPED_TRACE(r.log);
    std::cout << "square on " << mode << ": engaged " << r.engaged << ", max altitude " << r.max_altitude_m
              << " m, max north " << r.max_north_m << " m, max east " << r.max_east_m << " m, end " << r.end_distance_from_start_m
              << " m from the start, max sync error " << r.max_sync_error_m << " m, min setpoint rate "
              << r.min_setpoint_rate_hz << " Hz, landed " << r.landed << std::endl;
    ASSERT_TRUE(r.engaged) << r.log << site.all_logs();
    // The operator's square, flown by the aircraft behind the gateway host (3 m/s for 8 s each way).
    EXPECT_GT(r.max_altitude_m, 4.0);
    EXPECT_GT(r.max_north_m, 15.0);
    EXPECT_GT(r.max_east_m, 15.0);
    EXPECT_LT(r.end_distance_from_start_m, 8.0);
    EXPECT_TRUE(r.landed);
    // The gateway streamed at its 30 Hz and the aircraft kept with the twin across the hosts.
    EXPECT_GT(r.min_setpoint_rate_hz, 25.0);
    EXPECT_LT(r.max_sync_error_m, 4.5);

    if (!gateway_launch.empty()) {
      // The aircraft required signed frames, so the square above was flown signed.
      const std::string ready = log_line_with(site.work_dir() / "gateway", "vehicle_sim.ready");
      EXPECT_TRUE(ready.find("signing=required") != std::string::npos ||
                  ready.find("\"signing\":\"required\"") != std::string::npos)
          << "vehicle-sim did not require signing: " << ready;
    }

    // Every service of every host is seen from the observer host.
    auto health = observer.health();
    std::set<std::string> services;
    for (const auto& h : health) services.insert(h.value("service", ""));
    for (const char* s : {"flight-dynamics", "aerodb-service", "recorder", "d2p-gateway", "vdt-launch"})
      EXPECT_TRUE(services.count(s)) << s << " never reported health to the observer host";

    // The launchers stop their services in reverse order, cleanly.
    const auto codes = site.stop_launchers();
    for (const auto& [host, rc] : codes) EXPECT_EQ(rc, 0) << host << "\n" << site.log_tail(site.work_dir() / (host + "-launch.log"));
    // The recorder on the twin host kept the flight, read back by the installed `vdt report`: a file closed
    // cleanly, the twin's and the aircraft's states across the flight (the aircraft's ending on the ground),
    // the setpoints the gateway host sent, and its own count of what it could not record.
    fs::path recording;
    if (fs::exists(site.work_dir() / "twin" / "recordings"))
      for (const auto& e : fs::directory_iterator(site.work_dir() / "twin" / "recordings"))
        if (e.path().extension() == ".mcap" && (recording.empty() || e.file_size() > fs::file_size(recording)))
          recording = e.path();
    ASSERT_FALSE(recording.empty()) << "no recording on the twin host";
    const fs::path report_dir = site.work_dir() / "report";
    ASSERT_NO_THROW(faults::must_run({(prefix / "bin" / "vdt").string(), "report", recording.string(), "--out",
                                      report_dir.string()}));
    std::ifstream summary_file(report_dir / "summary.json");
    const auto report = nlohmann::json::parse(summary_file);
    EXPECT_TRUE(report.value("clean_stop", false)) << report.dump(2);
    std::map<std::string, nlohmann::json> tracks;
    for (const auto& t : report["vehicle_tracks"]) tracks[t.value("source", "")] = t;
    ASSERT_TRUE(tracks.count("twin") && tracks.count("physical")) << report.dump(2);
    EXPECT_GT(tracks["twin"].value("samples", 0), 3000) << "30 s and more of the twin at 100 Hz";
    EXPECT_GT(tracks["physical"].value("samples", 0), 300) << "the aircraft's telemetry across the flight";
    EXPECT_EQ(tracks["physical"]["last"].value("landed_state", ""), "LANDED_STATE_ON_GROUND") << report.dump(2);
    EXPECT_GT(report["topics"]["vdt/d2p/control_setpoint"].value("messages", 0), 600) << report.dump(2);
    const auto& summary = report["metadata"]["vdt.recorder.summary"];
    EXPECT_TRUE(summary.contains("total.lost") && summary.contains("total.overflow")) << summary.dump(2);
    std::cout << "recorded on " << mode << ": " << tracks["twin"].value("samples", 0) << " twin and "
              << tracks["physical"].value("samples", 0) << " aircraft states, "
              << report["topics"]["vdt/d2p/control_setpoint"].value("messages", 0) << " setpoints, lost "
              << summary.value("total.lost", "?") << ", overflow " << summary.value("total.overflow", "?") << std::endl;
  }
  EXPECT_TRUE(faults::namespaces_with_prefix(lab).empty()) << "namespaces left behind";
}

INSTANTIATE_TEST_SUITE_P(Profiles, Multihost, ::testing::Values("lan", "ds", "secure"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace vdt::netns_test
