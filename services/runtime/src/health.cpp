#include "vdt/runtime/health.hpp"

#include <unistd.h>

#include "vdt/app/program.hpp"
#include "vdt/runtime/systemd_notify.hpp"

namespace vdt::runtime {

int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {
std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// Copies s into a bounded IDL string, cutting it at the bound rather than failing: health and event texts
// are for people, and a cut text is better than none.
template <size_t N>
void assign_bounded(eprosima::fastrtps::fixed_string<N>& out, const std::string& s) {
  out = s.substr(0, N).c_str();
}
}  // namespace

HealthPublisher::HealthPublisher(bus::Participant& participant, const std::string& service)
    : writer_(participant, bus::topics::service_health) {
  const std::string host = host_name();
  instance_id_ = service + "/" + host + "/" + std::to_string(::getpid());
  assign_bounded(sample_.instance_id(), instance_id_);
  assign_bounded(sample_.service(), service);
  assign_bounded(sample_.host(), host);
  sample_.pid(::getpid());
  assign_bounded(sample_.version(), std::string(app::version()));
  sample_.state(msg::SERVICE_STATE_STARTING);
  {
    std::lock_guard lock(mutex_);
    publish_locked();
  }
  thread_ = std::jthread([this](std::stop_token st) { loop(st); });
}

HealthPublisher::~HealthPublisher() {
  thread_.request_stop();
  cv_.notify_all();
  thread_.join();
  std::lock_guard lock(mutex_);
  sample_.state(msg::SERVICE_STATE_STOPPING);
  publish_locked();
  writer_.dispose(sample_);
  writer_.wait_for_acknowledgments(std::chrono::milliseconds(1000));
}

void HealthPublisher::set(msg::ServiceState state, const std::string& detail) {
  std::lock_guard lock(mutex_);
  sample_.state(state);
  assign_bounded(sample_.detail(), detail);
  publish_locked();
}

void HealthPublisher::publish_locked() {
  sample_.stamp_ns(wall_clock_ns());
  sample_.uptime_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  writer_.write(sample_);
}

void HealthPublisher::loop(std::stop_token stop) {
  const bool watchdog = systemd_watchdog_interval().has_value();
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    cv_.wait_for(lock, stop, std::chrono::seconds(1), [] { return false; });
    if (!stop.stop_requested()) {
      publish_locked();
      // systemd's watchdog (WatchdogSec= of at least 3 s) is fed by the loop that keeps the health alive.
      if (watchdog) systemd_notify("WATCHDOG=1");
    }
  }
}

EventPublisher::EventPublisher(bus::Participant& participant, std::string service)
    : service_(std::move(service)), writer_(participant, bus::topics::event) {}

void EventPublisher::publish(msg::Severity severity, const std::string& code, const std::string& text,
                             const std::string& vehicle_id, uint32_t related_sequence) {
  msg::Event e;
  e.stamp_ns(wall_clock_ns());
  e.severity(severity);
  assign_bounded(e.source(), service_);
  assign_bounded(e.vehicle_id(), vehicle_id);
  assign_bounded(e.code(), code);
  assign_bounded(e.text(), text);
  e.related_sequence(related_sequence);
  std::lock_guard lock(mutex_);
  writer_.write(e);
}

}  // namespace vdt::runtime
