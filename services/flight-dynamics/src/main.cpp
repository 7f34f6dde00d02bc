// flight-dynamics: runs the digital twin of each configured vehicle — the KP-2 model on the AeroDB flown by its
// own PX4-style autopilot — against the wall clock (realtime) or as fast as it can (lockstep, for tests and
// batch runs). It takes OperatorCommands, checks each one (finite, known, inside the envelope; a bad one is
// answered on the Event topic and never applied), takes re-anchor requests from the D2P gateway, and publishes
// every twin's VehicleState at the state rate.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <numbers>

#include "command_check.hpp"
#include "twin.hpp"
#include "vdt/aero/aerodb_io.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/runtime/health.hpp"
#include "vdt/runtime/service.hpp"
#include "vdt/vehicle/load_parameters.hpp"

namespace {
namespace fd = vdt::flight_dynamics;
namespace msg = vdt::msg;

struct Config {
  bool lockstep = false;
  double state_rate_hz = 100.0;
  double control_rate_hz = 500.0;  // a multiple of the 100 Hz state rate, so states leave on a 10 ms grid
  double duration_s = 0.0;  // 0: until stopped
  std::filesystem::path aerodb;
  std::optional<std::filesystem::path> gains;
  fd::Envelope envelope;
  std::vector<fd::TwinConfig> vehicles;
};

Config read_config(const vdt::config::Node& root) {
  Config c;
  auto s = root.child("flight_dynamics");
  c.lockstep = s.get_choice("mode", {"realtime", "lockstep"}, "realtime") == "lockstep";
  c.state_rate_hz = s.get_in("state_rate_hz", 1, 1000, c.state_rate_hz);
  c.control_rate_hz = s.get_in("control_rate_hz", 50, 2000, c.control_rate_hz);
  if (c.control_rate_hz < c.state_rate_hz) s.child("control_rate_hz").fail("must be at least state_rate_hz");
  c.duration_s = s.get_in("duration_s", 0, 1e6, 0.0);
  c.aerodb = s.get_path("aerodb");
  if (s.has("gains")) c.gains = s.get_path("gains");
  if (auto e = s.find("envelope")) {
    c.envelope.max_speed_mps = e->get_in("max_speed_mps", 0.1, 100, c.envelope.max_speed_mps);
    c.envelope.max_climb_mps = e->get_in("max_climb_mps", 0.1, 20, c.envelope.max_climb_mps);
    c.envelope.max_altitude_m = e->get_in("max_altitude_m", 1, 10000, c.envelope.max_altitude_m);
    c.envelope.max_distance_m = e->get_in("max_distance_m", 1, 1e6, c.envelope.max_distance_m);
    c.envelope.max_yaw_rate_radps = e->get_in("max_yaw_rate_radps", 0.01, 10, c.envelope.max_yaw_rate_radps);
  }
  for (const auto& v : s.child("vehicles").elements()) {
    fd::TwinConfig t;
    t.id = v.get<std::string>("id");
    if (t.id.empty() || t.id.size() > 32) v.child("id").fail("a vehicle id has 1 to 32 characters");
    for (const auto& other : c.vehicles)
      if (other.id == t.id) v.child("id").fail("vehicle id '" + t.id + "' is used twice");
    if (v.has("start_ned_m")) {
      auto p = v.get<std::vector<double>>("start_ned_m");
      if (p.size() != 3) v.child("start_ned_m").fail("expected [north, east, down]");
      t.start_ned = {p[0], p[1], p[2]};
    }
    t.yaw_rad = v.get_degrees("yaw_deg", -180, 360, 0.0);
    if (auto o = v.find("origin")) {
      t.latitude_rad = o->get_degrees("latitude_deg", -90, 90);
      t.longitude_rad = o->get_degrees("longitude_deg", -180, 180);
      t.altitude_amsl_m = o->get_in("altitude_m", -500, 10000, 0.0);
    }
    if (v.has("parameters")) t.parameters = vdt::vehicle::load_kp2_parameters_file(v.get_path("parameters"));
    c.vehicles.push_back(std::move(t));
  }
  if (c.vehicles.empty()) s.child("vehicles").fail("list at least one vehicle");
  return c;
}

struct Pending {
  std::mutex mutex;
  std::deque<msg::OperatorCommand> commands;
  std::deque<msg::VehicleState> reanchors;
};

}  // namespace

