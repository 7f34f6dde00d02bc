#include "supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "vdt/bus/reader.hpp"
#include "vdt/faults/command.hpp"

namespace vdt::launcher {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
std::string fixed1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
}  // namespace

Supervisor::Supervisor(runtime::ServiceContext& ctx, LaunchPlan plan, InstallDirs dirs)
    : ctx_(ctx), plan_(std::move(plan)), dirs_(std::move(dirs)) {}

void Supervisor::say(msg::Severity severity, const std::string& code, const std::string& text) {
  if (severity >= msg::SEVERITY_WARNING)
    ctx_.log().warn(code, {{"host", plan_.host}, {"text", text}});
  else
    ctx_.log().info(code, {{"host", plan_.host}, {"text", text}});
  ctx_.event(severity, code, plan_.host + ": " + text);
}

faults::ProcessSpec Supervisor::process_spec(const ServiceSpec& s) const {
  faults::ProcessSpec p;
  p.name = s.name;
  p.program = s.program;
  // A bare name: the installation's own program first (bin/ beside vdt-launch), then PATH.
  if (s.program.string().find('/') == std::string::npos && fs::exists(dirs_.bin / s.program))
    p.program = dirs_.bin / s.program;
  p.args = s.args;
  for (const auto& [k, v] : s.environment) p.environment.emplace_back(k, v);
  p.log_file = plan_.state_dir / "logs" / (s.name + ".log");
  p.working_dir = s.working_dir.empty() ? plan_.state_dir : s.working_dir;
  return p;
}

void Supervisor::launch(Managed& m) {
  if (!m.process) {
    m.process = std::make_unique<faults::Process>(process_spec(m.spec));
  } else {
    m.process->restart();
  }
  m.started = Clock::now();
  m.ready = false;
  m.restart_at.reset();
}

bool Supervisor::is_ready(Managed& m) {
  if (!m.process->running()) return false;
  if (m.spec.ready == Readiness::Started) return seconds_since(m.started) >= m.spec.ready_delay_s;
  std::lock_guard lock(mutex_);
  auto it = health_by_pid_.find(m.process->pid());
  return it != health_by_pid_.end() && it->second == msg::SERVICE_STATE_RUNNING;
}

