// The cost of DDS Security on the bus, measured in one run against the plain bus:
//  1. round-trip latency and CPU per round trip of a VehicleState ping-pong between two processes (this
//     program and a child started with --pong), for: no security; authentication + access control only
//     (governance: nothing encrypted); + payload encryption (data_protection ENCRYPT); + submessage
//     encryption (metadata, discovery and liveliness ENCRYPT as well). The PKI comes from deploy/pki/make-pki.sh.
//     Configurations alternate in batches so that machine noise falls on all alike.
//  2. the time 10 participants (10 processes) take to discover each other, with simple discovery (unicast
//     peers on loopback, the vdt.localhost way) and with a Fast DDS discovery server (fast-discovery-server).
// Printed as figures beside the plain baseline, with ratios. Loopback only.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vdt/app/stop_signal.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"

extern char** environ;

namespace {
namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr bus::Topic<msg::VehicleState> kPing{"vdt/bench/ping", bus::kStreamQos, ""};
constexpr bus::Topic<msg::VehicleState> kPong{"vdt/bench/pong", bus::kStreamQos, ""};
constexpr bus::Topic<msg::VehicleState> kDisc{"vdt/bench/discovery", bus::kStreamQos, ""};

const fs::path kWork = fs::path(VDT_BINARY_DIR) / "bench-bus-security";

std::string self_exe() { return fs::read_symlink("/proc/self/exe").string(); }

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ) != 0) throw std::runtime_error("cannot spawn " + args[0]);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  return pid;
}

