#include "runner.hpp"
#include "signing_setup.hpp"
#include "text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "vdt/bus/reader.hpp"

namespace vdt::scenario {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

}  // namespace

Runner::Runner(runtime::ServiceContext& ctx, const ScenarioConfig& cfg, fs::path run_dir, fs::path bin_dir)
    : ctx_(ctx), cfg_(cfg), run_dir_(std::move(run_dir)), bin_dir_(std::move(bin_dir)) {}

void Runner::say(const std::string& line) {
  std::printf("scenario: %s\n", line.c_str());
  std::fflush(stdout);
}

Child& Runner::start(const std::string& program, std::vector<std::string> args) {
  const auto earlier = std::count_if(children_.begin(), children_.end(), [&](const auto& c) { return c->name() == program; });
  const std::string log = earlier == 0 ? program + ".log" : program + "." + std::to_string(earlier + 1) + ".log";
  children_.push_back(std::make_unique<Child>(program, bin_dir_ / program, args, run_dir_ / log));
  say("started " + program + " (pid " + std::to_string(children_.back()->pid()) + ", log " +
      children_.back()->log_file().string() + ")");
  return *children_.back();
}

Child* Runner::child(const std::string& name) {
  for (auto it = children_.rbegin(); it != children_.rend(); ++it)
    if ((*it)->name() == name) return it->get();
  return nullptr;
}

bool Runner::all_alive() {
  for (auto& c : children_)
    if (!c->killed_as_fault() && !c->running()) {
      failures_.push_back(c->name() + " exited early with " + std::to_string(*c->exit_code()) + " (log " +
                          c->log_file().string() + ")");
      return false;
    }
  return true;
}

int Runner::start_vehicle_sim() {
  const fs::path sim_config = cfg_.signing ? write_signed_vehicle_sim_config(cfg_.vehicle_sim_config, run_dir_, cfg_.vehicle_id)
                                           : cfg_.vehicle_sim_config;
  auto& sim = start("vehicle-sim", {"--config", sim_config.string(), "--port", std::to_string(cfg_.aircraft_port)});
  int port = -1;
  const std::regex re(R"(link\.open.*port[=":]+\s*(\d+))");
  wait_until(
      [&] {
        std::smatch m;
        const auto text = read_text(sim.log_file());
        if (std::regex_search(text, m, re)) port = std::stoi(m[1].str());
        return port > 0;
      },
      cfg_.health_timeout_s, "vehicle-sim to open its link");
  return port;
}

fs::path Runner::gateway_config_for(int port) {
  YAML::Node root = YAML::LoadFile(cfg_.gateway_config.string());
  for (auto v : root["d2p_gateway"]["vehicles"])
    if (v["vehicle_id"].as<std::string>() == cfg_.vehicle_id) {
      v["aircraft"]["port"] = port;
      if (cfg_.signing) sign_gateway_vehicle(v, run_dir_, cfg_.vehicle_id);
    }
  const auto out = run_dir_ / "d2p-gateway.yaml";
  std::ofstream(out) << "# made by vdt-scenario from " << cfg_.gateway_config.string() << "\n" << root << "\n";
  return out;
}

std::string Runner::not_running(const std::vector<std::pair<std::string, pid_t>>& services) {
  std::lock_guard lock(obs_.mutex);
  return not_running_in(obs_.health, services);
}

msg::EngagementState Runner::engagement() {
  std::lock_guard lock(obs_.mutex);
  return obs_.have_link ? obs_.link.engagement() : msg::ENGAGEMENT_DISENGAGED;
}

