// flight-dynamics: runs the digital twin of each configured vehicle (libs/twin: the KP-2 model on an AeroDB,
// flown by its own PX4-style autopilot) against the wall clock (realtime) or as fast as it can (lockstep, for
// tests and batch runs). The AeroDB comes over the bus from aerodb-service (its content, verified against the
// announced checksum), so a twin on any host flies on it; `aerodb_file` is for stand-alone runs. The twins are
// spread over worker threads (libs/twin's FleetScheduler, `workers:` one per core by default), each worker on its
// own absolute deadlines. This file is wiring: what arrives goes to the scheduler, what the twins hand out goes
// to the bus (from the worker threads: the writer, events and health are thread-safe).
#include <cmath>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero/error.hpp"
#include "vdt/app/realtime.hpp"
#include "vdt/bus/filtered_reader.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/runtime/health.hpp"
#include "vdt/runtime/service.hpp"
#include "vdt/twin/fleet.hpp"
#include "vdt/twin/fleet_scheduler.hpp"
#include "vdt/vehicle/load_parameters.hpp"

namespace {
namespace msg = vdt::msg;
namespace tw = vdt::twin;

struct Config {
  bool lockstep = false;
  double state_rate_hz = 100.0;
  double control_rate_hz = 500.0;  // a multiple of the 100 Hz state rate, so states leave on a 10 ms grid
  double duration_s = 0.0;         // 0: until stopped
  unsigned workers = 0;            // 0: one per core
  int realtime_priority = 0;       // SCHED_FIFO priority of the workers; 0: the default policy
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
  if (const double ratio = c.control_rate_hz / c.state_rate_hz; std::abs(ratio - std::round(ratio)) > 1e-9)
    s.child("control_rate_hz").fail("must be a whole multiple of state_rate_hz (" + std::to_string(c.state_rate_hz) +
                                    " Hz), so states leave on an even grid");
  if (const std::string w = s.get<std::string>("workers", "auto"); w != "auto") {
    const auto node = s.child("workers");
    const int n = node.as<int>();
    if (n < 1 || n > 256) node.fail("between 1 and 256 worker threads, or auto (one per core)");
    c.workers = static_cast<unsigned>(n);
  }
  c.realtime_priority = static_cast<int>(s.get_in("realtime_priority", 0, 99, 0));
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

// Which twins cannot keep up: DEGRADED naming them (the D2P gateway holds each vehicle by its own twin's state
// age, so one late twin does not stop the fleet), RUNNING again once every worker has gone 10 s without a stall.
class BusHealth : public tw::FleetHealth {
 public:
  explicit BusHealth(vdt::runtime::ServiceContext& ctx) : ctx_(ctx) {}
  void behind(const std::vector<std::string>& vehicles, const std::string& detail) override {
    if (vehicles.empty()) {
      ctx_.log().info("twin.all_keeping_up", {});
      ctx_.set_health(msg::SERVICE_STATE_RUNNING, "");
    } else {
      ctx_.log().warn("twin.degraded", {{"reason", detail}});
      ctx_.set_health(msg::SERVICE_STATE_DEGRADED, detail);
    }
  }

 private:
  vdt::runtime::ServiceContext& ctx_;
};

// Once, when the twins start: the policy each worker runs under. A refused real-time request is a warning on
// the event topic too, since the twins' deadlines then depend on how busy the host is.
void report_scheduling(vdt::runtime::ServiceContext& ctx, const tw::FleetScheduler& twins, int asked) {
  std::string policies;
  bool refused = false;
  for (const auto& w : twins.stats()) {
    policies += (policies.empty() ? "" : "; ") + w.scheduling;
    refused = refused || (asked > 0 && !vdt::app::is_realtime(w.scheduling));
  }
  if (!refused) {
    ctx.log().info("twins.scheduling", {{"workers", policies}});
    return;
  }
  ctx.log().warn("twins.scheduling", {{"workers", policies}});
  ctx.event(msg::SEVERITY_WARNING, "twins.not_realtime",
            "realtime_priority " + std::to_string(asked) + " was refused; the twins run on the default policy");
}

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

