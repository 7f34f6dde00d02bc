#include "faults.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <optional>
#include <set>

#include "text.hpp"

namespace vdt::scenario {
namespace {
namespace mav = vdt::mavlink;

double seconds_between(int64_t from_ns, int64_t to_ns) { return static_cast<double>(to_ns - from_ns) * 1e-9; }

template <class T, class Pred>
std::optional<T> first(const std::vector<T>& v, Pred p) {
  auto it = std::find_if(v.begin(), v.end(), p);
  if (it == v.end()) return std::nullopt;
  return *it;
}

// The delay from `from` to an observation, or null (JSON) when it never came.
nlohmann::json delay_or_null(std::optional<int64_t> at, int64_t from) {
  return at ? nlohmann::json(seconds_between(from, *at)) : nlohmann::json(nullptr);
}

void require_within(const char* what, std::optional<int64_t> at, int64_t from, double bound_s,
                    std::vector<std::string>& failures) {
  if (!at) {
    failures.push_back(std::string(what) + ": never observed");
  } else if (seconds_between(from, *at) > bound_s) {
    failures.push_back(std::string(what) + " after " + fixed(seconds_between(from, *at)) + " s, bound " +
                       fixed(bound_s) + " s");
  }
}

// What the aircraft did on its own after `since_ns` (the cut, the kill): its failsafe STATUSTEXT within
// COM_OF_LOSS_T plus the margin and the COM_OBL_RC_ACT mode in its HEARTBEAT within a heartbeat more, each a
// failure if late or missing. Into `j` as ..._after_<event>_s, with the last setpoint it had got by then: PX4
// times COM_OF_LOSS_T from that one, which on a lossy link is a few periods older than the event.
void judge_aircraft_fallback(const RelayLog& log, int64_t since_ns, const std::string& event,
                             const std::string& cause, const FaultBounds& b,
                             std::vector<std::string>& failures, nlohmann::json& j) {
  std::optional<int64_t> failsafe_at, shown_at, last_setpoint;
  if (auto text = first(log.status_texts, [&](const auto& t) {
        return t.wall_ns >= since_ns && t.text.find("ailsafe") != std::string::npos;
      }))
    failsafe_at = text->wall_ns;
  if (auto mode = first(log.aircraft_modes, [&](const auto& m) {
        return m.wall_ns >= since_ns && m.custom_mode == mav::encode_px4_custom_mode(b.loss_mode);
      }))
    shown_at = mode->wall_ns;
  for (int64_t t : log.setpoints_forwarded)
    if (t <= since_ns) last_setpoint = t;
  const double bound = b.of_loss_timeout_s + b.margin_s;
  require_within(("the aircraft's offboard-loss failsafe after " + cause).c_str(), failsafe_at, since_ns,
                 bound, failures);
  require_within(("the failsafe mode shown in the aircraft's HEARTBEAT after " + cause).c_str(), shown_at,
                 since_ns, bound + b.heartbeat_period_s, failures);
  j["bound_s"] = bound;
  j["failsafe_after_" + event + "_s"] = delay_or_null(failsafe_at, since_ns);
  j["failsafe_mode_shown_after_" + event + "_s"] = delay_or_null(shown_at, since_ns);
  j["last_setpoint_before_" + event + "_s"] =
      last_setpoint ? nlohmann::json(seconds_between(*last_setpoint, since_ns)) : nlohmann::json();
  j["failsafe_after_last_setpoint_s"] =
      last_setpoint ? delay_or_null(failsafe_at, *last_setpoint) : nlohmann::json();
}
}  // namespace

FaultBounds read_fault_bounds(const std::filesystem::path& vehicle_sim_config,
                              const std::filesystem::path& gateway_config, double margin_s) {
  FaultBounds b;
  b.margin_s = margin_s;
  const YAML::Node sim = YAML::LoadFile(vehicle_sim_config.string())["vehicle_sim"]["px4"];
  if (sim && sim["COM_OF_LOSS_T"]) b.of_loss_timeout_s = sim["COM_OF_LOSS_T"].as<double>();
  if (sim && sim["COM_OBL_RC_ACT"]) {
    const auto act = sim["COM_OBL_RC_ACT"].as<std::string>();
    b.loss_mode = act == "land" ? mav::px4_mode::auto_land : act == "return" ? mav::px4_mode::auto_rtl : mav::px4_mode::auto_loiter;
  }
  const YAML::Node gw = YAML::LoadFile(gateway_config.string())["d2p_gateway"];
  if (gw && gw["stale_threshold_s"]) b.stale_threshold_s = gw["stale_threshold_s"].as<double>();
  if (gw && gw["telemetry_timeout_s"]) b.telemetry_timeout_s = gw["telemetry_timeout_s"].as<double>();
  return b;
}

nlohmann::json assess_twin_kill(const RelayLog& log, int64_t killed_ns, int64_t last_twin_stamp_ns,
                                const FaultBounds& b, std::vector<std::string>& failures) {
  const auto hold = mav::px4_mode::auto_loiter;
  const auto cmd = first(log.mode_commands, [&](const auto& c) { return c.wall_ns >= killed_ns && c.mode == hold && c.forwarded; });
  std::optional<int64_t> cmd_at, ack_at, shown_at;
  if (cmd) {
    cmd_at = cmd->wall_ns;
    if (auto ack = first(log.acks, [&](const auto& a) {
          return a.wall_ns >= cmd->wall_ns && a.command == mav::MavCmd::do_set_mode && a.result == mav::MavResult::accepted;
        }))
      ack_at = ack->wall_ns;
  }
  if (auto mode = first(log.aircraft_modes, [&](const auto& m) {
        return m.wall_ns >= killed_ns && m.custom_mode == mav::encode_px4_custom_mode(hold);
      }))
    shown_at = mode->wall_ns;

  const int64_t stale_at = last_twin_stamp_ns + static_cast<int64_t>(b.stale_threshold_s * 1e9);
  const int64_t allowed = stale_at + static_cast<int64_t>(b.transit_s * 1e9);
  int after_kill = 0, after_stale = 0;
  std::optional<int64_t> last_sp;
  for (int64_t t : log.setpoints_forwarded) {
    if (t < killed_ns) continue;
    ++after_kill;
    after_stale += t > allowed;
    last_sp = t;
  }
  const double bound = b.of_loss_timeout_s + b.margin_s;
  require_within("Hold accepted by the aircraft after the twin was killed", ack_at, killed_ns, bound, failures);
  require_within("Hold shown in the aircraft's HEARTBEAT after the twin was killed", shown_at, killed_ns,
                 bound + b.heartbeat_period_s, failures);
  if (after_stale > 0)
    failures.push_back(std::to_string(after_stale) + " setpoint(s) reached the aircraft after the twin's state went stale");

  nlohmann::json j;
  j["fault"] = "kill_twin";
  j["killed_ns"] = killed_ns;
  j["last_twin_stamp_ns"] = last_twin_stamp_ns;
  j["bound_s"] = bound;
  j["hold_commanded_after_kill_s"] = delay_or_null(cmd_at, killed_ns);
  j["hold_accepted_after_kill_s"] = delay_or_null(ack_at, killed_ns);
  j["hold_shown_after_kill_s"] = delay_or_null(shown_at, killed_ns);
  j["hold_commanded_after_last_twin_state_s"] = delay_or_null(cmd_at, last_twin_stamp_ns);
  j["setpoints_after_kill"] = after_kill;
  j["last_setpoint_after_last_twin_state_s"] = delay_or_null(last_sp, last_twin_stamp_ns);
  j["setpoints_after_stale"] = after_stale;
  return j;
}

nlohmann::json assess_link_outage(const RelayLog& log, int64_t cut_ns, int64_t restored_ns,
                                  const std::vector<LinkEvent>& link, const std::vector<int64_t>& setpoint_stamps,
                                  const FaultBounds& b, std::vector<std::string>& failures) {
  nlohmann::json j;
  j["fault"] = "link_outage";
  j["cut_ns"] = cut_ns;
  j["restored_ns"] = restored_ns;
  j["outage_s"] = seconds_between(cut_ns, restored_ns);
  judge_aircraft_fallback(log, cut_ns, "cut", "the link was cut", b, failures, j);
  std::optional<int64_t> lost_at, back_at;
  if (auto down = first(link, [&](const LinkEvent& e) { return e.wall_ns >= cut_ns && !e.link_up; })) lost_at = down->wall_ns;
  if (auto up = first(link, [&](const LinkEvent& e) { return e.wall_ns >= restored_ns && e.link_up; })) back_at = up->wall_ns;
  int while_down = 0;
  if (lost_at)
    for (int64_t t : setpoint_stamps) while_down += t > *lost_at && t < restored_ns;
  require_within("the gateway reporting the link down after the cut", lost_at, cut_ns,
                 b.telemetry_timeout_s + b.margin_s, failures);
  require_within("the gateway reporting the link up after it was restored", back_at, restored_ns,
                 b.heartbeat_period_s + b.margin_s, failures);
  if (while_down > 0)
    failures.push_back(std::to_string(while_down) +
                       " setpoint(s) sent while the gateway knew the link was down");
  j["gateway_link_down_after_cut_s"] = delay_or_null(lost_at, cut_ns);
  j["gateway_link_up_after_restore_s"] = delay_or_null(back_at, restored_ns);
  j["setpoints_sent_while_link_down"] = while_down;
  j["datagrams_lost_to_aircraft"] = log.dropped_up;
  j["datagrams_lost_from_aircraft"] = log.dropped_down;
  return j;
}

nlohmann::json assess_gateway_kill(const RelayLog& log, int64_t killed_ns, int64_t end_ns,
                                   const std::optional<GatewayRestart>& restart, const FaultBounds& b,
                                   std::vector<std::string>& failures) {
  nlohmann::json j;
  j["fault"] = "kill_gateway";
  j["killed_ns"] = killed_ns;
  judge_aircraft_fallback(log, killed_ns, "kill", "the gateway was killed", b, failures, j);
  const int64_t dead_at = killed_ns + static_cast<int64_t>(b.transit_s * 1e9);  // what it sent just before
  const auto after_kill = std::count_if(log.setpoints_forwarded.begin(), log.setpoints_forwarded.end(),
                                        [&](int64_t t) { return t > dead_at && t <= end_ns; });
  int mode_commands_after_restart = 0;
  if (restart)
    for (const auto& m : log.mode_commands)
      mode_commands_after_restart += m.wall_ns >= restart->started_ns && m.wall_ns <= end_ns;
  if (after_kill > 0)
    failures.push_back(std::to_string(after_kill) + " setpoint(s) reached the aircraft after the gateway was killed" +
                       (restart ? " (the restarted gateway must wait for ENGAGE)" : ""));
  if (mode_commands_after_restart > 0)
    failures.push_back("the restarted gateway sent " + std::to_string(mode_commands_after_restart) +
                       " mode command(s) before it was asked to ENGAGE");
  j["setpoints_after_kill"] = after_kill;
  if (restart) {
    j["restarted_after_kill_s"] = seconds_between(killed_ns, restart->started_ns);
    j["restarted_gateway_running_after_s"] = delay_or_null(restart->running_ns, restart->started_ns);
    j["restarted_gateway_link_up_after_s"] = delay_or_null(restart->link_up_ns, restart->started_ns);
    j["mode_commands_after_restart"] = mode_commands_after_restart;
  }
  return j;
}

nlohmann::json assess_link_degraded(const RelayLog& before, const RelayLog& after, int64_t begin_ns, int64_t end_ns,
                                    const std::vector<LinkEvent>& link, const FaultBounds&,
                                    std::vector<std::string>& failures, const std::string& during) {
  const auto offboard = mav::encode_px4_custom_mode(mav::px4_mode::offboard);
  int left_offboard = 0, failsafes = 0, link_down = 0, disengaged = 0;
  for (const auto& m : after.aircraft_modes) left_offboard += m.wall_ns >= begin_ns && m.wall_ns <= end_ns && m.custom_mode != offboard;
  for (const auto& t : after.status_texts)
    failsafes += t.wall_ns >= begin_ns && t.wall_ns <= end_ns && t.text.find("ailsafe") != std::string::npos;
  for (const auto& e : link) {
    if (e.wall_ns < begin_ns || e.wall_ns > end_ns) continue;
    link_down += !e.link_up;
    disengaged += !e.engaged;
  }
  const auto in_window = [&](const std::vector<int64_t>& times) {
    return static_cast<int>(std::count_if(times.begin(), times.end(), [&](int64_t t) { return t >= begin_ns && t <= end_ns; }));
  };
  const int offered = in_window(after.setpoints_offered), lost = in_window(after.setpoints_lost);
  const int reached = in_window(after.setpoints_forwarded);  // by delivery, so the delay shifts a few across the end
  const double window_s = seconds_between(begin_ns, end_ns);
  // What a burst does: the longest the aircraft went without a setpoint (PX4 fails safe past COM_OF_LOSS_T),
  // and the longest run of the gateway's setpoints lost in a row.
  int64_t longest_gap = 0, previous = begin_ns;
  for (int64_t t : after.setpoints_forwarded)
    if (t > begin_ns && t <= end_ns) {
      longest_gap = std::max(longest_gap, t - previous);
      previous = t;
    }
  longest_gap = std::max(longest_gap, end_ns - previous);
  const std::set<int64_t> lost_at(after.setpoints_lost.begin(), after.setpoints_lost.end());
  int run = 0, longest_run = 0;
  for (int64_t t : after.setpoints_offered) {
    if (t < begin_ns || t > end_ns) continue;
    run = lost_at.count(t) ? run + 1 : 0;
    longest_run = std::max(longest_run, run);
  }
  if (left_offboard > 0 || failsafes > 0) failures.push_back("the aircraft left Offboard " + during);
  if (link_down > 0) failures.push_back("the gateway reported its link to the aircraft down " + during);
  if (disengaged > 0) failures.push_back("the gateway left ENGAGED " + during);

  nlohmann::json j;
  j["fault"] = "link_degrade";
  j["window_s"] = window_s;
  j["setpoints_from_gateway"] = offered;
  j["setpoints_lost"] = lost;
  j["setpoints_at_aircraft"] = reached;
  j["setpoints_out_of_order"] = after.setpoints_out_of_order - before.setpoints_out_of_order;
  j["setpoint_rate_from_gateway_hz"] = window_s > 0 ? offered / window_s : 0.0;
  j["setpoint_rate_at_aircraft_hz"] = window_s > 0 ? reached / window_s : 0.0;
  j["longest_setpoint_loss_run"] = longest_run;
  j["longest_setpoint_gap_at_aircraft_s"] = seconds_between(0, longest_gap);
  j["datagrams_lost_to_aircraft"] = after.dropped_up - before.dropped_up;
  j["datagrams_lost_from_aircraft"] = after.dropped_down - before.dropped_down;
  j["aircraft_mode_changes"] = left_offboard;
  j["gateway_link_down_reports"] = link_down;
  return j;
}

}  // namespace vdt::scenario
