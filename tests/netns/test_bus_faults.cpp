// Faults on the bus across the site (LAN profile), each applied with `vdt fault` from the observer host and
// judged from outside the faulty part: what the operator sees (events, health), what the aircraft does (never
// a setpoint made from a stale twin state; Hold within the bounds of the installed d2p-gateway.yaml), what the
// recorder kept, and how long recovery takes (printed, and kept in the test's work directory as
// fault_figures.json for docs/DEPLOYMENT.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "flight.hpp"
#include "vdt/faults/command.hpp"
#include "vdt/faults/fake_clock.hpp"

namespace vdt::netns_test {
namespace {
using namespace std::chrono_literals;

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A number under `key:` in a YAML file (good enough for the flat keys of d2p-gateway.yaml).
double yaml_number(const fs::path& file, const std::string& key) {
  std::ifstream in(file);
  std::regex re("^\\s*" + key + ":\\s*([-0-9.eE+]+)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, re)) return std::stod(m[1]);
  }
  throw std::runtime_error(key + " not found in " + file.string());
}

class BusFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (geteuid() != 0) return;
    base_ = fs::path(VDT_BINARY_DIR) / "netns-test";
    install_to(base_ / "install-faults");
  }
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root (network namespaces)";
    const auto etc = base_ / "install-faults" / "etc" / "vdt";
    stale_s_ = yaml_number(etc / "d2p-gateway.yaml", "stale_threshold_s");
    hold_bound_m_ = yaml_number(etc / "d2p-gateway.yaml", "max_horizontal_lead_m");
  }
  // The twin host's launch file with flight-dynamics under libfaketime (its clock can be jumped).
  fs::path twin_launch_with_fake_clock(const fs::path& work, const faults::FakeClock& clock) {
    std::ifstream in(base_ / "install-faults" / "share" / "vdt" / "hosts" / "lan" / "twin.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    std::string env = "      environment: {";
    bool first = true;
    for (const auto& [k, v] : clock.environment()) {
      env += (first ? "" : ", ") + k + ": \"" + v + "\"";
      first = false;
    }
    env += "}\n";
    const std::string anchor = "      args: [--config, \"{etc}/flight-dynamics.yaml\"]\n";
    text.replace(text.find(anchor), anchor.size(), anchor + env);
    const auto out = work / "twin-fake-clock.yaml";
    std::ofstream(out) << text;
    return out;
  }
  static fs::path base_;
  double stale_s_ = 0.3, hold_bound_m_ = 3.0;
};
fs::path BusFaults::base_;

struct Window {
  int64_t from_ns, to_ns;
};

// Setpoints the gateway sent in a window, and the oldest twin state any of them was made from.
struct SetpointCheck {
  int count = 0;
  double worst_age_s = 0;
};
SetpointCheck setpoints_in(const std::vector<nlohmann::json>& setpoints, Window w) {
  SetpointCheck c;
  for (const auto& s : setpoints) {
    const int64_t t = s.value("stamp_ns", int64_t{0});
    if (t < w.from_ns || t > w.to_ns) continue;
    ++c.count;
    c.worst_age_s = std::max(c.worst_age_s, (t - s.value("twin_stamp_ns", int64_t{0})) * 1e-9);
  }
  return c;
}

// The aircraft's largest horizontal distance from where it was at the window's start.
double drift_in(const std::vector<nlohmann::json>& physical, Window w) {
  std::optional<std::pair<double, double>> start;
  double worst = 0;
  for (const auto& p : physical) {
    const int64_t t = p.value("stamp_ns", int64_t{0});
    if (t < w.from_ns || t > w.to_ns) continue;
    const double x = p["position_ned_m"]["x"].get<double>(), y = p["position_ned_m"]["y"].get<double>();
    if (!start) start = {x, y};
    worst = std::max(worst, std::hypot(x - start->first, y - start->second));
  }
  return worst;
}

std::set<std::string> event_codes_in(const std::vector<nlohmann::json>& events, Window w) {
  std::set<std::string> codes;
  for (const auto& e : events) {
    const int64_t t = e.value("stamp_ns", int64_t{0});
    if (t >= w.from_ns && t <= w.to_ns) codes.insert(e.value("code", ""));
  }
  return codes;
}

int32_t pid_of(const Observer& obs, const std::string& service) {
  int32_t pid = 0;
  for (const auto& h : obs.health())
    if (h.value("service", "") == service) pid = h.value("pid", 0);
  return pid;
}

TEST_F(BusFaults, EachFaultIsSurvivedAndMeasured) {
  const std::string lab = "vdtfl";
  nlohmann::json figures = nlohmann::json::object();
  {
    Site site(lab, base_ / "faults", base_ / "install-faults", "lan");
    faults::FakeClock clock(site.work_dir() / "twin-clock");
    Observer obs(site);
    // The twin host from a copy of its installed launch file with flight-dynamics under libfaketime.
    site.launch_file("twin", twin_launch_with_fake_clock(site.work_dir(), clock));
    site.launch("gateway");
    Operator op(site);
    auto setpoints_file = site.work_dir() / "observer-setpoint.log";
    site.start("observer", "observer-setpoint", "vdt", {"echo", "vdt/d2p/control_setpoint"}, site.observer_profile());

    // Up and hovering at 5 m, engaged.
    ASSERT_TRUE(wait_for([&] { auto l = obs.last_link(); return l && l->value("link_up", false); }, 90s)) << site.all_logs();
    auto engage = [&] {
      for (int i = 0; i < 3; ++i) {
        op.engage();
        if (wait_for([&] { auto l = obs.last_link(); return l && l->value("engagement", "") == "ENGAGEMENT_ENGAGED"; }, 10s))
          return true;
      }
      return false;
    };
    ASSERT_TRUE(engage()) << site.all_logs();
    op.command(R"("kind":"COMMAND_KIND_TAKEOFF","takeoff_altitude_m":5)", 3);
    ASSERT_TRUE(wait_for([&] { auto p = obs.last_physical(); return p && -(*p)["position_ned_m"]["z"].get<double>() > 4.0; }, 25s));
    std::this_thread::sleep_for(3s);

    // Runs `vdt fault ARGS --json` from the observer host; the outcome and the window it covered.
    auto fault = [&](const std::string& name, std::vector<std::string> args) {
      args.insert(args.begin(), "fault");
      args.push_back("--json");
      const int64_t from = wall_ns();
      auto [rc, out] = site.vdt("observer", args);
      const int64_t to = wall_ns();
      nlohmann::json j = nlohmann::json::parse(out.substr(out.find('{')), nullptr, false);
      EXPECT_FALSE(j.is_discarded()) << name << ": " << out;
      if (j.is_discarded()) j = nlohmann::json::object();
      j["exit_code"] = rc;
      std::this_thread::sleep_for(1s);  // the observer's files catch up
      const Window w{from, to};
      const auto sp = setpoints_in(read_json_lines(setpoints_file), w);
      j["setpoints_during"] = sp.count;
      j["worst_setpoint_twin_age_s"] = sp.worst_age_s;
      j["aircraft_drift_m"] = drift_in(obs.physical(), w);
      const auto codes = event_codes_in(obs.events(), w);
      j["events"] = codes;
      figures[name] = j;
      std::cout << name << ": " << j.dump() << std::endl;
      // Never a setpoint made from a stale twin state; the aircraft holds within the gateway's bound.
      EXPECT_LE(sp.worst_age_s, stale_s_ + 0.05) << name << " " << j.dump();
      EXPECT_LE(j["aircraft_drift_m"].get<double>(), hold_bound_m_) << name << " " << j.dump();
      return std::make_pair(j, codes);
    };
    auto reengage = [&](const std::string& after) {
      if (obs.last_link()->value("engagement", "") != "ENGAGEMENT_ENGAGED") {
        const auto t0 = std::chrono::steady_clock::now();
        EXPECT_TRUE(engage()) << "re-ENGAGE after " << after << "\n" << site.all_logs();
        figures[after]["reengaged_after_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      op.command(R"("kind":"COMMAND_KIND_HOLD")", 3);
      std::this_thread::sleep_for(2s);
    };

    {  // The twin host cut off: the gateway's twin states go stale, it commands Hold; heals by itself.
      auto [j, codes] = fault("partition_twin_host", {"partition", "--netns", site.lab().host("twin").name(), "--duration", "4"});
      EXPECT_TRUE(j.value("recovered", false)) << j.dump();
      EXPECT_TRUE(codes.count("safety.stop")) << "the operator is told the gateway held the aircraft: " << j.dump();
      reengage("partition_twin_host");
    }
    {  // 20 % random loss each way on the gateway host for 10 s.
      auto [j, codes] = fault("loss_20pct_gateway_host", {"loss", "--netns", site.lab().host("gateway").name(),
                                                           "--probability", "0.2", "--duration", "10"});
      EXPECT_TRUE(j.value("recovered", false)) << j.dump();
      reengage("loss_20pct_gateway_host");
    }
    {  // Bursts: 500 ms of total loss every 2 s (longer than the 300 ms staleness threshold).
      auto [j, codes] = fault("burst_500ms_every_2s_gateway_host", {"burst", "--netns", site.lab().host("gateway").name(),
                                                                     "--burst-ms", "500", "--period-ms", "2000", "--duration", "8"});
      EXPECT_TRUE(j.value("recovered", false)) << j.dump();
      reengage("burst_500ms_every_2s_gateway_host");
    }
    {  // flight-dynamics frozen (SIGSTOP) for 4 s, beyond its 1 s liveliness lease, then SIGCONT.
      const int32_t pid = pid_of(obs, "flight-dynamics");
      ASSERT_GT(pid, 0);
      auto [j, codes] = fault("freeze_flight_dynamics_4s", {"freeze", "--pid", std::to_string(pid), "--duration", "4"});
      EXPECT_TRUE(j.value("recovered", false)) << j.dump();
      auto silent = j.value("silent_during", std::vector<std::string>{});
      EXPECT_NE(std::find(silent.begin(), silent.end(), "flight-dynamics"), silent.end()) << j.dump();
      EXPECT_TRUE(codes.count("safety.stop")) << j.dump();
      EXPECT_EQ(pid_of(obs, "flight-dynamics"), pid) << "the same process carries on";
      reengage("freeze_flight_dynamics_4s");
    }
    {  // flight-dynamics crashes (SIGKILL): the twin host's launcher restarts it and says so.
      const int32_t pid = pid_of(obs, "flight-dynamics");
      auto [j, codes] = fault("crash_flight_dynamics", {"kill", "--pid", std::to_string(pid)});
      EXPECT_TRUE(j.value("recovered", false)) << j.dump();
      EXPECT_TRUE(wait_for([&] { return pid_of(obs, "flight-dynamics") != pid; }, 20s));
      const auto all = event_codes_in(obs.events(), {0, wall_ns()});
      EXPECT_TRUE(all.count("launch.crashed")) << "the launcher reports the crash on the event topic";
      EXPECT_TRUE(all.count("launch.restarted"));
      reengage("crash_flight_dynamics");
    }
    {  // d2p-gateway crashes: the aircraft loses its setpoints (PX4's offboard loss: Hold); restarted, re-engaged.
      const int32_t pid = pid_of(obs, "d2p-gateway");
      ASSERT_GT(pid, 0);
      auto [j, codes] = fault("crash_d2p_gateway", {"kill", "--pid", std::to_string(pid)});
      EXPECT_TRUE(j.value("recovered", false)) << j.dump();
      EXPECT_TRUE(wait_for([&] { return pid_of(obs, "d2p-gateway") != pid; }, 20s));
      reengage("crash_d2p_gateway");
    }
    {  // The twin host's clock jumps 10 s back (libfaketime on flight-dynamics): its states look 10 s old to
       // the gateway, which holds rather than fly them; the clock set right again, the operator re-engages.
      auto [j, codes] = fault("clock_jump_back_10s_twin", {"clock", "--control-file", (site.work_dir() / "twin-clock").string(),
                                                           "--offset", "-10", "--duration", "5", "--no-watch"});
      EXPECT_TRUE(codes.count("safety.stop")) << j.dump();
      reengage("clock_jump_back_10s_twin");
    }
    {  // ...and 10 s forward, left there (setting it right again would be a 10 s backward jump): the gateway
       // also times arrivals on its own steady clock, so a twin clock ahead of its own is not mistaken for fresh
       // data forever, and it flies on.
      auto [j, codes] = fault("clock_jump_forward_10s_twin", {"clock", "--control-file", (site.work_dir() / "twin-clock").string(),
                                                              "--offset", "10", "--duration", "0", "--no-watch"});
      std::this_thread::sleep_for(5s);
      const bool engaged = obs.last_link()->value("engagement", "") == "ENGAGEMENT_ENGAGED";
      figures["clock_jump_forward_10s_twin"]["engaged_5s_later"] = engaged;
      EXPECT_FALSE(codes.count("safety.stop")) << j.dump();
    }
    op.command(R"("kind":"COMMAND_KIND_LAND")", 3);
    wait_for([&] { auto p = obs.last_physical(); return p && p->value("landed_state", "") == "LANDED_STATE_ON_GROUND"; }, 30s);
    op.engage("ENGAGEMENT_ACTION_DISENGAGE_LAND");
    std::this_thread::sleep_for(1s);
    for (const auto& [h, rc] : site.stop_launchers())
      EXPECT_EQ(rc, 0) << h << "\n" << site.log_tail(site.work_dir() / (h + "-launch.log"));
    // What the recorder kept: a recording of the whole run.
    uintmax_t recorded = 0;
    for (const auto& e : fs::directory_iterator(site.work_dir() / "twin" / "recordings"))
      if (e.path().extension() == ".mcap") recorded += e.file_size();
    figures["recorded_bytes"] = recorded;
    EXPECT_GT(recorded, 100'000u);
    std::ofstream(site.work_dir().parent_path() / "fault_figures.json") << figures.dump(2);
  }
  EXPECT_TRUE(faults::namespaces_with_prefix(lab).empty());
}

}  // namespace
}  // namespace vdt::netns_test

namespace vdt::netns_test {
namespace {

// The pids of the processes in namespace `netns` whose command line contains `needle` (ours: the lab's).
std::vector<pid_t> pids_in(const std::string& netns, const std::string& needle) {
  std::vector<pid_t> out;
  std::istringstream pids(faults::run_command({"ip", "netns", "pids", netns}).output);
  for (std::string p; pids >> p;) {
    std::ifstream in("/proc/" + p + "/cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find(needle) != std::string::npos) out.push_back(std::stoi(p));
  }
  return out;
}

// The discovery servers killed (SIGKILL): with one of the two down a newcomer still discovers; with both down
// what matched keeps flowing; the launchers restart them and say so.
TEST_F(BusFaults, DiscoveryServersKilledAndRestarted) {
  const std::string lab = "vdtds";
  nlohmann::json figures;
  {
    Site site(lab, base_ / "ds-faults", base_ / "install-faults", "ds");
    Observer obs(site, true);
    site.launch("operator");
    site.launch("twin");
    ASSERT_TRUE(wait_for([&] { return obs.twin().size() > 100; }, 90s)) << site.all_logs();
    const auto s0 = pids_in(site.lab().host("twin").name(), "vdt.ds.server0");
    const auto s1 = pids_in(site.lab().host("operator").name(), "vdt.ds.server1");
    ASSERT_EQ(s0.size(), 1u);
    ASSERT_EQ(s1.size(), 1u);
    // Server 0 killed alone: server 1 (the BACKUP) serves, and a newcomer on the observer host finds the twin.
    ::kill(s0[0], SIGKILL);
    {
      const auto t0 = std::chrono::steady_clock::now();
      auto [rc, out] = site.vdt("observer", {"echo", "vdt/twin/vehicle_state", "-n", "1", "-t", "20"});
      figures["one_server_killed_newcomer_first_sample_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      EXPECT_EQ(rc, 0) << "with one of two servers down a newcomer must still discover: " << out;
    }
    EXPECT_TRUE(wait_for([&] { return pids_in(site.lab().host("twin").name(), "vdt.ds.server0").size() == 1; }, 15s));
    std::this_thread::sleep_for(3s);
    // Both killed at once: what matched before keeps delivering the 100 Hz twin.
    const auto s0b = pids_in(site.lab().host("twin").name(), "vdt.ds.server0");
    ASSERT_EQ(s0b.size(), 1u);
    const size_t before = obs.twin().size();
    ::kill(s0b[0], SIGKILL);
    ::kill(s1[0], SIGKILL);
    const auto killed = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(2s);
    const size_t during = obs.twin().size() - before;
    figures["both_killed_twin_samples_in_2s"] = during;
    EXPECT_GT(during, 100u);
    // The launchers restart both (1 s backoff).
    EXPECT_TRUE(wait_for([&] {
      return pids_in(site.lab().host("twin").name(), "vdt.ds.server0").size() == 1 &&
             pids_in(site.lab().host("operator").name(), "vdt.ds.server1").size() == 1;
    }, 15s));
    // A newcomer after both restarted: measured, not required (Fast DDS 2.9.1: the restarted servers may not
    // learn the old clients' endpoints again; see docs/DEPLOYMENT.md).
    auto [rc, out] = site.vdt("observer", {"echo", "vdt/twin/vehicle_state", "-n", "1", "-t", "30"});
    figures["both_killed_newcomer_discovered"] = rc == 0;
    figures["both_killed_newcomer_first_sample_after_kill_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
    std::this_thread::sleep_for(1s);
    int crashed = 0;
    for (const auto& e : obs.events())
      if (e.value("code", "") == "launch.crashed" && e.value("text", "").find("discovery-server") != std::string::npos) ++crashed;
    EXPECT_EQ(crashed, 3) << "the launchers report each crash of their server";
    std::cout << "discovery servers killed: " << figures.dump() << std::endl;
    for (const auto& [h, rc2] : site.stop_launchers()) EXPECT_EQ(rc2, 0) << h;
    std::ofstream(site.work_dir().parent_path() / "ds_fault_figures.json") << figures.dump(2);
  }
  EXPECT_TRUE(faults::namespaces_with_prefix(lab).empty());
}

}  // namespace
}  // namespace vdt::netns_test
