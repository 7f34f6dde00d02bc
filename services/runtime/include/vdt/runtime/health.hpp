// Publishes this process's ServiceHealth once a second and on every change; disposes it on a clean stop so
// that observers can tell a stopped service (disposed) from a dead one (liveliness lost).
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "vdt/bus/writer.hpp"

namespace vdt::runtime {

class HealthPublisher {
 public:
  HealthPublisher(bus::Participant& participant, const std::string& service);
  ~HealthPublisher();
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;

  void set(msg::ServiceState state, const std::string& detail);
  const std::string& instance_id() const { return instance_id_; }

 private:
  void publish_locked();
  void loop(std::stop_token stop);

  bus::Writer<msg::ServiceHealth> writer_;
  std::string instance_id_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
  std::condition_variable_any cv_;
  msg::ServiceHealth sample_;
  std::jthread thread_;
};

class EventPublisher {
 public:
  EventPublisher(bus::Participant& participant, std::string service);
  void publish(msg::Severity severity, const std::string& code, const std::string& text,
               const std::string& vehicle_id, uint32_t related_sequence);

 private:
  std::string service_;
  std::mutex mutex_;
  bus::Writer<msg::Event> writer_;
};

int64_t wall_clock_ns();

}  // namespace vdt::runtime