// Engaged windows and link changes, stamped by the gateway (same host clock).
void Runner::on_link_status(const msg::LinkStatus& l) {
  std::lock_guard lock(obs_.mutex);
  const bool engaged = l.engagement() == msg::ENGAGEMENT_ENGAGED;
  const bool was_engaged = obs_.have_link && obs_.link.engagement() == msg::ENGAGEMENT_ENGAGED;
  if (!obs_.have_link || l.engagement() != obs_.link.engagement())
    say("engagement " + std::string(msg::reflect::enum_name(l.engagement())));
  if (!obs_.have_link || l.link_up() != obs_.link.link_up() || engaged != was_engaged)
    obs_.link_events.push_back({l.stamp_ns(), l.link_up(), engaged});
  if (engaged && !was_engaged) obs_.engaged_since_ns = l.stamp_ns();
  if (!engaged && obs_.engaged_since_ns) {
    metrics_.add_window(*obs_.engaged_since_ns, l.stamp_ns());
    obs_.engaged_since_ns.reset();
  }
  obs_.link = l;
  obs_.have_link = true;
}

void Runner::progress(const std::string& step, double t) {
  std::lock_guard lock(obs_.mutex);
  char line[320];
  const auto& tp = obs_.twin.position_ned_m();
  const auto& pp = obs_.physical.position_ned_m();
  std::snprintf(line, sizeof line,
                "t=%5.1fs %-10s twin NED (%6.2f %6.2f %6.2f)  aircraft (%6.2f %6.2f %6.2f)  %s%s  %.1f Hz  sync %.2f m", t,
                step.c_str(), tp.x(), tp.y(), tp.z(), pp.x(), pp.y(), pp.z(),
                std::string(msg::reflect::enum_name(obs_.link.engagement())).c_str(),
                obs_.link.link_up() ? "" : " LINK DOWN", obs_.link.setpoint_rate_hz(), obs_.link.sync_position_error_m());
  say(line);
}

void Runner::request(msg::EngagementAction action) {
  msg::EngagementCommand e;
  e.vehicle_id(cfg_.vehicle_id);
  e.sequence_number(++engage_sequence_);
  e.stamp_ns(wall_clock_ns());
  e.operator_id(cfg_.operator_id);
  e.action(action);
  if (!engage_writer_->write(e)) failures_.push_back("engagement command " + std::to_string(engage_sequence_) + " not written");
}

bool Runner::engage_aircraft(double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  // The gateway refuses an ENGAGE without telemetry: wait for the link first (after an outage it takes a beat).
  while (Clock::now() < end && all_alive() && !ctx_.stop().stop_requested()) {
    {
      std::lock_guard lock(obs_.mutex);
      if (obs_.have_link && obs_.link.link_up()) break;
    }
    std::this_thread::sleep_for(20ms);
  }
  auto rejections = [&] {
    std::lock_guard lock(obs_.mutex);
    return obs_.engage_rejections;
  };
  while (Clock::now() < end && all_alive() && !ctx_.stop().stop_requested()) {
    const int rejected_before = rejections();
    request(msg::ENGAGEMENT_ACTION_ENGAGE);
    // The whole PX4 order (pre-stream, Offboard, arm) takes a few seconds; ENGAGE again if it fell back, or
    // a second after a refusal (e.g. the aircraft's first HEARTBEAT, at 1 Hz, had not come yet).
    auto attempt_end = std::min(end, Clock::now() + 8s);
    while (Clock::now() < attempt_end && all_alive()) {
      if (engagement() == msg::ENGAGEMENT_ENGAGED) return true;
      if (rejections() > rejected_before) attempt_end = std::min(attempt_end, Clock::now() + 1s);
      std::this_thread::sleep_for(20ms);
    }
  }
  // What a look at the bus needs first: did the ENGAGE have a gateway to go to, and where did it stop.
  failures_.push_back("the aircraft was not engaged within " + number(timeout_s) + " s (" +
                      std::to_string(engage_sequence_) + " engagement command(s) sent in the run, " +
                      std::to_string(engage_writer_->matched_readers()) +
                      " engagement-command reader(s) matched, gateway " +
                      std::string(msg::reflect::enum_name(engagement())) + ")");
  return false;
}

