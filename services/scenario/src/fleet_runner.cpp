#include "fleet_runner.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "text.hpp"
#include "vdt/bus/reader.hpp"

namespace vdt::scenario {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// A path value of a copied config made absolute against the original file's folder (the copy lives in the
// run directory, where the original's relative paths would point nowhere).
void absolutize(YAML::Node node, const std::string& key, const fs::path& dir) {
  if (!node.IsMap() || !node[key] || !node[key].IsScalar()) return;
  const fs::path p = node[key].as<std::string>();
  if (p.is_relative()) node[key] = (dir / p).lexically_normal().string();
}

YAML::Node vector3(const double* v) {
  YAML::Node n;
  for (int i = 0; i < 3; ++i) n.push_back(v[i]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

fs::path write_yaml(const fs::path& out, const fs::path& from, const YAML::Node& root) {
  std::ofstream(out) << "# made by vdt-scenario (fleet) from " << from.string() << "\n" << root << "\n";
  return out;
}

std::optional<int> field(const std::string& line, const char* key) {
  std::smatch m;
  const std::regex re(std::string("\\b") + key + R"([=":]+\s*(\d+))");
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return std::stoi(m[1].str());
}

}  // namespace

FleetRunner::FleetRunner(runtime::ServiceContext& ctx, const ScenarioConfig& cfg, fs::path run_dir, fs::path bin_dir)
    : ctx_(ctx), cfg_(cfg), fleet_(*cfg.fleet), run_dir_(std::move(run_dir)), bin_dir_(std::move(bin_dir)) {
  for (int i = 1; i <= fleet_.count; ++i) {
    auto v = std::make_unique<FleetVehicle>();
    v->index = i;
    v->id = fleet_.id_prefix + std::to_string(i);
    for (int k = 0; k < 3; ++k) v->start_ned[k] = (i - 1) * fleet_.spacing_ned_m[k];
    vehicles_.push_back(std::move(v));
  }
}

void FleetRunner::say(const std::string& line) {
  std::printf("scenario: %s\n", line.c_str());
  std::fflush(stdout);
}

void FleetRunner::fail(FleetVehicle& v, const std::string& why) {
  v.failures.push_back(why);
  failures_.push_back(v.id + ": " + why);
}

Child& FleetRunner::start(const std::string& program, std::vector<std::string> args) {
  children_.push_back(std::make_unique<Child>(program, bin_dir_ / program, args, run_dir_ / (program + ".log")));
  say("started " + program + " (pid " + std::to_string(children_.back()->pid()) + ", log " +
      children_.back()->log_file().string() + ")");
  return *children_.back();
}

bool FleetRunner::all_alive() {
  for (auto& c : children_)
    if (!c->killed_as_fault() && !c->running()) {
      failures_.push_back(c->name() + " exited early with " + std::to_string(*c->exit_code()) + " (log " +
                          c->log_file().string() + ")");
      return false;
    }
  return true;
}

FleetVehicle* FleetRunner::find(const std::string& id) {
  for (auto& v : vehicles_)
    if (v->id == id) return v.get();
  return nullptr;
}

// vehicle-sim's config with the fleet's instances: count, spawn spacing, the base port (0: each a free one).
fs::path FleetRunner::write_vehicle_sim_config() {
  YAML::Node root = YAML::LoadFile(cfg_.vehicle_sim_config.string());
  const fs::path dir = fs::absolute(cfg_.vehicle_sim_config).parent_path();
  YAML::Node s = root["vehicle_sim"];
  absolutize(s, "vehicle_file", dir);
  absolutize(s, "gains_file", dir);
  if (s["signing"]) absolutize(s["signing"], "key_file", dir);
  if (s["vehicles"])
    for (auto e : s["vehicles"])
      if (e["signing"]) absolutize(e["signing"], "key_file", dir);
  s["link"]["port"] = cfg_.aircraft_port;
  s["instances"]["count"] = fleet_.count;
  s["instances"]["spawn_step_ned_m"] = vector3(fleet_.spacing_ned_m);
  return write_yaml(run_dir_ / "vehicle-sim.yaml", cfg_.vehicle_sim_config, root);
}

// flight-dynamics' config with one twin per vehicle, each a copy of the file's first at its start offset.
fs::path FleetRunner::write_flight_dynamics_config() {
  YAML::Node root = YAML::LoadFile(cfg_.flight_dynamics_config.string());
  const fs::path dir = fs::absolute(cfg_.flight_dynamics_config).parent_path();
  YAML::Node s = root["flight_dynamics"];
  absolutize(s, "gains", dir);
  absolutize(s, "aerodb_file", dir);
  const YAML::Node first = YAML::Clone(s["vehicles"][0]);
  absolutize(first, "parameters", dir);
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& v : vehicles_) {
    YAML::Node e = YAML::Clone(first);
    e["id"] = v->id;
    e["start_ned_m"] = vector3(v->start_ned);
    list.push_back(e);
  }
  s["vehicles"] = list;
  return write_yaml(run_dir_ / "flight-dynamics.yaml", cfg_.flight_dynamics_config, root);
}

