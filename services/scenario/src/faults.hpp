// What a fault step must lead to, checked against what the relay saw reach and leave the aircraft and what the
// bus said: the twin killed -> Hold at the aircraft within COM_OF_LOSS_T plus a margin and no setpoint after
// the twin's state went stale; the link cut -> the aircraft's own failsafe within COM_OF_LOSS_T plus a margin,
// the gateway sees the loss and stops, and sees the link come back; the gateway killed -> the aircraft's own
// failsafe, and a restarted gateway that waits for ENGAGE.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "link_relay.hpp"

namespace vdt::scenario {

struct FaultBounds {
  double of_loss_timeout_s = 1.0;                                   // vehicle-sim's COM_OF_LOSS_T
  mavlink::Px4Mode loss_mode = mavlink::px4_mode::auto_loiter;      // its COM_OBL_RC_ACT
  double stale_threshold_s = 0.3;                                   // the gateway's
  double telemetry_timeout_s = 1.5;                                 // the gateway's
  double margin_s = 0.5;
  double heartbeat_period_s = 1.0;  // the aircraft shows its mode at 1 Hz: a HEARTBEAT confirms up to this later
  double transit_s = 0.02;          // gateway -> relay on loopback, with scheduling on a loaded host
};

// From the service configs the scenario starts (defaults where a key is absent, as the services do).
FaultBounds read_fault_bounds(const std::filesystem::path& vehicle_sim_config,
                              const std::filesystem::path& gateway_config, double margin_s);

struct LinkEvent {
  int64_t wall_ns;
  bool link_up;
  bool engaged;
};

// Each returns the measured figures and appends a sentence per unmet bound to `failures`.
nlohmann::json assess_twin_kill(const RelayLog& log, int64_t killed_ns, int64_t last_twin_stamp_ns,
                                const FaultBounds& b, std::vector<std::string>& failures);
nlohmann::json assess_link_outage(const RelayLog& log, int64_t cut_ns, int64_t restored_ns,
                                  const std::vector<LinkEvent>& link, const std::vector<int64_t>& setpoint_stamps,
                                  const FaultBounds& b, std::vector<std::string>& failures);

// The gateway killed (SIGKILL) while engaged: the aircraft must fall back on its own (COM_OF_LOSS_T, timed
// from the last setpoint it got), nothing may reach it after the kill, and a gateway started again must stay
// quiet (no setpoint, no mode command) until it is asked to ENGAGE. `restart` is null without a restart.
struct GatewayRestart {
  int64_t started_ns = 0;
  std::optional<int64_t> running_ns, link_up_ns;  // its ServiceHealth RUNNING, its LinkStatus link_up
};
nlohmann::json assess_gateway_kill(const RelayLog& log, int64_t killed_ns, int64_t end_ns,
                                   const std::optional<GatewayRestart>& restart, const FaultBounds& b,
                                   std::vector<std::string>& failures);

// A poor but usable link (loss_ratio, delay_s): the loop must ride it out. Fails if the aircraft left
// Offboard or the gateway saw the link down or left ENGAGED between `begin_ns` and `end_ns`.
// `during` ends each failure's sentence ("on a degraded link", "while the bus was lossy").
nlohmann::json assess_link_degraded(const RelayLog& before, const RelayLog& after, int64_t begin_ns, int64_t end_ns,
                                    const std::vector<LinkEvent>& link, const FaultBounds& b,
                                    std::vector<std::string>& failures,
                                    const std::string& during = "on a degraded link");

}  // namespace vdt::scenario
