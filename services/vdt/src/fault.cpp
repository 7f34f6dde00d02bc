// vdt fault: faults on the bus for a test team, by hand (libs/faults does the work):
//   vdt fault partition --netns NS [--duration S]         every packet on NS's site interface dropped, then healed
//   vdt fault loss --netns NS --probability P [--duration S]   random loss in and out (iptables statistic)
//   vdt fault burst --netns NS --burst-ms B --period-ms T [--duration S]   everything dropped B ms every T ms
//   vdt fault bus-loss [--netns NS] --probability P [--duration S]   random loss of this domain's RTPS packets
//                                                       arriving on loopback (the services of one host)
//   vdt fault freeze --pid PID [--duration S]            SIGSTOP, then SIGCONT
//   vdt fault kill --pid PID [--signal N]                a crash (SIGKILL by default): the launcher restarts it
//   vdt fault clock --control-file F --offset S [--duration S]   a clock jump on a process started under
//                                                       libfaketime (vdt fault clock-env F prints its environment)
// With --watch (the default) it watches ServiceHealth from where it runs (outside the faulty part): which
// services went silent during the fault, and how long after the fault ended every service that was alive
// before it was heard again (recovery). --json prints that as one JSON object.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <map>
#include <functional>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/faults/command.hpp"
#include "vdt/faults/fake_clock.hpp"
#include "vdt/faults/packet_filter.hpp"