bool Supervisor::wait_ready(Managed& m) {
  while (!ctx_.stop().stop_requested()) {
    if (is_ready(m)) return true;
    if (!m.process->running()) {
      say(msg::SEVERITY_ERROR, "launch.start_failed",
          m.spec.name + " exited with " + std::to_string(*m.process->exit_code()) + " before it was ready (log " +
              m.process->spec().log_file.string() + ")");
      return false;
    }
    if (seconds_since(m.started) > m.spec.ready_timeout_s) {
      say(msg::SEVERITY_ERROR, "launch.start_failed",
          m.spec.name + " (pid " + std::to_string(m.process->pid()) + ") did not report RUNNING within " +
              fixed1(m.spec.ready_timeout_s) + " s (log " + m.process->spec().log_file.string() + ")");
      return false;
    }
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

void Supervisor::supervise(Managed& m) {
  if (m.gave_up) return;
  if (m.process->running()) {
    if (!m.ready && is_ready(m)) {
      m.ready = true;
      if (m.total_restarts > 0)
        say(msg::SEVERITY_NOTICE, "launch.recovered",
            m.spec.name + " (pid " + std::to_string(m.process->pid()) + ") is RUNNING again after restart " +
                std::to_string(m.total_restarts) + ", " + fixed1(seconds_since(m.started)) + " s after its start");
    }
    if (m.restarts > 0 && seconds_since(m.started) > plan_.restart.stable_after_s) {
      m.restarts = 0;  // a stable run: the next crash starts from the shortest backoff again
      m.backoff_s = 0;
    }
    return;
  }
  if (!m.restart_at) {
    const int rc = *m.process->exit_code();
    const std::string what = m.spec.name + " (pid " + std::to_string(m.process->pid()) + ") exited with " +
                             std::to_string(rc) + (rc > 128 ? " (signal " + std::to_string(rc - 128) + ")" : "");
    if (!m.spec.restart || m.restarts >= plan_.restart.max_restarts) {
      m.gave_up = true;
      say(msg::SEVERITY_ERROR, "launch.gave_up",
          what + "; not restarted (" + std::to_string(m.restarts) + " restart(s) in a row, log " +
              m.process->spec().log_file.string() + ")");
      ctx_.set_health(msg::SERVICE_STATE_DEGRADED, m.spec.name + " is down and not restarted");
      return;
    }
    m.backoff_s = m.backoff_s == 0 ? plan_.restart.initial_backoff_s
                                   : std::min(2 * m.backoff_s, plan_.restart.max_backoff_s);
    m.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(m.backoff_s));
    say(msg::SEVERITY_WARNING, "launch.crashed", what + "; restart in " + fixed1(m.backoff_s) + " s");
    return;
  }
  if (Clock::now() >= *m.restart_at) {
    try {
      launch(m);
    } catch (const faults::FaultError& e) {
      m.gave_up = true;
      say(msg::SEVERITY_ERROR, "launch.gave_up", m.spec.name + " cannot be started again: " + e.what());
      return;
    }
    ++m.restarts;
    ++m.total_restarts;
    say(msg::SEVERITY_NOTICE, "launch.restarted",
        m.spec.name + " restarted as pid " + std::to_string(m.process->pid()) + " (restart " +
            std::to_string(m.total_restarts) + ")");
  }
}

void Supervisor::stop_all() {
  for (auto it = managed_.rbegin(); it != managed_.rend(); ++it) {
    if (!it->process || !it->process->running()) continue;
    const pid_t pid = it->process->pid();
    const int rc = it->process->stop(it->spec.stop_signal,
                                     std::chrono::milliseconds(static_cast<int64_t>(it->spec.stop_timeout_s * 1000)));
    ctx_.log().info("launch.stopped", {{"service", it->spec.name}, {"pid", pid}, {"exit_code", rc}});
  }
}

int Supervisor::run() {
  std::error_code ec;
  fs::create_directories(plan_.state_dir / "logs", ec);
  if (ec) throw faults::FaultError("cannot create " + (plan_.state_dir / "logs").string() + ": " + ec.message());
  bus::Reader<msg::ServiceHealth> health(ctx_.bus(), bus::topics::service_health,
                                         [&](const msg::ServiceHealth& h, const bus::SampleMeta& meta) {
                                           if (!meta.valid_data) return;
                                           std::lock_guard lock(mutex_);
                                           health_by_pid_[h.pid()] = h.state();
                                         });
  managed_.reserve(plan_.services.size());
  for (const auto& s : plan_.services) managed_.push_back(Managed{s, nullptr, {}, {}, 0, 0, 0, false, false});
  int rc = 0;
  for (auto& m : managed_) {
    try {
      launch(m);
    } catch (const faults::FaultError& e) {
      say(msg::SEVERITY_ERROR, "launch.start_failed", m.spec.name + ": " + e.what());
      rc = 1;
      break;
    }
    ctx_.log().info("launch.starting", {{"service", m.spec.name}, {"pid", m.process->pid()}});
    if (!wait_ready(m)) {
      rc = ctx_.stop().stop_requested() ? 0 : 1;
      break;
    }
    m.ready = true;
    ctx_.log().info("launch.ready", {{"service", m.spec.name}, {"pid", m.process->pid()},
                                     {"after_s", seconds_since(m.started)}});
  }
  if (rc == 0 && !ctx_.stop().stop_requested()) {
    say(msg::SEVERITY_INFO, "launch.up", std::to_string(managed_.size()) + " service(s) running");
    while (!ctx_.stop().stop_requested()) {
      for (auto& m : managed_) supervise(m);
      ctx_.stop().wait_for(100ms);
    }
  }
  stop_all();
  return rc;
}

}  // namespace vdt::launcher
