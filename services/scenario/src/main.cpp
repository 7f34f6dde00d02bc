// vdt-scenario: the seed's pre-validation as one job. Starts every part of the tele-operation loop as its own
// process (vehicle-sim, aerodb-service, flight-dynamics, d2p-gateway, recorder), waits for their health, engages
// the aircraft to its twin, flies the scripted operator commands, stops everything in reverse order and writes
// the report (vdt report on the recording + scenario_summary.json/.md). Exit 1 if any part failed.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <thread>

#include "child.hpp"
#include "metrics.hpp"
#include "scenario_config.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/runtime/service.hpp"

namespace {
namespace sc = vdt::scenario;
namespace msg = vdt::msg;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What the bus tells the scenario, updated by the reader callbacks.
struct Observed {
  std::mutex mutex;
  std::map<std::string, std::pair<int32_t, msg::ServiceState>> health;  // service -> (pid, state)
  msg::LinkStatus link;
  bool have_link = false;
  msg::VehicleState twin, physical;
  bool have_twin = false, have_physical = false;
};

sc::StateSample sample_of(const msg::VehicleState& s) {
  const auto& p = s.position_ned_m();
  const auto& v = s.velocity_ned_mps();
  return {s.stamp_ns(), {p.x(), p.y(), p.z()}, {v.x(), v.y(), v.z()}};
}

std::string step_kind_name(sc::StepKind k) {
  switch (k) {
    case sc::StepKind::Takeoff: return "takeoff";
    case sc::StepKind::Velocity: return "velocity";
    case sc::StepKind::Hold: return "hold";
    case sc::StepKind::Land: return "land";
  }
  return "?";
}

struct Runner {
  Runner(vdt::runtime::ServiceContext& c, const sc::ScenarioConfig& s, fs::path run, fs::path bin)
      : ctx(c), cfg(s), run_dir(std::move(run)), bin_dir(std::move(bin)) {}
  vdt::runtime::ServiceContext& ctx;
  const sc::ScenarioConfig& cfg;
  fs::path run_dir, bin_dir;
  std::vector<std::string> failures;
  std::vector<std::unique_ptr<sc::Child>> children;
  Observed obs;
  sc::Metrics metrics;
  uint32_t op_sequence = 0, engage_sequence = 0;

  void say(const std::string& line) {
    std::printf("scenario: %s\n", line.c_str());
    std::fflush(stdout);
  }

  sc::Child& start(const std::string& program, std::vector<std::string> args) {
    children.push_back(std::make_unique<sc::Child>(program, bin_dir / program, args, run_dir / (program + ".log")));
    say("started " + program + " (pid " + std::to_string(children.back()->pid()) + ", log " +
        children.back()->log_file().string() + ")");
    return *children.back();
  }

  // False (and a failure named) when a part has died.
  bool all_alive() {
    for (auto& c : children)
      if (!c->running()) {
        failures.push_back(c->name() + " exited early with " + std::to_string(*c->exit_code()) + " (log " +
                           c->log_file().string() + ")");
        return false;
      }
    return true;
  }

  template <class Pred>
  bool wait_until(Pred pred, double timeout_s, const std::string& what) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (!pred()) {
      if (!all_alive()) return false;
      if (ctx.stop().stop_requested()) {
        failures.push_back("stopped by a signal while waiting for " + what);
        return false;
      }
      if (Clock::now() > end) {
        failures.push_back("timed out after " + std::to_string(timeout_s) + " s waiting for " + what);
        return false;
      }
      std::this_thread::sleep_for(20ms);
    }
    return true;
  }