// Before anything stops, so that the recording holds the disengagement too: Land if the aircraft is on the
// ground already (it stays there), Hold if it is airborne (never an unasked landing). On the ground the
// recording then goes on until the aircraft has disarmed, so that it ends with the flight over.
void Runner::disengage_at_end() {
  if (!child("d2p-gateway") || !child("d2p-gateway")->running()) return;
  bool on_ground;
  {
    std::lock_guard lock(obs_.mutex);
    on_ground = obs_.have_physical && obs_.physical.landed_state() == msg::LANDED_STATE_ON_GROUND;
  }
  if (engagement() != msg::ENGAGEMENT_DISENGAGED) {
    say(std::string("disengaging to ") + (on_ground ? "Land (on the ground)" : "Hold"));
    request(on_ground ? msg::ENGAGEMENT_ACTION_DISENGAGE_LAND : msg::ENGAGEMENT_ACTION_DISENGAGE_HOLD);
    const auto end = Clock::now() + 5s;
    while (Clock::now() < end && engagement() != msg::ENGAGEMENT_DISENGAGED) std::this_thread::sleep_for(20ms);
    if (engagement() != msg::ENGAGEMENT_DISENGAGED) failures_.push_back("the gateway did not disengage within 5 s");
  }
  if (on_ground) wait_for_disarm();
  std::this_thread::sleep_for(300ms);  // the recorder writes what it has received
}

// A landed aircraft disarms by itself (COM_DISARM_LAND after touchdown, 2 s in config/vehicle-sim.yaml, seen
// through the 1 Hz HEARTBEAT); 8 s covers both with room.
void Runner::wait_for_disarm() {
  auto armed = [this] {
    std::lock_guard lock(obs_.mutex);
    return obs_.have_physical && obs_.physical.armed();
  };
  const auto begin = Clock::now();
  while (Clock::now() - begin < 8s && armed()) std::this_thread::sleep_for(20ms);
  if (armed()) {
    failures_.push_back("the aircraft was still armed 8 s after the flight ended on the ground");
    return;
  }
  say("aircraft disarmed on the ground (" + number(std::chrono::duration<double>(Clock::now() - begin).count()) +
      " s after the end of the flight)");
}

void Runner::stop_all() {
  stop_children(children_, cfg_.stop_timeout_s, failures_, [this](const std::string& line) { say(line); });
}

