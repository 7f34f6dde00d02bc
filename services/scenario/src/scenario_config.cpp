#include "scenario_config.hpp"

#include <cmath>
#include <stdexcept>

#include "loss_process.hpp"

namespace vdt::scenario {

namespace {
constexpr StepKind kAllKinds[] = {StepKind::Takeoff,     StepKind::Velocity,   StepKind::Hold,
                                  StepKind::Land,        StepKind::Engage,     StepKind::AircraftLand,
                                  StepKind::KillTwin,    StepKind::KillGateway, StepKind::LinkOutage,
                                  StepKind::LinkDegrade, StepKind::FreezeTwin,  StepKind::BusLoss};

bool is_fault(StepKind k) {
  return k == StepKind::KillTwin || k == StepKind::KillGateway || k == StepKind::LinkOutage ||
         k == StepKind::LinkDegrade || k == StepKind::FreezeTwin || k == StepKind::BusLoss;
}
}  // namespace

std::string_view name(StepKind k) {
  switch (k) {
    case StepKind::Takeoff: return "takeoff";
    case StepKind::Velocity: return "velocity";
    case StepKind::Hold: return "hold";
    case StepKind::Land: return "land";
    case StepKind::Engage: return "engage";
    case StepKind::AircraftLand: return "aircraft_land";
    case StepKind::KillTwin: return "kill_twin";
    case StepKind::KillGateway: return "kill_gateway";
    case StepKind::LinkOutage: return "link_outage";
    case StepKind::LinkDegrade: return "link_degrade";
    case StepKind::FreezeTwin: return "freeze_twin";
    case StepKind::BusLoss: return "bus_loss";
  }
  return "?";
}

ScenarioConfig read_scenario(const config::Node& root) {
  ScenarioConfig c;
  auto s = root.child("scenario");
  c.vehicle_id = s.get<std::string>("vehicle_id");
  if (c.vehicle_id.empty() || c.vehicle_id.size() > 32) s.child("vehicle_id").fail("1 to 32 characters");
  c.operator_id = s.get<std::string>("operator_id", c.operator_id);
  auto svc = s.child("services");
  c.vehicle_sim_config = svc.get_path("vehicle_sim");
  c.aerodb_config = svc.get_path("aerodb_service");
  c.flight_dynamics_config = svc.get_path("flight_dynamics");
  c.gateway_config = svc.get_path("d2p_gateway");
  c.recorder_config = svc.get_path("recorder");
  if (svc.has("vr_renderer")) c.vr_renderer_config = svc.get_path("vr_renderer");
  if (auto r = s.find("renderer")) c.renderer_frames = static_cast<int>(r->get_in("save_max", 1, 1000, c.renderer_frames));
  if (auto f = s.find("fleet")) {
    FleetOptions o;
    o.count = static_cast<int>(f->get_in("count", 1, 100, o.count));
    o.id_prefix = f->get<std::string>("id_prefix", o.id_prefix);
    if (o.id_prefix.empty() || o.id_prefix.size() > 28) f->child("id_prefix").fail("1 to 28 characters");
    if (f->has("spacing_ned_m")) {
      auto v = f->get<std::vector<double>>("spacing_ned_m");
      if (v.size() != 3) f->child("spacing_ned_m").fail("expected [north, east, down]");
      if (v[2] != 0.0) f->child("spacing_ned_m").fail("every aircraft starts on the ground: down must be 0");
      for (int i = 0; i < 3; ++i) o.spacing_ned_m[i] = v[static_cast<size_t>(i)];
      if (std::hypot(v[0], v[1]) < 5.0) f->child("spacing_ned_m").fail("at least 5 m apart (a KP-2 spans 3 m)");
    }
    o.report_plots_max = static_cast<int>(f->get_in("report_plots_max", 0, 100, o.report_plots_max));
    c.fleet = o;
  }
  c.aircraft_port = static_cast<int>(s.get_in("aircraft_port", 0, 65535, c.aircraft_port));
  if (auto t = s.find("timing")) {
    c.health_timeout_s = t->get_in("health_timeout_s", 1, 600, c.health_timeout_s);
    c.engage_timeout_s = t->get_in("engage_timeout_s", 1, 600, c.engage_timeout_s);
    c.stop_timeout_s = t->get_in("stop_timeout_s", 1, 600, c.stop_timeout_s);
    c.command_resend_s = t->get_in("command_resend_s", 0.05, 60, c.command_resend_s);
    c.fault_margin_s = t->get_in("fault_margin_s", 0.0, 30, c.fault_margin_s);
  }
  if (auto l = s.find("link")) c.link_relay = l->get<bool>("relay", c.link_relay);
  c.signing = s.get<bool>("signing", c.signing);
  for (const auto& e : s.child("steps").elements()) {
    Step st;
    const auto kind = e.get_choice("kind", {"takeoff", "velocity", "hold", "land", "engage", "aircraft_land",
                                            "kill_twin", "kill_gateway", "link_outage", "link_degrade",
                                            "freeze_twin", "bus_loss"});
    for (StepKind k : kAllKinds)
      if (name(k) == kind) st.kind = k;
    if (c.fleet) {
      // Every twin lives in one flight-dynamics and every link in one gateway: a fleet's fault is one link.
      if (st.kind == StepKind::KillTwin || st.kind == StepKind::KillGateway || st.kind == StepKind::FreezeTwin ||
          st.kind == StepKind::BusLoss)
        e.child("kind").fail(kind + " would hit every vehicle of the fleet (one process, one bus for all): use link_outage "
                                    "or link_degrade with vehicle: N");
      if (st.kind == StepKind::AircraftLand) e.child("kind").fail("aircraft_land is not supported in a fleet");
      if (e.has("vehicle")) {
        st.vehicle = static_cast<int>(e.get_in("vehicle", 1, c.fleet->count));
        if (!is_fault(st.kind) && st.kind != StepKind::Engage)
          e.child("vehicle").fail("only fault and engage steps aim at one vehicle; operator steps go to all");
      } else if (is_fault(st.kind)) {
        e.child("kind").fail(kind + " in a fleet needs vehicle: N (1.." + std::to_string(c.fleet->count) + ")");
      }
    } else if (e.has("vehicle")) {
      e.child("vehicle").fail("only a fleet scenario (fleet:) has several vehicles");
    } else if (is_fault(st.kind) && !c.link_relay) {
      e.child("kind").fail(kind + " is judged at the aircraft's side of the link: set link: {relay: true}");
    }
    st.name = e.get<std::string>("name", kind);
    st.duration_s = e.get_in("duration_s", 0.1, 3600);
    if (st.kind == StepKind::Takeoff) st.altitude_m = e.get_in("altitude_m", 0.5, 120);
    if (st.kind == StepKind::LinkDegrade) {
      st.loss_ratio = e.get_in("loss_ratio", 0.0, 0.95, 0.0);
      if (e.find("burst_length")) {
        st.burst_length = e.get_in("burst_length", 1.0, 10000.0);
        try {
          (void)LossProcess(st.loss_ratio, st.burst_length);  // the model's own rule, reported at the key
        } catch (const std::invalid_argument& why) {
          e.child("burst_length").fail(why.what());
        }
      }
      st.delay_s = e.get_in("delay_s", 0.0, 2.0, 0.0);
      st.jitter_s = e.get_in("jitter_s", 0.0, 2.0, 0.0);
    }
    if (st.kind == StepKind::KillGateway) st.restart = e.get<bool>("restart", false);
    if (st.kind == StepKind::BusLoss) st.loss_ratio = e.get_in("loss_ratio", 0.01, 0.9);
    if (st.kind == StepKind::Velocity) {
      auto v = e.get<std::vector<double>>("velocity_ned_mps");
      if (v.size() != 3) e.child("velocity_ned_mps").fail("expected [north, east, down]");
      for (int i = 0; i < 3; ++i) st.velocity_ned_mps[i] = v[static_cast<size_t>(i)];
    }
    c.steps.push_back(st);
  }
  if (c.steps.empty()) s.child("steps").fail("list at least one step");
  return c;
}

}  // namespace vdt::scenario