  int start_vehicle_sim() {
    auto& sim = start("vehicle-sim",
                      {"--config", cfg.vehicle_sim_config.string(), "--port", std::to_string(cfg.aircraft_port)});
    int port = -1;
    const std::regex re(R"(link\.open.*port[=":]+\s*(\d+))");
    wait_until(
        [&] {
          std::smatch m;
          const auto text = read_text(sim.log_file());
          if (std::regex_search(text, m, re)) port = std::stoi(m[1].str());
          return port > 0;
        },
        cfg.health_timeout_s, "vehicle-sim to open its link");
    return port;
  }

  // The gateway's config with the aircraft port the simulator actually opened.
  fs::path gateway_config_for(int port) {
    YAML::Node root = YAML::LoadFile(cfg.gateway_config.string());
    for (auto v : root["d2p_gateway"]["vehicles"])
      if (v["vehicle_id"].as<std::string>() == cfg.vehicle_id) v["aircraft"]["port"] = port;
    const auto out = run_dir / "d2p-gateway.yaml";
    std::ofstream(out) << "# made by vdt-scenario from " << cfg.gateway_config.string() << "\n" << root << "\n";
    return out;
  }

  bool healthy(const std::vector<std::pair<std::string, pid_t>>& services) {
    std::lock_guard lock(obs.mutex);
    for (const auto& [name, pid] : services) {
      auto it = obs.health.find(name);
      if (it == obs.health.end() || it->second.first != pid || it->second.second != msg::SERVICE_STATE_RUNNING)
        return false;
    }
    return true;
  }

  msg::EngagementState engagement() {
    std::lock_guard lock(obs.mutex);
    return obs.have_link ? obs.link.engagement() : msg::ENGAGEMENT_DISENGAGED;
  }

  void progress(const std::string& step, double t) {
    std::lock_guard lock(obs.mutex);
    char line[320];
    const auto& tp = obs.twin.position_ned_m();
    const auto& pp = obs.physical.position_ned_m();
    std::snprintf(line, sizeof line,
                  "t=%5.1fs %-10s twin NED (%6.2f %6.2f %6.2f)  aircraft (%6.2f %6.2f %6.2f)  %s  %.1f Hz  sync %.2f m",
                  t, step.c_str(), tp.x(), tp.y(), tp.z(), pp.x(), pp.y(), pp.z(),
                  std::string(msg::reflect::enum_name(obs.link.engagement())).c_str(), obs.link.setpoint_rate_hz(),
                  obs.link.sync_position_error_m());
    say(line);
  }

  int run();
  void fly(vdt::bus::Writer<msg::OperatorCommand>& commands);
  void stop_all();
  void write_report(const nlohmann::json& measured, int64_t begin_ns, int64_t end_ns);
};

void Runner::fly(vdt::bus::Writer<msg::OperatorCommand>& commands) {
  const auto t0 = Clock::now();
  auto send = [&](const sc::Step& st) {
    msg::OperatorCommand c;
    c.vehicle_id(cfg.vehicle_id);
    c.sequence_number(++op_sequence);
    c.stamp_ns(wall_ns());
    c.operator_id(cfg.operator_id);
    c.yaw_mode(msg::YAW_MODE_HOLD);
    switch (st.kind) {
      case sc::StepKind::Takeoff:
        c.kind(msg::COMMAND_KIND_TAKEOFF);
        c.takeoff_altitude_m(st.altitude_m);
        break;
      case sc::StepKind::Velocity:
        c.kind(msg::COMMAND_KIND_VELOCITY);
        c.velocity_ned_mps().x(st.velocity_ned_mps[0]);
        c.velocity_ned_mps().y(st.velocity_ned_mps[1]);
        c.velocity_ned_mps().z(st.velocity_ned_mps[2]);
        break;
      case sc::StepKind::Hold: c.kind(msg::COMMAND_KIND_HOLD); break;
      case sc::StepKind::Land: c.kind(msg::COMMAND_KIND_LAND); break;
    }
    if (!commands.write(c)) failures.push_back("operator command " + std::to_string(op_sequence) + " not written");
  };
  for (const auto& st : cfg.steps) {
    say("step " + st.name + " (" + step_kind_name(st.kind) + ", up to " + std::to_string(st.duration_s) + " s)");
    const auto begin = Clock::now();
    auto last_send = begin - 1h;
    auto last_progress = begin;
    while (Clock::now() - begin < std::chrono::duration<double>(st.duration_s)) {
      if (!all_alive() || ctx.stop().stop_requested()) {
        if (ctx.stop().stop_requested()) failures.push_back("stopped by a signal during step " + st.name);
        return;
      }
      const bool repeat = st.kind == sc::StepKind::Velocity;
      if (last_send < begin || (repeat && Clock::now() - last_send > std::chrono::duration<double>(cfg.command_resend_s))) {
        send(st);
        last_send = Clock::now();
      }
      if (Clock::now() - last_progress >= 1s) {
        progress(st.name, std::chrono::duration<double>(Clock::now() - t0).count());
        last_progress = Clock::now();
      }
      bool done = false;
      {
        std::lock_guard lock(obs.mutex);
        if (st.kind == sc::StepKind::Takeoff)
          done = obs.have_twin && -obs.twin.position_ned_m().z() >= st.altitude_m - 0.2 &&
                 Clock::now() - begin > 2s;
        if (st.kind == sc::StepKind::Land)
          done = obs.have_twin && obs.twin.landed_state() == msg::LANDED_STATE_ON_GROUND && Clock::now() - begin > 2s;
      }
      if (done) break;
      std::this_thread::sleep_for(20ms);
    }
    if (st.kind == sc::StepKind::Land) {
      std::lock_guard lock(obs.mutex);
      if (obs.twin.landed_state() != msg::LANDED_STATE_ON_GROUND)
        failures.push_back("the twin had not landed after " + std::to_string(st.duration_s) + " s");
    }
  }
}

