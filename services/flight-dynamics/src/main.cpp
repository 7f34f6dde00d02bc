// flight-dynamics: runs the digital twin of each configured vehicle (libs/twin: the KP-2 model on an AeroDB,
// flown by its own PX4-style autopilot) against the wall clock (realtime) or as fast as it can (lockstep, for
// tests and batch runs). The AeroDB comes over the bus from aerodb-service (its content, verified against the
// announced checksum), so a twin on any host flies on it; `aerodb_file` is for stand-alone runs. This file is
// wiring: what arrives goes to the Fleet on the stepping thread, what the Fleet hands out goes to the bus.
#include <deque>
#include <mutex>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero/error.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/runtime/health.hpp"
#include "vdt/runtime/service.hpp"
#include "vdt/twin/fleet.hpp"
#include "vdt/vehicle/load_parameters.hpp"

namespace {
namespace msg = vdt::msg;
namespace tw = vdt::twin;

struct Config {
  bool lockstep = false;
  double state_rate_hz = 100.0;
  double control_rate_hz = 500.0;  // a multiple of the 100 Hz state rate, so states leave on a 10 ms grid
  double duration_s = 0.0;         // 0: until stopped
  std::optional<std::filesystem::path> aerodb_file;  // stand-alone: fly on this file, not on the bus's
  std::string aerodb_id;                             // from the bus: this database (empty: the active one)
  std::optional<std::filesystem::path> gains;
  tw::Envelope envelope;
  std::vector<tw::TwinConfig> vehicles;
};

Config read_config(const vdt::config::Node& root) {
  Config c;
  auto s = root.child("flight_dynamics");
  c.lockstep = s.get_choice("mode", {"realtime", "lockstep"}, "realtime") == "lockstep";
  c.state_rate_hz = s.get_in("state_rate_hz", 1, 1000, c.state_rate_hz);
  c.control_rate_hz = s.get_in("control_rate_hz", 50, 2000, c.control_rate_hz);
  if (c.control_rate_hz < c.state_rate_hz) s.child("control_rate_hz").fail("must be at least state_rate_hz");
  c.duration_s = s.get_in("duration_s", 0, 1e6, 0.0);
  if (s.has("aerodb")) s.child("aerodb").fail("the AeroDB now comes from aerodb-service over the bus: remove this key "
                                              "(or name a file for a stand-alone run with aerodb_file)");
  if (s.has("aerodb_file")) c.aerodb_file = s.get_path("aerodb_file");
  c.aerodb_id = s.get<std::string>("aerodb_id", "");
  if (c.aerodb_id.size() > 64) s.child("aerodb_id").fail("a database id has at most 64 characters");
  if (c.aerodb_file && !c.aerodb_id.empty()) s.child("aerodb_id").fail("give aerodb_file or aerodb_id, not both");
  if (s.has("gains")) c.gains = s.get_path("gains");
  if (auto e = s.find("envelope")) {
    c.envelope.max_speed_mps = e->get_in("max_speed_mps", 0.1, 100, c.envelope.max_speed_mps);
    c.envelope.max_climb_mps = e->get_in("max_climb_mps", 0.1, 20, c.envelope.max_climb_mps);
    c.envelope.max_altitude_m = e->get_in("max_altitude_m", 1, 10000, c.envelope.max_altitude_m);
    c.envelope.max_distance_m = e->get_in("max_distance_m", 1, 1e6, c.envelope.max_distance_m);
    c.envelope.max_yaw_rate_radps = e->get_in("max_yaw_rate_radps", 0.01, 10, c.envelope.max_yaw_rate_radps);
  }
  for (const auto& v : s.child("vehicles").elements()) {
    tw::TwinConfig t;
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

// What arrived from the bus since the last step; verified databases are parsed on the reader's thread, so the
// stepping thread only swaps pointers.
struct Inbox {
  std::mutex mutex;
  std::deque<msg::OperatorCommand> commands;
  std::deque<msg::VehicleState> reanchors;
  std::deque<msg::AeroDbSelection> selections;
  std::deque<tw::VerifiedAeroDb> databases;
  std::deque<std::string> active;
  std::deque<std::string> withdrawn;
};

class BusOutput : public tw::FleetOutput {
 public:
  BusOutput(vdt::runtime::ServiceContext& ctx, vdt::bus::Writer<msg::VehicleState>& states) : ctx_(ctx), states_(states) {}
  void state(const msg::VehicleState& s) override { states_.write(s); }
  void event(msg::Severity severity, const std::string& code, const std::string& text, const std::string& vehicle,
             std::uint32_t sequence) override {
    if (severity >= msg::SEVERITY_WARNING)
      ctx_.log().warn(code, {{"vehicle", vehicle}, {"sequence", sequence}, {"reason", text}});
    else
      ctx_.log().info(code, {{"vehicle", vehicle}, {"text", text}});
    ctx_.event(severity, code, text, vehicle, sequence);
  }

 private:
  vdt::runtime::ServiceContext& ctx_;
  vdt::bus::Writer<msg::VehicleState>& states_;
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
    tw::FleetConfig fc;
    fc.vehicles = config.vehicles;
    fc.envelope = config.envelope;
    fc.gains = config.gains ? vdt::control::load_control_gains_file(*config.gains) : vdt::control::ControlGains{};
    fc.control_rate_hz = config.control_rate_hz;
    fc.state_rate_hz = config.state_rate_hz;
    fc.aerodb_id = config.aerodb_id;

    vdt::bus::Writer<msg::VehicleState> states(ctx.bus(), vdt::bus::topics::twin_state);
    BusOutput output(ctx, states);
    tw::Fleet fleet(fc, output);
    if (config.aerodb_file) {
      auto db = std::make_shared<const vdt::aero::AeroDb>(vdt::aero::read_aerodb(*config.aerodb_file));
      const std::string id = db->info().id;
      fleet.offer({db, "sha256:" + vdt::aero::content_checksum(*db)});
      fleet.set_active(id);
    }

    Inbox inbox;
    auto push = [&](auto& queue, auto value) {
      std::lock_guard lock(inbox.mutex);
      queue.push_back(std::move(value));
    };
    vdt::bus::Reader<msg::OperatorCommand> commands(
        ctx.bus(), vdt::bus::topics::operator_command, [&](const msg::OperatorCommand& c, const vdt::bus::SampleMeta& m) {
          if (m.valid_data) push(inbox.commands, c);
        });
    vdt::bus::Reader<msg::VehicleState> reanchors(
        ctx.bus(), vdt::bus::topics::twin_reanchor, [&](const msg::VehicleState& s, const vdt::bus::SampleMeta& m) {
          if (m.valid_data) push(inbox.reanchors, s);
        });
    vdt::bus::Reader<msg::AeroDbSelection> selections(
        ctx.bus(), vdt::bus::topics::aerodb_selection, [&](const msg::AeroDbSelection& s, const vdt::bus::SampleMeta& m) {
          if (m.valid_data) push(inbox.selections, s);
        });
    std::optional<vdt::bus::Reader<msg::AeroDbContent>> contents;
    std::optional<vdt::bus::Reader<msg::AeroDbAnnouncement>> announcements;
    if (!config.aerodb_file) {
      contents.emplace(ctx.bus(), vdt::bus::topics::aerodb_content,
                       [&](const msg::AeroDbContent& c, const vdt::bus::SampleMeta& m) {
                         if (!m.valid_data) return;
                         const std::string source = "aerodb-service:" + std::string(c.db_id().c_str());
                         try {
                           const std::string_view bytes(reinterpret_cast<const char*>(c.bytes().data()), c.bytes().size());
                           auto db = std::make_shared<const vdt::aero::AeroDb>(
                               vdt::aero::parse_aerodb_verified(bytes, source, c.checksum().c_str()));
                           if (db->info().id != c.db_id().c_str())
                             throw vdt::aero::AeroDbError(source, "", "the content is database '" + db->info().id + "'");
                           push(inbox.databases, tw::VerifiedAeroDb{db, c.checksum().c_str()});
                         } catch (const std::exception& e) {
                           ctx.log().error("aerodb.rejected", {{"db", std::string(c.db_id().c_str())}, {"reason", e.what()}});
                           ctx.event(msg::SEVERITY_ERROR, "aerodb.rejected", e.what());
                         }
                       });
      announcements.emplace(ctx.bus(), vdt::bus::topics::aerodb,
                            [&](const msg::AeroDbAnnouncement& a, const vdt::bus::SampleMeta& m) {
                              if (m.valid_data && a.active()) push(inbox.active, std::string(a.db_id().c_str()));
                              if (!m.valid_data && m.instance_state == vdt::bus::InstanceState::Disposed)
                                push(inbox.withdrawn, std::string(a.db_id().c_str()));
                            });
      ctx.set_health(msg::SERVICE_STATE_STARTING, "waiting for " + fleet.waiting_for());
    }

    const double dt = 1.0 / config.control_rate_hz;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(dt));
    auto next = std::chrono::steady_clock::now();
    uint64_t overruns = 0;
    bool was_started = fleet.started();
    std::deque<std::chrono::steady_clock::time_point> recent_overruns;
    while (!ctx.stop().stop_requested()) {
      Inbox now;
      {
        std::lock_guard lock(inbox.mutex);
        now.commands.swap(inbox.commands);
        now.reanchors.swap(inbox.reanchors);
        now.selections.swap(inbox.selections);
        now.databases.swap(inbox.databases);
        now.active.swap(inbox.active);
        now.withdrawn.swap(inbox.withdrawn);
      }
      for (const auto& d : now.databases) fleet.offer(d);
      for (const auto& a : now.active) fleet.set_active(a);
      for (const auto& w : now.withdrawn) fleet.withdraw(w);
      for (const auto& s : now.selections) fleet.select(s);
      for (const auto& c : now.commands) fleet.command(c);
      for (const auto& a : now.reanchors) fleet.reanchor(a);
      if (fleet.started() != was_started) {
        was_started = true;
        ctx.set_health(msg::SERVICE_STATE_RUNNING, "");
        next = std::chrono::steady_clock::now();
      }
      if (!fleet.started()) {
        // Nothing to fly yet: wait for the database without spinning.
        ctx.stop().wait_for(std::chrono::milliseconds(20));
        continue;
      }
      fleet.step(vdt::runtime::wall_clock_ns());
      if (config.duration_s > 0 && fleet.time_s() >= config.duration_s) break;
      if (!config.lockstep) {
        next += period;
        const auto t = std::chrono::steady_clock::now();
        // Far behind (a stall of the machine): start again from now rather than racing to catch up. One stall
        // is logged; only repeated stalls make the twin DEGRADED, which stops the D2P gateway forwarding it.
        if (t > next + std::max<std::chrono::steady_clock::duration>(10 * period, std::chrono::milliseconds(100))) {
          ++overruns;
          recent_overruns.push_back(t);
          while (!recent_overruns.empty() && t - recent_overruns.front() > std::chrono::seconds(10))
            recent_overruns.pop_front();
          ctx.log().warn("twin.overrun", {{"behind_ms", std::chrono::duration<double, std::milli>(t - next).count()},
                                          {"total", overruns}});
          if (recent_overruns.size() >= 3)
            ctx.set_health(msg::SERVICE_STATE_DEGRADED, "the twin could not keep up with the wall clock (" +
                                                            std::to_string(recent_overruns.size()) + " stalls in 10 s)");
          next = t;
        } else if (!recent_overruns.empty() && t - recent_overruns.back() > std::chrono::seconds(10)) {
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