namespace vdt::cli {
namespace {
using Clock = std::chrono::steady_clock;

struct FaultOptions {
  std::string kind;
  std::string netns, interface = "eth0", control_file;
  double duration_s = 10, probability = 0.2, recovery_timeout_s = 60;
  int burst_ms = 500, period_ms = 2000, pid = 0, signal = SIGKILL, offset_s = 0;
  int domain = 0;  // bus-loss: the bus's domain (--domain, VDT_DOMAIN_ID or 0), set when it runs
  bool watch = true, json = false, this_host = false;
};

double since(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Who is heard on vdt/system/health, by service name (a restarted service is the same service).
class HealthWatch {
 public:
  void on_sample(const msg::ServiceHealth& h) {
    std::lock_guard lock(mutex_);
    last_[h.service().c_str()] = Clock::now();
  }
  std::set<std::string> heard_within(std::chrono::milliseconds window) {
    std::lock_guard lock(mutex_);
    std::set<std::string> out;
    for (const auto& [s, t] : last_)
      if (Clock::now() - t < window) out.insert(s);
    return out;
  }
  std::map<std::string, Clock::time_point> snapshot() {
    std::lock_guard lock(mutex_);
    return last_;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, Clock::time_point> last_;
};

// Applies the fault for its duration (or at once for kill / clock without duration) and heals it.
void apply(const FaultOptions& o, app::StopSignal& stop, const std::function<void()>& during) {
  const auto wait = [&] {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
    while (Clock::now() < end && !stop.stop_requested()) {
      during();
      stop.wait_for(std::chrono::milliseconds(100));
    }
  };
  if (o.kind == "partition") {
    faults::Partition p(o.netns, o.interface);
    wait();
  } else if (o.kind == "loss") {
    faults::RandomLoss l(o.netns, o.probability, o.interface);
    wait();
  } else if (o.kind == "bus-loss") {
    faults::DomainLoss l(o.netns, o.domain, o.probability);
    wait();
    if (!o.json) {
      const auto n = l.packets();
      std::cout << "  " << (n ? std::to_string(*n) : std::string("?")) << " RTPS packets of domain " << o.domain
                << " dropped\n";
    }
  } else if (o.kind == "burst") {
    faults::BurstLoss b(o.netns, std::chrono::milliseconds(o.burst_ms), std::chrono::milliseconds(o.period_ms), o.interface);
    wait();
  } else if (o.kind == "freeze") {
    if (::kill(o.pid, SIGSTOP) != 0) throw faults::FaultError("cannot stop pid " + std::to_string(o.pid));
    try {
      wait();
    } catch (...) {
      ::kill(o.pid, SIGCONT);
      throw;
    }
    ::kill(o.pid, SIGCONT);
  } else if (o.kind == "kill") {
    if (::kill(o.pid, o.signal) != 0) throw faults::FaultError("cannot signal pid " + std::to_string(o.pid));
  } else if (o.kind == "clock") {
    faults::FakeClock clock(o.control_file);
    clock.set_offset(std::chrono::seconds(o.offset_s));
    if (o.duration_s > 0) {
      wait();
      clock.set_offset(std::chrono::seconds(0));
    }
  }
}

int measure(const FaultOptions& o, Shared& shared, HealthWatch& watch);

int run_fault(FaultOptions o, Shared& shared) {
  if (o.kind == "bus-loss") o.domain = bus::resolve_domain_id(shared.bus.domain, std::nullopt);
  const bool network = o.kind == "partition" || o.kind == "loss" || o.kind == "burst";
  if (network && o.netns.empty() && !o.this_host)
    throw std::invalid_argument("vdt fault " + o.kind + ": give --netns NS, or --this-host to cut this machine");
  HealthWatch watch;
  if (!o.watch) return measure(o, shared, watch);
  auto participant = join_bus(shared.bus, "fault");
  bus::Reader<msg::ServiceHealth> reader(participant, bus::topics::service_health,
                                         [&](const msg::ServiceHealth& h, const bus::SampleMeta& m) {
                                           if (m.valid_data) watch.on_sample(h);
                                         });
  shared.stop.wait_for(std::chrono::seconds(3));  // discovery, and a health report from everyone
  return measure(o, shared, watch);
}

int measure(const FaultOptions& o, Shared& shared, HealthWatch& watch) {
  const auto before = watch.heard_within(std::chrono::milliseconds(1500));
  std::set<std::string> silent;
  const auto start = Clock::now();
  if (!o.json) std::cout << "vdt fault: " << o.kind << " on " << (o.pid > 0 ? "pid " + std::to_string(o.pid) : o.netns.empty() ? std::string("this host") : o.netns) << "\n" << std::flush;
  apply(o, shared.stop, [&] {
    if (!o.watch) return;
    for (const auto& s : before)
      if (!watch.heard_within(std::chrono::milliseconds(2500)).count(s) && silent.insert(s).second && !o.json)
        std::cout << "  " << s << " silent after " << since(start, Clock::now()) << " s\n" << std::flush;
  });
  const auto healed = Clock::now();
  nlohmann::json summary{{"fault", o.kind}, {"applied_s", since(start, healed)}};
  if (!o.watch) {
    if (o.json) std::cout << summary.dump() << "\n";
    return 0;
  }
  // Recovery: every service heard before the fault is heard again after it ended.
  std::map<std::string, double> back_after;
  const auto deadline = healed + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.recovery_timeout_s));
  while (Clock::now() < deadline && !shared.stop.stop_requested()) {
    const auto snap = watch.snapshot();
    for (const auto& s : before) {
      if (back_after.count(s)) continue;
      auto it = snap.find(s);
      if (it != snap.end() && it->second > healed) back_after[s] = since(healed, it->second);
    }
    if (back_after.size() == before.size()) break;
    shared.stop.wait_for(std::chrono::milliseconds(50));
  }
  double recovery = 0;
  std::vector<std::string> missing;
  for (const auto& s : before) {
    if (back_after.count(s)) recovery = std::max(recovery, back_after[s]);
    else missing.push_back(s);
  }
  summary["services_before"] = before;
  summary["silent_during"] = silent;
  summary["heard_again_after_s"] = back_after;
  summary["not_heard_again"] = missing;
  summary["recovered"] = missing.empty();
  if (missing.empty()) summary["recovery_s"] = recovery;
  if (o.json) {
    std::cout << summary.dump() << "\n";
  } else {
    std::cout << "  healed after " << since(start, healed) << " s; "
              << (missing.empty() ? "every service heard again within " + std::to_string(recovery) + " s"
                                  : std::to_string(missing.size()) + " service(s) not heard again within " +
                                        std::to_string(o.recovery_timeout_s) + " s")
              << "\n";
  }
  return missing.empty() ? 0 : 1;
}

}  // namespace

void register_fault(CLI::App& root, Shared& shared) {
  auto* cmd = root.add_subcommand("fault", "inject a fault on the bus (partition, loss, bus-loss, burst, freeze, kill, clock) "
                                           "and measure the recovery");
  cmd->require_subcommand(1);
  auto o = std::make_shared<FaultOptions>();
  auto common = [&](CLI::App* sub, bool has_duration) {
    if (has_duration) sub->add_option("--duration", o->duration_s, "seconds the fault lasts")->capture_default_str();
    sub->add_flag("!--no-watch", o->watch, "do not watch ServiceHealth (no recovery figure)");
    sub->add_flag("--json", o->json, "print the outcome as one JSON object");
    sub->add_option("--recovery-timeout", o->recovery_timeout_s, "seconds to wait for every service after the fault")
        ->capture_default_str();
    sub->callback([o, &shared, name = sub->get_name()] {
      o->kind = name;
      shared.exit_code = run_fault(*o, shared);
    });
  };
  auto net = [&](CLI::App* sub) {
    auto* ns = sub->add_option("--netns", o->netns, "network namespace of the host (ip netns list)");
    // Cutting the machine vdt runs on must be asked for by name: it cuts the shell's own network too.
    auto* self = sub->add_flag("--this-host", o->this_host,
                               "cut this machine's own interface instead (judge from another host: --no-watch)");
    ns->excludes(self);
    sub->add_option("--interface", o->interface, "the host's site interface")->capture_default_str();
  };
  auto* partition = cmd->add_subcommand("partition", "drop every packet on a host's site interface, then heal");
  net(partition);
  common(partition, true);
  auto* loss = cmd->add_subcommand("loss", "random loss on a host's site interface (iptables statistic)");
  net(loss);
  loss->add_option("--probability", o->probability, "per packet, in and out")->check(CLI::Range(0.0001, 1.0))->capture_default_str();
  common(loss, true);
  auto* bus_loss = cmd->add_subcommand("bus-loss", "random loss of this domain's RTPS packets arriving on loopback "
                                                    "(iptables statistic; the services of one host, or of --netns)");
  bus_loss->add_option("--netns", o->netns, "network namespace of the host (default: this one)");
  bus_loss->add_option("--probability", o->probability, "per arriving packet")->check(CLI::Range(0.0001, 1.0))->capture_default_str();
  common(bus_loss, true);
  auto* burst = cmd->add_subcommand("burst", "drop everything for --burst-ms every --period-ms");
  net(burst);
  burst->add_option("--burst-ms", o->burst_ms)->check(CLI::Range(1, 600000))->capture_default_str();
  burst->add_option("--period-ms", o->period_ms)->check(CLI::Range(2, 600000))->capture_default_str();
  common(burst, true);
  auto* freeze = cmd->add_subcommand("freeze", "SIGSTOP a process, SIGCONT it after --duration");
  freeze->add_option("--pid", o->pid)->required()->check(CLI::Range(2, 1 << 22));
  common(freeze, true);
  auto* kill = cmd->add_subcommand("kill", "signal a process (SIGKILL: a crash)");
  kill->add_option("--pid", o->pid)->required()->check(CLI::Range(2, 1 << 22));
  kill->add_option("--signal", o->signal)->check(CLI::Range(1, 64))->capture_default_str();
  common(kill, false);
  auto* clock = cmd->add_subcommand("clock", "jump the wall clock of a process started under libfaketime");
  clock->add_option("--control-file", o->control_file, "its FAKETIME_TIMESTAMP_FILE")->required();
  clock->add_option("--offset", o->offset_s, "seconds (negative: back in time)")->required();
  clock->add_option("--duration", o->duration_s, "seconds before the clock is set right again (0: never)")
      ->capture_default_str();
  common(clock, false);
  auto* clock_env = cmd->add_subcommand("clock-env", "print the environment that starts a process under libfaketime");
  clock_env->add_option("control-file", o->control_file)->required();
  clock_env->callback([o, &shared] {
    faults::FakeClock fc(o->control_file);
    for (const auto& [k, v] : fc.environment()) std::cout << k << "=" << v << "\n";
    shared.exit_code = 0;
  });
}

}  // namespace vdt::cli