void Runner::stop_all() {
  for (auto it = children.rbegin(); it != children.rend(); ++it) {
    auto& c = **it;
    const bool was_running = c.running();
    auto rc = c.stop(std::chrono::milliseconds(static_cast<int64_t>(cfg.stop_timeout_s * 1000)));
    if (!rc) {
      failures.push_back(c.name() + " did not stop within " + std::to_string(cfg.stop_timeout_s) + " s (killed)");
      continue;
    }
    if (*rc != 0) {
      failures.push_back(c.name() + " exited with " + std::to_string(*rc) + " (log " + c.log_file().string() + ")");
      say(c.name() + " exited with " + std::to_string(*rc));
    } else if (was_running) {
      say(c.name() + " stopped cleanly");
    }
  }
}

void Runner::write_report(const nlohmann::json& measured, int64_t begin_ns, int64_t end_ns) {
  nlohmann::json j;
  j["vehicle_id"] = cfg.vehicle_id;
  j["run_dir"] = run_dir.string();
  j["window_begin_ns"] = begin_ns;
  j["window_end_ns"] = end_ns;
  j["measured"] = measured;
  fs::path recording;
  for (const auto& e : fs::directory_iterator(run_dir / "recording"))
    if (e.path().extension() == ".mcap") recording = e.path();
  if (recording.empty()) {
    failures.push_back("no recording in " + (run_dir / "recording").string());
  } else {
    j["recording"] = recording.string();
    sc::Child report("vdt report", bin_dir / "vdt", {"report", recording.string(), "--out", (run_dir / "report").string()},
                     run_dir / "vdt-report.log");
    const auto end = Clock::now() + 120s;
    while (report.running() && Clock::now() < end) std::this_thread::sleep_for(50ms);
    const auto rc = report.running() ? std::nullopt : report.exit_code();
    if (rc != 0) failures.push_back("vdt report failed (log " + (run_dir / "vdt-report.log").string() + ")");
    j["plots"] = (run_dir / "report").string();
  }
  j["failures"] = failures;
  j["passed"] = failures.empty();
  std::ofstream(run_dir / "scenario_summary.json") << j.dump(2) << "\n";
  std::ofstream md(run_dir / "scenario_summary.md");
  md << "# Tele-operation scenario: " << cfg.vehicle_id << "\n\n"
     << "| measure | value |\n|---|---|\n"
     << "| engaged window | " << measured["engaged_window_s"] << " s |\n"
     << "| setpoints | " << measured["setpoints"] << " |\n"
     << "| setpoint rate (mean / lowest second / highest second) | " << measured["setpoint_rate_hz"] << " / "
     << measured["setpoint_rate_min_1s_hz"] << " / " << measured["setpoint_rate_max_1s_hz"] << " Hz |\n"
     << "| twin stamp -> setpoint latency p50 / p95 / p99 / max | "
     << measured["twin_to_setpoint_latency_ms"]["p50"] << " / " << measured["twin_to_setpoint_latency_ms"]["p95"]
     << " / " << measured["twin_to_setpoint_latency_ms"]["p99"] << " / "
     << measured["twin_to_setpoint_latency_ms"]["max"] << " ms |\n"
     << "| position sync error RMS / max | " << measured["sync_position_error_m"]["rms"] << " / "
     << measured["sync_position_error_m"]["max"] << " m |\n"
     << "| velocity sync error RMS / max | " << measured["sync_velocity_error_mps"]["rms"] << " / "
     << measured["sync_velocity_error_mps"]["max"] << " m/s |\n"
     << "| aligned samples | " << measured["sync_samples"] << " |\n\n"
     << "Plots (twin against aircraft): " << (run_dir / "report").string() << "\n\n"
     << (failures.empty() ? "All parts ran and stopped cleanly.\n" : "Failures:\n");
  for (const auto& f : failures) md << "- " << f << "\n";
}