int Runner::run() {
  fs::create_directories(run_dir_ / "recording");
  say("run directory " + run_dir_.string());
  t0_ = Clock::now();
  const int port = start_vehicle_sim();
  if (port <= 0) {
    stop_all();
    write_report(metrics_.summary());
    return 1;
  }
  say("aircraft on udp 127.0.0.1:" + std::to_string(port));
  int gateway_port = port;
  if (cfg_.link_relay) {
    relay_.emplace(static_cast<uint16_t>(port));
    gateway_port = relay_->gateway_port();
    say("link relay on udp 127.0.0.1:" + std::to_string(gateway_port) + " (the gateway's aircraft endpoint)");
  }
  gateway_config_ = gateway_config_for(gateway_port);
  bounds_ = read_fault_bounds(cfg_.vehicle_sim_config, cfg_.gateway_config, cfg_.fault_margin_s);

  bus::Reader<msg::ServiceHealth> health(ctx_.bus(), bus::topics::service_health,
                                         [&](const msg::ServiceHealth& h, const bus::SampleMeta& m) {
                                           if (!m.valid_data) return;
                                           std::lock_guard lock(obs_.mutex);
                                           obs_.health[h.service().to_string()] = {h.pid(), h.state()};
                                         });
  bus::Reader<msg::LinkStatus> link(ctx_.bus(), bus::topics::link_status,
                                    [&](const msg::LinkStatus& l, const bus::SampleMeta& m) {
                                      if (m.valid_data && l.vehicle_id() == cfg_.vehicle_id) on_link_status(l);
                                    });
  bus::Reader<msg::VehicleState> twin(ctx_.bus(), bus::topics::twin_state,
                                      [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                        if (!m.valid_data || s.vehicle_id() != cfg_.vehicle_id) return;
                                        metrics_.add_twin(sample_of(s));
                                        std::lock_guard lock(obs_.mutex);
                                        obs_.twin = s;
                                        obs_.have_twin = true;
                                      });
  bus::Reader<msg::VehicleState> physical(ctx_.bus(), bus::topics::physical_state,
                                          [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                            if (!m.valid_data || s.vehicle_id() != cfg_.vehicle_id) return;
                                            metrics_.add_physical(sample_of(s));
                                            std::lock_guard lock(obs_.mutex);
                                            obs_.physical = s;
                                            obs_.have_physical = true;
                                          });
  bus::Reader<msg::ControlSetpoint> setpoints(
      ctx_.bus(), bus::topics::control_setpoint, [&](const msg::ControlSetpoint& s, const bus::SampleMeta& m) {
        if (!m.valid_data || s.vehicle_id() != cfg_.vehicle_id) return;
        metrics_.add_setpoint({s.stamp_ns(), s.twin_stamp_ns()});
        std::lock_guard lock(obs_.mutex);
        obs_.setpoint_stamps.push_back(s.stamp_ns());
      });
  bus::Reader<msg::Event> events(ctx_.bus(), bus::topics::event, [&](const msg::Event& e, const bus::SampleMeta& m) {
    if (!m.valid_data || e.severity() < msg::SEVERITY_WARNING) return;
    if (std::string(e.code().c_str()) == "engage.rejected") {
      std::lock_guard lock(obs_.mutex);
      ++obs_.engage_rejections;
    }
    say("event " + std::string(e.code().c_str()) + " from " + std::string(e.source().c_str()) + ": " + std::string(e.text().c_str()));
  });
  bus::Writer<msg::OperatorCommand> commands(ctx_.bus(), bus::topics::operator_command);
  engage_writer_.emplace(ctx_.bus(), bus::topics::engagement_command);

  auto& aerodb = start("aerodb-service", {"--config", cfg_.aerodb_config.string()});
  auto& fd = start("flight-dynamics", {"--config", cfg_.flight_dynamics_config.string()});
  auto& gw = start("d2p-gateway", {"--config", gateway_config_.string()});
  auto& rec = start("recorder", {"--config", cfg_.recorder_config.string(), "--output-dir", (run_dir_ / "recording").string()});
  std::vector<std::pair<std::string, pid_t>> services{
      {"aerodb-service", aerodb.pid()}, {"flight-dynamics", fd.pid()}, {"d2p-gateway", gw.pid()}, {"recorder", rec.pid()}};
  if (cfg_.vr_renderer_config) {  // the view attached: it keeps a few frames of the flight (issue 14)
    auto& vr = start("vr-renderer", {"--config", cfg_.vr_renderer_config->string(), "--port", "0", "--save-frames",
                                     (run_dir_ / "frames").string(), "--save-max", std::to_string(cfg_.renderer_frames)});
    services.emplace_back("vr-renderer", vr.pid());
  }

  bool ready = wait_until([&] { return not_running(services).empty(); }, cfg_.health_timeout_s,
                          "every service to report RUNNING", [&] { return not_running(services); });
  ready = ready && wait_until(
                       [&] {
                         std::lock_guard lock(obs_.mutex);
                         return obs_.have_twin && obs_.have_link && obs_.link.link_up();
                       },
                       cfg_.health_timeout_s, "the twin state and the aircraft link");
  if (ready) {
    say("all parts healthy; engaging");
    if (engage_aircraft(cfg_.engage_timeout_s)) {
      say("engaged; flying the script");
      fly(commands);
      progress("done", std::chrono::duration<double>(Clock::now() - t0_).count());
    }
  }
  disengage_at_end();
  {
    std::lock_guard lock(obs_.mutex);
    if (obs_.engaged_since_ns) metrics_.add_window(*obs_.engaged_since_ns, wall_clock_ns());
    obs_.engaged_since_ns.reset();
  }
  const auto measured = metrics_.summary();
  stop_all();
  write_report(measured);
  say("report: " + (run_dir_ / "scenario_summary.md").string() + " (plots in " + (run_dir_ / "report").string() + ")");
  for (const auto& f : failures_) say("FAILED: " + f);
  return failures_.empty() ? 0 : 1;
}

}  // namespace vdt::scenario
