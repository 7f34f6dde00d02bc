// bus_loss: the bus itself made lossy for duration_s. Every DDS packet of the scenario's domain that arrives
// on this host's loopback is dropped with probability loss_ratio (libs/faults DomainLoss: iptables on INPUT,
// RTPS packets on the domain's ports only, so the MAVLink link and every other domain are untouched; removed
// when the step ends, also on a failure; `vdt fault bus-loss` is the same by hand). The twin, the gateway, the recorder and the scenario's own
// observer all lose samples at once, as a poor switch between ground machines would make them.
//
// Judged from outside the faulty part: the reliable streams must repair the losses well inside the gateway's
// stale threshold, so the loop rides it out (the gateway stays ENGAGED and its link up, the aircraft stays in
// Offboard, no failsafe), no setpoint ever carries a twin state older than the stale threshold, and once the
// rule is gone the twin's states reach the observer at their full rate again. The figures say what the
// operator saw (twin rate and longest gap at the observer, setpoints on the bus) and what reached the aircraft.
#include <cstdint>
#include <optional>

#include "runner.hpp"
#include "text.hpp"
#include "vdt/faults/command.hpp"
#include "vdt/faults/packet_filter.hpp"

namespace vdt::scenario {

namespace {
constexpr double kRecoveryWindowS = 1.0;   // after the rule is gone: the twin's rate over this long
constexpr double kRecoveryTimeoutS = 5.0;  // must be back within this
constexpr double kFullRateShare = 0.9;     // of the twin's 100 Hz
}  // namespace

void Runner::lose_on_bus(const Step& st) {
  const int domain = ctx_.bus().domain_id();
  const RelayLog before = relay_->log();
  int64_t begin = 0, end = 0;
  bool ok = false;
  std::optional<std::uint64_t> dropped;
  try {
    const faults::DomainLoss loss("", domain, st.loss_ratio);
    begin = wall_clock_ns();
    say("bus lossy for " + number(st.duration_s) + " s: " + number(st.loss_ratio * 100.0) + " % of domain " +
        std::to_string(domain) + "'s packets dropped on arrival (" + loss.description() + ")");
    ok = pause(st.duration_s, st.name);
    end = wall_clock_ns();
    dropped = loss.packets();
  } catch (const faults::FaultError& e) {
    failures_.push_back("step " + st.name + ": cannot make the bus lossy (iptables needs root or CAP_NET_ADMIN): " +
                        e.what());
    return;
  }
  say("bus clear again");
  if (!ok) return;

  // Recovery: the twin's states at nearly their full rate over a whole second, within the timeout.
  const int64_t healed = end;
  std::optional<double> recovered_after_s;
  const bool recovered = wait_until(
      [&] {
        const int64_t now = wall_clock_ns();
        const auto from = now - static_cast<int64_t>(kRecoveryWindowS * 1e9);
        if (from < healed) return false;
        const double rate = static_cast<double>(metrics_.delivered(from, now).twin_samples) / kRecoveryWindowS;
        if (rate < kFullRateShare * 100.0) return false;
        recovered_after_s = static_cast<double>(from - healed) * 1e-9;
        return true;
      },
      kRecoveryTimeoutS + kRecoveryWindowS, "the twin's full state rate after the bus cleared");

  std::vector<LinkEvent> events;
  {
    std::lock_guard lock(obs_.mutex);
    events = obs_.link_events;
  }
  // The loop must ride it out: the same rules as a degraded radio link, at the aircraft's side.
  auto j = assess_link_degraded(before, relay_->log(), begin, end, events, bounds_, failures_, "while the bus was lossy");
  const Metrics::Delivered d = metrics_.delivered(begin, end);
  const double window_s = static_cast<double>(end - begin) * 1e-9;
  j["fault"] = "bus_loss";
  j["step"] = st.name;
  j["loss_ratio"] = st.loss_ratio;
  const auto [first_port, last_port] = faults::DomainLoss::rtps_ports(domain);
  j["rtps_ports"] = std::to_string(first_port) + ".." + std::to_string(last_port);
  j["bus_packets_dropped"] = dropped ? nlohmann::json(*dropped) : nlohmann::json();
  j["twin_rate_at_observer_hz"] = window_s > 0 ? static_cast<double>(d.twin_samples) / window_s : 0.0;
  j["longest_twin_gap_at_observer_s"] = d.longest_twin_gap_s;
  j["setpoints_on_bus"] = d.setpoints;
  j["max_setpoint_twin_age_s"] = d.max_setpoint_age_s;
  j["twin_full_rate_again_after_s"] = recovered_after_s ? nlohmann::json(*recovered_after_s) : nlohmann::json();
  if (dropped && *dropped == 0)
    failures_.push_back("step " + st.name + ": the rule dropped no packet (is the bus on shared memory, or on "
                        "another interface?): the fault did not happen");
  if (d.max_setpoint_age_s > bounds_.stale_threshold_s)
    failures_.push_back("step " + st.name + ": a setpoint carried a twin state " + number(d.max_setpoint_age_s) +
                        " s old (the stale threshold is " + number(bounds_.stale_threshold_s) + " s)");
  if (!recovered)
    failures_.push_back("step " + st.name + ": the twin's states did not reach " + number(kFullRateShare * 100.0) +
                        " Hz again within " + number(kRecoveryTimeoutS) + " s of the bus clearing");
  say("fault " + st.name + ": " + j.dump());
  faults_.push_back(j);
}

}  // namespace vdt::scenario