int Runner::run() {
  fs::create_directories(run_dir / "recording");
  say("run directory " + run_dir.string());
  const int port = start_vehicle_sim();
  if (port <= 0) {
    stop_all();
    write_report(metrics.summary(), 0, 0);
    return 1;
  }
  say("aircraft on udp 127.0.0.1:" + std::to_string(port));
  const auto gateway_cfg = gateway_config_for(port);

  vdt::bus::Reader<msg::ServiceHealth> health(ctx.bus(), vdt::bus::topics::service_health,
                                              [&](const msg::ServiceHealth& h, const vdt::bus::SampleMeta& m) {
                                                if (!m.valid_data) return;
                                                std::lock_guard lock(obs.mutex);
                                                obs.health[h.service().to_string()] = {h.pid(), h.state()};
                                              });
  vdt::bus::Reader<msg::LinkStatus> link(ctx.bus(), vdt::bus::topics::link_status,
                                         [&](const msg::LinkStatus& l, const vdt::bus::SampleMeta& m) {
                                           if (!m.valid_data || l.vehicle_id() != cfg.vehicle_id) return;
                                           std::lock_guard lock(obs.mutex);
                                           if (!obs.have_link || l.engagement() != obs.link.engagement())
                                             std::printf("scenario: engagement %s\n",
                                                         std::string(msg::reflect::enum_name(l.engagement())).c_str());
                                           obs.link = l;
                                           obs.have_link = true;
                                         });
  vdt::bus::Reader<msg::VehicleState> twin(ctx.bus(), vdt::bus::topics::twin_state,
                                           [&](const msg::VehicleState& s, const vdt::bus::SampleMeta& m) {
                                             if (!m.valid_data || s.vehicle_id() != cfg.vehicle_id) return;
                                             metrics.add_twin(sample_of(s));
                                             std::lock_guard lock(obs.mutex);
                                             obs.twin = s;
                                             obs.have_twin = true;
                                           });
  vdt::bus::Reader<msg::VehicleState> physical(ctx.bus(), vdt::bus::topics::physical_state,
                                               [&](const msg::VehicleState& s, const vdt::bus::SampleMeta& m) {
                                                 if (!m.valid_data || s.vehicle_id() != cfg.vehicle_id) return;
                                                 metrics.add_physical(sample_of(s));
                                                 std::lock_guard lock(obs.mutex);
                                                 obs.physical = s;
                                                 obs.have_physical = true;
                                               });
  vdt::bus::Reader<msg::ControlSetpoint> setpoints(
      ctx.bus(), vdt::bus::topics::control_setpoint, [&](const msg::ControlSetpoint& s, const vdt::bus::SampleMeta& m) {
        if (m.valid_data && s.vehicle_id() == cfg.vehicle_id) metrics.add_setpoint({s.stamp_ns(), s.twin_stamp_ns()});
      });
  vdt::bus::Reader<msg::Event> events(ctx.bus(), vdt::bus::topics::event,
                                      [&](const msg::Event& e, const vdt::bus::SampleMeta& m) {
                                        if (!m.valid_data || e.severity() < msg::SEVERITY_WARNING) return;
                                        std::printf("scenario: event %s from %s: %s\n", e.code().c_str(),
                                                    e.source().c_str(), e.text().c_str());
                                      });
  vdt::bus::Writer<msg::OperatorCommand> commands(ctx.bus(), vdt::bus::topics::operator_command);
  vdt::bus::Writer<msg::EngagementCommand> engage(ctx.bus(), vdt::bus::topics::engagement_command);

  auto& aerodb = start("aerodb-service", {"--config", cfg.aerodb_config.string()});
  auto& fd = start("flight-dynamics", {"--config", cfg.flight_dynamics_config.string()});
  auto& gw = start("d2p-gateway", {"--config", gateway_cfg.string()});
  auto& rec = start("recorder", {"--config", cfg.recorder_config.string(), "--output-dir", (run_dir / "recording").string()});
  const std::vector<std::pair<std::string, pid_t>> services{
      {"aerodb-service", aerodb.pid()}, {"flight-dynamics", fd.pid()}, {"d2p-gateway", gw.pid()}, {"recorder", rec.pid()}};

  int64_t begin_ns = 0, end_ns = 0;
  const bool ready =
      wait_until([&] { return healthy(services); }, cfg.health_timeout_s, "every service to report RUNNING") &&
      wait_until(
          [&] {
            std::lock_guard lock(obs.mutex);
            return obs.have_twin && obs.have_link && obs.link.link_up();
          },
          cfg.health_timeout_s, "the twin state and the aircraft link");
  if (ready) {
    say("all parts healthy; engaging");
    bool engaged = false;
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.engage_timeout_s));
    while (!engaged && Clock::now() < end && all_alive() && !ctx.stop().stop_requested()) {
      msg::EngagementCommand e;
      e.vehicle_id(cfg.vehicle_id);
      e.sequence_number(++engage_sequence);
      e.stamp_ns(wall_ns());
      e.operator_id(cfg.operator_id);
      e.action(msg::ENGAGEMENT_ACTION_ENGAGE);
      engage.write(e);
      // The whole PX4 order (pre-stream, Offboard, arm) takes a few seconds; ENGAGE again only if it fell back.
      const auto attempt_end = std::min(end, Clock::now() + 8s);
      while (Clock::now() < attempt_end && all_alive()) {
        if (engagement() == msg::ENGAGEMENT_ENGAGED) {
          engaged = true;
          break;
        }
        std::this_thread::sleep_for(20ms);
      }
    }
    if (!engaged) {
      failures.push_back("the aircraft was not engaged within " + std::to_string(cfg.engage_timeout_s) + " s");
    } else {
      say("engaged; flying the operator's script");
      begin_ns = wall_ns();
      fly(commands);
      end_ns = wall_ns();
      if (engagement() != msg::ENGAGEMENT_ENGAGED && cfg.steps.back().kind != sc::StepKind::Land)
        failures.push_back("the aircraft was no longer engaged at the end of the script");
      progress("done", 0);
    }
  }
  metrics.set_window(begin_ns, end_ns);
  const auto measured = metrics.summary();
  stop_all();
  write_report(measured, begin_ns, end_ns);
  say("report: " + (run_dir / "scenario_summary.md").string() + " (plots in " + (run_dir / "report").string() + ")");
  for (const auto& f : failures) say("FAILED: " + f);
  return failures.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<sc::ScenarioConfig> config;
  std::string output_dir;
  vdt::runtime::ServiceDefinition service;
  service.name = "scenario";
  service.description = "vdt-scenario: runs the tele-operation scenario end to end and writes its report";
  service.add_options = [&](CLI::App& cli) {
    cli.add_option("--output-dir", output_dir, "run directory (default: runs/scenario-<date>-<time>)");
  };
  service.configure = [&](const vdt::config::Node& root) { config = sc::read_scenario(root); };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    fs::path dir = output_dir;
    if (dir.empty()) {
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
      dir = fs::path("runs") / (std::string("scenario-") + stamp);
    }
    Runner runner(ctx, *config, fs::absolute(dir), fs::canonical("/proc/self/exe").parent_path());
    try {
      return runner.run();
    } catch (const std::exception& e) {
      runner.say(std::string("FAILED: ") + e.what());
      runner.stop_all();
      return 1;
    }
  };
  return vdt::runtime::run_service(argc, argv, service);
}