// d2p-gateway's config with one aircraft per vehicle: its port (or its relay's) and its system id.
fs::path FleetRunner::write_gateway_config() {
  YAML::Node root = YAML::LoadFile(cfg_.gateway_config.string());
  const fs::path dir = fs::absolute(cfg_.gateway_config).parent_path();
  YAML::Node s = root["d2p_gateway"];
  if (s["signing"]) absolutize(s["signing"], "key_file", dir);
  const YAML::Node first = YAML::Clone(s["vehicles"][0]);
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& v : vehicles_) {
    YAML::Node e = YAML::Clone(first);
    e["vehicle_id"] = v->id;
    e["aircraft"]["port"] = v->gateway_port;
    e["aircraft"]["sysid"] = v->sysid;
    list.push_back(e);
  }
  s["vehicles"] = list;
  return write_yaml(run_dir_ / "d2p-gateway.yaml", cfg_.gateway_config, root);
}

fs::path FleetRunner::write_renderer_config() {
  YAML::Node root = YAML::LoadFile(cfg_.vr_renderer_config->string());
  const fs::path dir = fs::absolute(*cfg_.vr_renderer_config).parent_path();
  YAML::Node s = root["vr_renderer"];
  absolutize(s, "geometry_file", dir);
  s["vehicle_id"] = vehicles_.front()->id;
  return write_yaml(run_dir_ / "vr-renderer.yaml", *cfg_.vr_renderer_config, root);
}

// Each instance logs link.open with its instance number, system id and port.
bool FleetRunner::start_vehicle_sim() {
  auto& sim = start("vehicle-sim", {"--config", write_vehicle_sim_config().string()});
  int found = 0;
  wait_until(
      [&] {
        std::istringstream text(read_text(sim.log_file()));
        std::string line;
        found = 0;
        while (std::getline(text, line)) {
          if (line.find("link.open") == std::string::npos || line.find("offboard") == std::string::npos) continue;
          const auto instance = field(line, "instance"), sysid = field(line, "sysid"), port = field(line, "port");
          if (!instance || !sysid || !port || *instance >= fleet_.count) continue;
          auto& v = *vehicles_[static_cast<size_t>(*instance)];
          v.sysid = *sysid;
          v.aircraft_port = *port;
          ++found;
        }
        return found == fleet_.count;
      },
      cfg_.health_timeout_s, "vehicle-sim to open the link of each of its " + std::to_string(fleet_.count) + " aircraft",
      [&] { return std::to_string(found) + " opened"; });
  return found == fleet_.count;
}

std::string FleetRunner::not_running(const std::vector<std::pair<std::string, pid_t>>& services) {
  // A fleet loads a 2-core host: a part that says DEGRADED (a twin late once, the recorder short of a few
  // samples) is up and flying; what it cost shows in the per-vehicle figures, which are what is judged.
  std::lock_guard lock(health_mutex_);
  return not_running_in(health_, services, true);
}

void FleetRunner::on_link_status(FleetVehicle& v, const msg::LinkStatus& l) {
  Observed& o = v.obs;
  std::lock_guard lock(o.mutex);
  const bool engaged = l.engagement() == msg::ENGAGEMENT_ENGAGED;
  const bool was_engaged = o.have_link && o.link.engagement() == msg::ENGAGEMENT_ENGAGED;
  if (!o.have_link || l.engagement() != o.link.engagement())
    say(v.id + " engagement " + std::string(msg::reflect::enum_name(l.engagement())));
  if (!o.have_link || l.link_up() != o.link.link_up() || engaged != was_engaged)
    o.link_events.push_back({l.stamp_ns(), l.link_up(), engaged});
  if (engaged && !was_engaged) o.engaged_since_ns = l.stamp_ns();
  if (!engaged && o.engaged_since_ns) {
    v.metrics.add_window(*o.engaged_since_ns, l.stamp_ns());
    o.engaged_since_ns.reset();
  }
  o.link = l;
  o.have_link = true;
}