int reap(pid_t pid, int sig) {
  if (sig) kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// CPU seconds (user + system) of a process so far, from /proc.
double cpu_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto close = s.rfind(')');
  std::istringstream rest(s.substr(close + 2));
  std::string f;
  std::vector<std::string> fields;
  while (rest >> f) fields.push_back(f);
  // fields[0] is state (field 3); utime is field 14, stime 15.
  return (std::stod(fields[11]) + std::stod(fields[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

bus::ParticipantOptions options(const std::string& name, int domain, const std::string& profile, const fs::path& file) {
  bus::ParticipantOptions o;
  o.name = name;
  o.domain_id = domain;
  o.profile = profile;
  o.profiles_file = file;
  return o;
}

int run_pong(int domain, const std::string& profile, const fs::path& file) {
  vdt::app::StopSignal stop;
  bus::Participant p(options("bench-pong", domain, profile, file));
  bus::Writer<msg::VehicleState> out(p, kPong);
  bus::Reader<msg::VehicleState> in(p, kPing, [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
    if (m.valid_data) out.write(s);
  });
  while (!stop.wait_for(1s)) {
  }
  return 0;
}

int run_member(int domain, const std::string& profile, const fs::path& file, int64_t start_ns, int members) {
  bus::Participant p(options("bench-member", domain, profile, file));
  bus::Writer<msg::VehicleState> w(p, kDisc);
  bus::Reader<msg::VehicleState> r(p, kDisc, [](const msg::VehicleState&, const bus::SampleMeta&) {});
  const bool ok = r.wait_for_writers(static_cast<size_t>(members), 60s) && w.wait_for_readers(static_cast<size_t>(members), 60s);
  const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::printf("matched_after_ms %.1f %s\n", (now - start_ns) * 1e-6, ok ? "ok" : "timeout");
  std::fflush(stdout);
  std::this_thread::sleep_for(1s);  // stay until the others are done too
  return ok ? 0 : 1;
}

struct Stats {
  std::vector<double> rtt_us;
  double cpu_s = 0;
  size_t trips = 0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

// One batch of round trips on a configuration: a fresh pong process and a fresh participant here.
void batch(const std::string& name, int domain, const std::string& ping_profile, const std::string& pong_profile,
           const fs::path& file, int trips, Stats& stats) {
  const pid_t pong = spawn({self_exe(), "--pong", std::to_string(domain), pong_profile, file.string()}, kWork / ("pong-" + name + ".log"));
  {
    bus::Participant p(options("bench-ping", domain, ping_profile, file));
    bus::Writer<msg::VehicleState> out(p, kPing);
    std::mutex m;
    std::condition_variable cv;
    int64_t got = -1;
    bus::Reader<msg::VehicleState> in(p, kPong, [&](const msg::VehicleState& s, const bus::SampleMeta& meta) {
      if (!meta.valid_data) return;
      std::lock_guard lock(m);
      got = s.stamp_ns();
      cv.notify_all();
    });
    if (!in.wait_for_writers(1, 30s) || !out.wait_for_readers(1, 30s))
      throw std::runtime_error(name + ": ping and pong did not match within 30 s (see " + (kWork / ("pong-" + name + ".log")).string() + ")");
    msg::VehicleState s;
    s.vehicle_id("bench");
    auto trip = [&](int64_t id) {
      const auto t0 = Clock::now();
      s.stamp_ns(id);
      std::unique_lock lock(m);
      out.write(s);
      if (!cv.wait_for(lock, 2s, [&] { return got == id; })) return -1.0;
      return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    };
    for (int i = 0; i < 50; ++i) trip(-1 - i);  // warm-up (keys, buffers)
    rusage r0{};
    getrusage(RUSAGE_SELF, &r0);
    const double pong0 = cpu_of(pong);
    for (int i = 0; i < trips; ++i) {
      const double us = trip(i + 1);
      if (us >= 0) stats.rtt_us.push_back(us);
    }
    rusage r1{};
    getrusage(RUSAGE_SELF, &r1);
    auto secs = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
    stats.cpu_s += secs(r1.ru_utime) - secs(r0.ru_utime) + secs(r1.ru_stime) - secs(r0.ru_stime) + cpu_of(pong) - pong0;
    stats.trips += static_cast<size_t>(trips);
  }
  reap(pong, SIGTERM);
}

// The secure profiles file for the four configurations, from the one make-pki.sh wrote (governance.p7s
// replaced per configuration); "plain" profiles are the same transport without security.
fs::path write_profiles(const fs::path& pki) {
  std::ifstream in(pki / "secure_profiles.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto first = xml.find("<participant ");
  const auto end = xml.rfind("</profiles>");
  const std::string header = xml.substr(0, first), participants = xml.substr(first, end - first);
  std::string out = header;
  for (const std::string kind : {"auth", "payload", "submessage"}) {
    std::string block = participants;
    for (size_t at; (at = block.find("profile_name=\"vdt.secure.")) != std::string::npos;)
      block.replace(at, std::string("profile_name=\"vdt.secure.").size(), "profile_name=\"" + kind + ".");
    for (size_t at = 0; (at = block.find("governance.p7s", at)) != std::string::npos; at += 10)
      block.replace(at, std::string("governance.p7s").size(), "governance_" + kind + ".p7s");
    out += block;
  }
  // Plain: the transport of the first profile without its properties.
  const auto rtps = participants.find("<rtps>");
  const auto props = participants.find("<propertiesPolicy>");
  const std::string transport = participants.substr(rtps, props - rtps);
  for (const std::string who : {"bench-ping.bench", "bench-pong.bench"})
    out += "<participant profile_name=\"plain." + who + "\">" + transport + "</rtps></participant>\n";
  out += "</profiles>\n</dds>\n";
  const auto file = kWork / "bench_profiles.xml";
  std::ofstream(file) << out;
  return file;
}

fs::path write_ds_profiles(uint16_t port) {
  std::ostringstream x;
  x << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
<transport_descriptors><transport_descriptor><transport_id>lo</transport_id><type>UDPv4</type>
<interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList></transport_descriptor></transport_descriptors>
<participant profile_name="ds.client"><rtps><useBuiltinTransports>false</useBuiltinTransports>
<userTransports><transport_id>lo</transport_id></userTransports><builtin><discovery_config>
<discoveryProtocol>CLIENT</discoveryProtocol><discoveryServersList>
<RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41"><metatrafficUnicastLocatorList><locator><udpv4>
<address>127.0.0.1</address><port>)" << port << R"(</port></udpv4></locator></metatrafficUnicastLocatorList></RemoteServer>
</discoveryServersList></discovery_config>
<metatrafficUnicastLocatorList><locator><udpv4><address>127.0.0.1</address></udpv4></locator></metatrafficUnicastLocatorList>
</builtin></rtps></participant></profiles></dds>
)";
  const auto file = kWork / "bench_ds_profiles.xml";
  std::ofstream(file) << x.str();
  return file;
}

// Starts `members` processes at once; the slowest one's time to match every other (ms).
double discovery_round(int domain, const std::string& profile, const fs::path& file, int members, int round) {
  const int64_t start = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::vector<pid_t> pids;
  for (int i = 0; i < members; ++i)
    pids.push_back(spawn({self_exe(), "--member", std::to_string(domain), profile, file.string(), std::to_string(start),
                          std::to_string(members)},
                         kWork / ("member-" + profile + "-" + std::to_string(round) + "-" + std::to_string(i) + ".log")));
  double worst = 0;
  for (int i = 0; i < members; ++i) {
    const int rc = reap(pids[static_cast<size_t>(i)], 0);
    std::ifstream in(kWork / ("member-" + profile + "-" + std::to_string(round) + "-" + std::to_string(i) + ".log"));
    std::string word, status;
    double ms = -1;
    while (in >> word)
      if (word == "matched_after_ms") in >> ms >> status;
    if (rc != 0 || ms < 0) throw std::runtime_error("discovery member " + std::to_string(i) + " (" + profile + ") failed");
    worst = std::max(worst, ms);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> a(argv, argv + argc);
    if (a.size() == 5 && a[1] == "--pong") return run_pong(std::stoi(a[2]), a[3], a[4]);
    if (a.size() == 7 && a[1] == "--member") return run_member(std::stoi(a[2]), a[3], a[4], std::stoll(a[5]), std::stoi(a[6]));
    int trips = 2000;
    if (a.size() == 3 && a[1] == "--trips") trips = std::stoi(a[2]);
    const char* d = std::getenv("VDT_DOMAIN_ID");
    const int domain = d ? std::atoi(d) : 91;
    fs::remove_all(kWork);
    fs::create_directories(kWork);
    const auto pki = kWork / "pki";
    const std::string script = std::string(VDT_SOURCE_DIR) + "/deploy/pki/make-pki.sh";
    const std::string here = std::string(VDT_SOURCE_DIR) + "/bench/bus_security/";
    const std::string cmd = script + " " + pki.string() + " --transport localhost --identities " + here +
                            "bench_identities.txt --grants " + here + "bench_grants.txt > " + (kWork / "pki.log").string() + " 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make-pki.sh failed: " + (kWork / "pki.log").string());
    const auto file = write_profiles(pki);

    const std::vector<std::string> configs{"plain", "auth", "payload", "submessage"};
    std::map<std::string, Stats> stats;
    const int batches = 4;
    std::printf("bench_bus_security: %d round trips per configuration in %d batches, VehicleState (%zu bytes), loopback UDP\n",
                trips, batches, sizeof(msg::VehicleState));
    for (int b = 0; b < batches; ++b)
      for (const auto& c : configs)
        batch(c, domain, c + ".bench-ping.bench", c + ".bench-pong.bench", file, trips / batches, stats[c]);
    const double base_med = percentile(stats["plain"].rtt_us, 0.5) / 2;
    const double base_cpu = stats["plain"].cpu_s / static_cast<double>(stats["plain"].trips) * 1e6;
    std::printf("%-12s %14s %14s %14s %18s %10s %10s\n", "security", "one-way p50 us", "one-way p90 us", "one-way p99 us",
                "CPU us/round trip", "p50 ratio", "CPU ratio");
    for (const auto& c : configs) {
      const auto& s = stats[c];
      const double med = percentile(s.rtt_us, 0.5) / 2;
      const double cpu = s.cpu_s / static_cast<double>(s.trips) * 1e6;
      std::printf("%-12s %14.1f %14.1f %14.1f %18.1f %10.2f %10.2f\n", c.c_str(), med, percentile(s.rtt_us, 0.9) / 2,
                  percentile(s.rtt_us, 0.99) / 2, cpu, med / base_med, cpu / base_cpu);
    }

    // Discovery of 10 participants: simple (the bus's own loopback profile) against a discovery server.
    const int members = 10, rounds = 3;
    const uint16_t port = static_cast<uint16_t>(20000 + (getpid() % 20000));
    const auto ds_file = write_ds_profiles(port);
    const pid_t server = spawn({"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port)},
                               kWork / "discovery-server.log");
    std::this_thread::sleep_for(1s);
    std::vector<double> simple, ds;
    const fs::path default_file = bus::default_profiles_file();
    for (int r = 0; r < rounds; ++r) {
      simple.push_back(discovery_round(domain, "vdt.localhost", default_file, members, r));
      ds.push_back(discovery_round(domain + 1, "ds.client", ds_file, members, r));
    }
    reap(server, SIGINT);  // 2.9.1's server stops cleanly only on SIGINT
    const double s_med = percentile(simple, 0.5), d_med = percentile(ds, 0.5);
    std::printf("discovery of %d participants (slowest to match all, median of %d rounds): simple %.0f ms, discovery server "
                "%.0f ms, ratio %.2f\n", members, rounds, s_med, d_med, d_med / s_med);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_bus_security: %s\n", e.what());
    return 1;
  }
}