    // Observers that ask for one vehicle (vdt echo --vehicle) use the bus's vehicle filter; with it registered
    // here the writer can filter for them where Fast DDS filters on the writer side (docs/FLEET.md).
    vdt::bus::enable_vehicle_filter(ctx.bus());
    vdt::bus::Writer<msg::VehicleState> states(ctx.bus(), vdt::bus::topics::twin_state);
    BusOutput output(ctx, states);
    BusHealth health(ctx);
    tw::SchedulerConfig sc;
    sc.fleet = std::move(fc);
    sc.workers = config.workers;
    sc.lockstep = config.lockstep;
    sc.duration_s = config.duration_s;
    sc.realtime_priority = config.realtime_priority;
    tw::FleetScheduler twins(sc, output, health);
    ctx.log().info("twins.workers", {{"workers", twins.workers()}, {"vehicles", config.vehicles.size()}});
    if (config.aerodb_file) {
      auto db = std::make_shared<const vdt::aero::AeroDb>(vdt::aero::read_aerodb(*config.aerodb_file));
      const std::string id = db->info().id;
      twins.offer({db, "sha256:" + vdt::aero::content_checksum(*db)});
      twins.set_active(id);
    }

    // Inputs go to the scheduler straight from the listener threads; each worker applies its own between steps.
    // Verified databases are parsed here, so the workers only swap pointers.
    vdt::bus::Reader<msg::OperatorCommand> commands(
        ctx.bus(), vdt::bus::topics::operator_command, [&](const msg::OperatorCommand& c, const vdt::bus::SampleMeta& m) {
          if (m.valid_data) twins.command(c);
        });
    vdt::bus::Reader<msg::VehicleState> reanchors(
        ctx.bus(), vdt::bus::topics::twin_reanchor, [&](const msg::VehicleState& s, const vdt::bus::SampleMeta& m) {
          if (m.valid_data) twins.reanchor(s);
        });
    vdt::bus::Reader<msg::AeroDbSelection> selections(
        ctx.bus(), vdt::bus::topics::aerodb_selection, [&](const msg::AeroDbSelection& s, const vdt::bus::SampleMeta& m) {
          if (m.valid_data) twins.select(s);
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
                           twins.offer(tw::VerifiedAeroDb{db, c.checksum().c_str()});
                         } catch (const std::exception& e) {
                           ctx.log().error("aerodb.rejected", {{"db", std::string(c.db_id().c_str())}, {"reason", e.what()}});
                           ctx.event(msg::SEVERITY_ERROR, "aerodb.rejected", e.what());
                         }
                       });
      announcements.emplace(ctx.bus(), vdt::bus::topics::aerodb,
                            [&](const msg::AeroDbAnnouncement& a, const vdt::bus::SampleMeta& m) {
                              if (m.valid_data && a.active()) twins.set_active(a.db_id().c_str());
                              if (!m.valid_data && m.instance_state == vdt::bus::InstanceState::Disposed)
                                twins.withdraw(a.db_id().c_str());
                            });
      ctx.set_health(msg::SERVICE_STATE_STARTING, "waiting for " + twins.waiting_for());
    }

    twins.start();
    bool was_started = false;
    while (!ctx.stop().stop_requested() && !twins.finished()) {
      if (!was_started && twins.started()) {
        was_started = true;
        report_scheduling(ctx, twins, config.realtime_priority);
        ctx.set_health(msg::SERVICE_STATE_RUNNING, "");
      }
      ctx.stop().wait_for(std::chrono::milliseconds(was_started ? 100 : 20));
    }
    twins.stop();
    // The run's figures, for operators and for bench/fleet (which reads this line).
    std::uint64_t stalls = 0, missed = 0, late_steps = 0, rounds = 0;
    vdt::twin::LatenessHistogram lateness;
    for (const auto& w : twins.stats()) {
      stalls += w.stalls;
      missed += w.missed_deadlines;
      late_steps += w.late_steps;
      rounds += w.state_rounds;
      lateness.merge(w.state_lateness);
    }
    ctx.log().info("twins.stopped", {{"workers", twins.workers()},
                                     {"state_rounds", rounds},
                                     {"stalls", stalls},
                                     {"missed_deadlines", missed},
                                     {"late_control_steps", late_steps},
                                     {"state_lateness_p99_ms", static_cast<double>(lateness.quantile_ns(0.99)) * 1e-6},
                                     {"state_lateness_max_ms", static_cast<double>(lateness.max_ns()) * 1e-6}});
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