msg::EngagementState FleetRunner::engagement(FleetVehicle& v) {
  std::lock_guard lock(v.obs.mutex);
  return v.obs.have_link ? v.obs.link.engagement() : msg::ENGAGEMENT_DISENGAGED;
}

void FleetRunner::request(FleetVehicle& v, msg::EngagementAction action) {
  msg::EngagementCommand e;
  e.vehicle_id(v.id);
  e.sequence_number(++engage_sequence_);
  e.stamp_ns(wall_clock_ns());
  e.operator_id(cfg_.operator_id);
  e.action(action);
  if (!engage_writer_->write(e)) fail(v, "engagement command " + std::to_string(engage_sequence_) + " not written");
}

// ENGAGE to each of `which` once its link is up; again 8 s later if it fell back, or 1 s after a refusal.
bool FleetRunner::engage(const std::vector<FleetVehicle*>& which, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  struct Attempt {
    Clock::time_point next{};
    int rejections = 0;
  };
  std::vector<Attempt> attempts(which.size());
  while (Clock::now() < end && all_alive() && !ctx_.stop().stop_requested()) {
    bool all = true;
    for (size_t i = 0; i < which.size(); ++i) {
      FleetVehicle& v = *which[i];
      if (engagement(v) == msg::ENGAGEMENT_ENGAGED) continue;
      all = false;
      bool link_up;
      int rejected;
      {
        std::lock_guard lock(v.obs.mutex);
        link_up = v.obs.have_link && v.obs.link.link_up();
        rejected = v.obs.engage_rejections;
      }
      if (!link_up) continue;
      if (rejected > attempts[i].rejections) {
        attempts[i].rejections = rejected;
        attempts[i].next = std::min(attempts[i].next, Clock::now() + 1s);
      }
      if (Clock::now() >= attempts[i].next) {
        request(v, msg::ENGAGEMENT_ACTION_ENGAGE);
        attempts[i].next = Clock::now() + 8s;
      }
    }
    if (all) return true;
    std::this_thread::sleep_for(20ms);
  }
  for (FleetVehicle* v : which)
    if (engagement(*v) != msg::ENGAGEMENT_ENGAGED)
      fail(*v, "not engaged within " + number(timeout_s) + " s (gateway " +
                   std::string(msg::reflect::enum_name(engagement(*v))) + ")");
  return false;
}

void FleetRunner::disengage_at_end() {
  std::vector<FleetVehicle*> engaged;
  for (auto& v : vehicles_) {
    if (engagement(*v) == msg::ENGAGEMENT_DISENGAGED) continue;
    bool on_ground;
    {
      std::lock_guard lock(v->obs.mutex);
      on_ground = v->obs.have_physical && v->obs.physical.landed_state() == msg::LANDED_STATE_ON_GROUND;
    }
    request(*v, on_ground ? msg::ENGAGEMENT_ACTION_DISENGAGE_LAND : msg::ENGAGEMENT_ACTION_DISENGAGE_HOLD);
    engaged.push_back(v.get());
  }
  if (engaged.empty()) return;
  say("disengaging " + std::to_string(engaged.size()) + " vehicle(s)");
  const auto end = Clock::now() + 5s;
  auto any_left = [&] {
    return std::any_of(engaged.begin(), engaged.end(),
                       [&](FleetVehicle* v) { return engagement(*v) != msg::ENGAGEMENT_DISENGAGED; });
  };
  while (Clock::now() < end && any_left()) std::this_thread::sleep_for(20ms);
  for (FleetVehicle* v : engaged)
    if (engagement(*v) != msg::ENGAGEMENT_DISENGAGED) fail(*v, "the gateway did not disengage it within 5 s");
  std::this_thread::sleep_for(300ms);  // the recorder writes what it has received
}

void FleetRunner::stop_all() {
  stop_children(children_, cfg_.stop_timeout_s, failures_, [this](const std::string& line) { say(line); });
}

// One line for the fleet: the engaged count, the lowest stream rate and the largest sync error the gateway reports.
void FleetRunner::progress(const std::string& step, double t) {
  int engaged = 0, up = 0;
  double min_rate = std::numeric_limits<double>::infinity(), max_sync = 0;
  std::string worst;
  for (auto& v : vehicles_) {
    std::lock_guard lock(v->obs.mutex);
    if (!v->obs.have_link) continue;
    const auto& l = v->obs.link;
    if (l.link_up()) ++up;
    if (l.engagement() != msg::ENGAGEMENT_ENGAGED) continue;
    ++engaged;
    if (l.setpoint_rate_hz() < min_rate) {
      min_rate = l.setpoint_rate_hz();
      worst = v->id;
    }
    max_sync = std::max(max_sync, static_cast<double>(l.sync_position_error_m()));
  }
  char line[256];
  std::snprintf(line, sizeof line, "t=%5.1fs %-10s %d/%d engaged, %d link(s) up, lowest rate %.1f Hz (%s), sync <= %.2f m",
                t, step.c_str(), engaged, fleet_.count, up, engaged ? min_rate : 0.0, worst.c_str(), max_sync);
  say(line);
}