int main(int argc, char** argv) {
  Config config;
  vdt::runtime::ServiceDefinition service;
  service.name = "flight-dynamics";
  service.description = "flight-dynamics: the digital twins of the KP-2, flown from operator commands";
  service.add_options = [&](CLI::App& cli) {
    cli.add_flag("--lockstep", config.lockstep, "run as fast as possible instead of against the wall clock");
  };
  service.configure = [&](const vdt::config::Node& root) {
    const bool lockstep_flag = config.lockstep;
    config = read_config(root);
    config.lockstep = config.lockstep || lockstep_flag;
  };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    auto db = std::make_shared<const vdt::aero::AeroDb>(vdt::aero::read_aerodb(config.aerodb));
    const std::string db_version = db->info().id + "@" + db->info().version;
    const auto gains = config.gains ? vdt::control::load_control_gains_file(*config.gains) : vdt::control::ControlGains{};
    std::map<std::string, std::unique_ptr<fd::Twin>> twins;
    for (const auto& v : config.vehicles) twins.emplace(v.id, std::make_unique<fd::Twin>(v, db, gains, db_version));

    Pending pending;
    vdt::bus::Writer<msg::VehicleState> states(ctx.bus(), vdt::bus::topics::twin_state);
    vdt::bus::Reader<msg::OperatorCommand> commands(
        ctx.bus(), vdt::bus::topics::operator_command, [&](const msg::OperatorCommand& c, const vdt::bus::SampleMeta& m) {
          if (!m.valid_data) return;
          std::lock_guard lock(pending.mutex);
          pending.commands.push_back(c);
        });
    vdt::bus::Reader<msg::VehicleState> reanchors(
        ctx.bus(), vdt::bus::topics::twin_reanchor, [&](const msg::VehicleState& s, const vdt::bus::SampleMeta& m) {
          if (!m.valid_data) return;
          std::lock_guard lock(pending.mutex);
          pending.reanchors.push_back(s);
        });

    // (vehicle, operator) -> (sequence, stamp) of the last command applied: a repeat of it is a duplicate. A
    // lower sequence is taken as an operator tool restarted, not refused.
    std::map<std::pair<std::string, std::string>, std::pair<uint32_t, int64_t>> last_applied;
    auto reject = [&](const msg::OperatorCommand& c, const std::string& why) {
      ctx.log().warn("command.rejected", {{"vehicle", std::string(c.vehicle_id().c_str())},
                                          {"sequence", c.sequence_number()}, {"reason", why}});
      ctx.event(msg::SEVERITY_WARNING, "command.rejected", why, c.vehicle_id().c_str(), c.sequence_number());
    };
    auto handle = [&](const msg::OperatorCommand& c) {
      auto it = twins.find(c.vehicle_id().c_str());
      if (it == twins.end()) return reject(c, std::string("no twin named '") + c.vehicle_id().c_str() + "'");
      const auto key = std::make_pair(std::string(c.vehicle_id().c_str()), std::string(c.operator_id().c_str()));
      if (auto last = last_applied.find(key);
          last != last_applied.end() && last->second == std::make_pair(c.sequence_number(), c.stamp_ns()))
        return reject(c, "duplicate of command " + std::to_string(c.sequence_number()) + " already applied");
      if (auto why = fd::check_command(c, config.envelope)) return reject(c, *why);
      if (auto why = it->second->apply(c)) return reject(c, *why);
      last_applied[key] = {c.sequence_number(), c.stamp_ns()};
      ctx.event(msg::SEVERITY_INFO, "command.accepted",
                std::string(msg::reflect::enum_name(c.kind())), c.vehicle_id().c_str(), c.sequence_number());
    };

    const double dt = 1.0 / config.control_rate_hz;
    const double state_period = 1.0 / config.state_rate_hz;
    double next_state_time = 0.0;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(dt));
    auto next = std::chrono::steady_clock::now();
    uint64_t tick = 0;
    uint32_t sequence = 0;
    // Every VTOL phase change is an Event, the end of a back transition with why it ended (slow enough, or
    // the VT_B_TRANS_DUR timeout): the flight-test question after every transition.
    std::map<std::string, vdt::control::VtolState> vtol_states;
    auto report_vtol_change = [&](const fd::Twin& twin) {
      const auto& st = twin.autopilot();
      auto [it, fresh] = vtol_states.try_emplace(twin.id(), st.vtol_state);
      if (fresh || it->second == st.vtol_state) return;
      std::string text = std::string(vdt::control::name(it->second)) + " -> " + std::string(vdt::control::name(st.vtol_state));
      if (it->second == vdt::control::VtolState::kTransitionToMc && st.vtol_state == vdt::control::VtolState::kMultirotor)
        text += ": back transition ended on " + std::string(vdt::control::name(st.back_transition_end)) + " after " +
                std::to_string(st.back_transition_s) + " s";
      std::string code = "vtol." + std::string(vdt::control::name(st.vtol_state));
      std::transform(code.begin(), code.end(), code.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
      ctx.event(msg::SEVERITY_INFO, code, text, twin.id());
      it->second = st.vtol_state;
    };
    uint64_t overruns = 0;
    std::deque<std::chrono::steady_clock::time_point> recent_overruns;
    msg::VehicleState sample;
    while (!ctx.stop().stop_requested()) {
      std::deque<msg::OperatorCommand> cmds;
      std::deque<msg::VehicleState> anchors;
      {
        std::lock_guard lock(pending.mutex);
        cmds.swap(pending.commands);
        anchors.swap(pending.reanchors);
      }
      for (const auto& c : cmds) handle(c);
      for (const auto& a : anchors)
        if (auto it = twins.find(a.vehicle_id().c_str()); it != twins.end()) {
          it->second->reanchor(a);
          ctx.event(msg::SEVERITY_NOTICE, "twin.reanchored", "twin moved onto the aircraft's state", it->first);
        }
      for (auto& [id, twin] : twins) {
        twin->step(dt);
        report_vtol_change(*twin);
      }
      ++tick;
      // Publish on the state clock, not every n-th step, so 100 Hz stays 100 Hz whatever the control rate.
      if (static_cast<double>(tick) * dt + 1e-9 >= next_state_time) {
        next_state_time += state_period;
        ++sequence;
        const int64_t now = vdt::runtime::wall_clock_ns();
        for (auto& [id, twin] : twins) {
          twin->fill(sample, now, sequence);
          states.write(sample);
        }
      }
      if (config.duration_s > 0 && static_cast<double>(tick) * dt >= config.duration_s) break;
      if (!config.lockstep) {
        next += period;
        const auto now = std::chrono::steady_clock::now();
        // Far behind (a stall of the machine): start again from now rather than racing to catch up. One stall
        // is logged; only repeated stalls make the twin DEGRADED, which stops the D2P gateway forwarding it.
        if (now > next + std::max<std::chrono::steady_clock::duration>(10 * period, std::chrono::milliseconds(100))) {
          ++overruns;
          recent_overruns.push_back(now);
          while (!recent_overruns.empty() && now - recent_overruns.front() > std::chrono::seconds(10))
            recent_overruns.pop_front();
          ctx.log().warn("twin.overrun", {{"behind_ms", std::chrono::duration<double, std::milli>(now - next).count()},
                                          {"total", overruns}});
          if (recent_overruns.size() >= 3)
            ctx.set_health(msg::SERVICE_STATE_DEGRADED, "the twin could not keep up with the wall clock (" +
                                                            std::to_string(recent_overruns.size()) + " stalls in 10 s)");
          next = now;
        } else if (!recent_overruns.empty() && now - recent_overruns.back() > std::chrono::seconds(10)) {
          recent_overruns.clear();
          ctx.set_health(msg::SERVICE_STATE_RUNNING, "");
        }
        std::this_thread::sleep_until(next);
      }
    }
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