int FleetRunner::run() {
  fs::create_directories(run_dir_ / "recording");
  say("run directory " + run_dir_.string() + "; a fleet of " + std::to_string(fleet_.count));
  t0_ = Clock::now();
  nlohmann::json per_vehicle = nlohmann::json::array();
  if (!start_vehicle_sim()) {
    stop_all();
    write_report(per_vehicle, {});
    return 1;
  }
  for (auto& v : vehicles_) {
    v->gateway_port = v->aircraft_port;
    const bool aimed_at =
        std::any_of(cfg_.steps.begin(), cfg_.steps.end(), [&](const Step& s) { return s.vehicle == v->index && s.kind != StepKind::Engage; });
    if (aimed_at) {
      v->relay = std::make_unique<LinkRelay>(static_cast<uint16_t>(v->aircraft_port));
      v->gateway_port = v->relay->gateway_port();
      say(v->id + ": link relay on udp 127.0.0.1:" + std::to_string(v->gateway_port) + " before the aircraft");
    }
  }
  const fs::path gateway_config = write_gateway_config();
  bounds_ = read_fault_bounds(cfg_.vehicle_sim_config, cfg_.gateway_config, cfg_.fault_margin_s);

  bus::Reader<msg::ServiceHealth> health(ctx_.bus(), bus::topics::service_health,
                                         [&](const msg::ServiceHealth& h, const bus::SampleMeta& m) {
                                           if (!m.valid_data) return;
                                           std::lock_guard lock(health_mutex_);
                                           health_[h.service().to_string()] = {h.pid(), h.state()};
                                         });
  bus::Reader<msg::LinkStatus> link(ctx_.bus(), bus::topics::link_status,
                                    [&](const msg::LinkStatus& l, const bus::SampleMeta& m) {
                                      if (!m.valid_data) return;
                                      if (auto* v = find(l.vehicle_id().to_string())) on_link_status(*v, l);
                                    });
  auto state_reader = [&](bool is_twin) {
    return [&, is_twin](const msg::VehicleState& s, const bus::SampleMeta& m) {
      if (!m.valid_data) return;
      auto* v = find(s.vehicle_id().to_string());
      if (!v) return;
      if (is_twin)
        v->metrics.add_twin(sample_of(s));
      else
        v->metrics.add_physical(sample_of(s));
      std::lock_guard lock(v->obs.mutex);
      (is_twin ? v->obs.twin : v->obs.physical) = s;
      (is_twin ? v->obs.have_twin : v->obs.have_physical) = true;
    };
  };
  bus::Reader<msg::VehicleState> twin(ctx_.bus(), bus::topics::twin_state, state_reader(true));
  bus::Reader<msg::VehicleState> physical(ctx_.bus(), bus::topics::physical_state, state_reader(false));
  bus::Reader<msg::ControlSetpoint> setpoints(
      ctx_.bus(), bus::topics::control_setpoint, [&](const msg::ControlSetpoint& s, const bus::SampleMeta& m) {
        if (!m.valid_data) return;
        auto* v = find(s.vehicle_id().to_string());
        if (!v) return;
        v->metrics.add_setpoint({s.stamp_ns(), s.twin_stamp_ns()});
        std::lock_guard lock(v->obs.mutex);
        v->obs.setpoint_stamps.push_back(s.stamp_ns());
      });
  bus::Reader<msg::Event> events(ctx_.bus(), bus::topics::event, [&](const msg::Event& e, const bus::SampleMeta& m) {
    if (!m.valid_data || e.severity() < msg::SEVERITY_WARNING) return;
    auto* v = find(e.vehicle_id().to_string());
    const std::string code = e.code().c_str();
    if (v && code == "engage.rejected") {
      std::lock_guard lock(v->obs.mutex);
      ++v->obs.engage_rejections;
    }
    if (v && (code == "safety.stop" || code.rfind("engagement.", 0) == 0)) {
      std::lock_guard lock(v->obs.mutex);
      v->last_stop_reason = code + ": " + e.text().c_str();
    }
    say("event " + std::string(e.code().c_str()) + " from " + std::string(e.source().c_str()) +
        (v ? " about " + v->id : std::string()) + ": " + std::string(e.text().c_str()));
  });
  bus::Writer<msg::OperatorCommand> commands(ctx_.bus(), bus::topics::operator_command);
  engage_writer_.emplace(ctx_.bus(), bus::topics::engagement_command);

  auto& aerodb = start("aerodb-service", {"--config", cfg_.aerodb_config.string()});
  auto& fd = start("flight-dynamics", {"--config", write_flight_dynamics_config().string()});
  auto& gw = start("d2p-gateway", {"--config", gateway_config.string()});
  auto& rec = start("recorder", {"--config", cfg_.recorder_config.string(), "--output-dir", (run_dir_ / "recording").string()});
  std::vector<std::pair<std::string, pid_t>> services{
      {"aerodb-service", aerodb.pid()}, {"flight-dynamics", fd.pid()}, {"d2p-gateway", gw.pid()}, {"recorder", rec.pid()}};
  if (cfg_.vr_renderer_config) {
    auto& vr = start("vr-renderer", {"--config", write_renderer_config().string(), "--port", "0", "--save-frames",
                                     (run_dir_ / "frames").string(), "--save-max", std::to_string(cfg_.renderer_frames)});
    services.emplace_back("vr-renderer", vr.pid());
  }

  bool ready = wait_until([&] { return not_running(services).empty(); }, cfg_.health_timeout_s,
                          "every service to report RUNNING", [&] { return not_running(services); });
  auto missing_vehicles = [&] {
    std::string missing;
    for (auto& v : vehicles_) {
      std::lock_guard lock(v->obs.mutex);
      if (!v->obs.have_twin || !v->obs.have_link || !v->obs.link.link_up())
        missing += (missing.empty() ? "" : ", ") + v->id + (v->obs.have_twin ? "" : " (no twin)") +
                   (v->obs.have_link && v->obs.link.link_up() ? "" : " (no link)");
    }
    return missing;
  };
  ready = ready && wait_until([&] { return missing_vehicles().empty(); }, cfg_.health_timeout_s,
                              "every twin state and aircraft link", missing_vehicles);
  if (ready) {
    say("all parts healthy; engaging " + std::to_string(fleet_.count) + " aircraft");
    std::vector<FleetVehicle*> all;
    for (auto& v : vehicles_) all.push_back(v.get());
    if (engage(all, cfg_.engage_timeout_s)) {
      say("all engaged; flying the script");
      fly(commands);
      progress("done", std::chrono::duration<double>(Clock::now() - t0_).count());
      judge_engagement();
    }
  }
  disengage_at_end();
  for (auto& v : vehicles_) {
    std::lock_guard lock(v->obs.mutex);
    if (v->obs.engaged_since_ns) v->metrics.add_window(*v->obs.engaged_since_ns, wall_clock_ns());
    v->obs.engaged_since_ns.reset();
  }
  for (auto& v : vehicles_) {
    nlohmann::json j = v->metrics.summary();
    j["vehicle_id"] = v->id;
    j["sysid"] = v->sysid;
    j["aircraft_port"] = v->aircraft_port;
    j["start_ned_m"] = {v->start_ned[0], v->start_ned[1], v->start_ned[2]};
    j["faults"] = v->faults;
    j["through_other_faults"] = v->unaffected;
    per_vehicle.push_back(j);
  }
  const nlohmann::json worst = fleet_summary(per_vehicle);
  stop_all();
  if (cfg_.vr_renderer_config) {
    int frames = 0;
    if (fs::exists(run_dir_ / "frames"))
      for (const auto& e : fs::directory_iterator(run_dir_ / "frames"))
        if (e.path().extension() == ".jpg" || e.path().extension() == ".jpeg") ++frames;
    renderer_ = {{"frames_dir", (run_dir_ / "frames").string()}, {"frames_saved", frames},
                 {"vehicle_id", vehicles_.front()->id}};
    if (frames == 0) failures_.push_back("the vr-renderer saved no frame in " + (run_dir_ / "frames").string());
    say("vr-renderer saved " + std::to_string(frames) + " frame(s) in " + (run_dir_ / "frames").string());
  }
  write_report(per_vehicle, worst);
  say("report: " + (run_dir_ / "scenario_summary.md").string());
  for (const auto& f : failures_) say("FAILED: " + f);
  return failures_.empty() ? 0 : 1;
}

}  // namespace vdt::scenario
