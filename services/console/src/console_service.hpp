// The console process's wiring: bus readers into one model, the web server, and the command loop.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "vdt/bus/filtered_reader.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/console/config.hpp"
#include "vdt/console/deadman.hpp"
#include "vdt/runtime/service.hpp"
#include "vdt/web/server.hpp"

namespace vdt::console {

class ConsoleService {
 public:
  ConsoleService(runtime::ServiceContext& ctx, const ConsoleConfig& config);
  ~ConsoleService();
  std::uint16_t port() const { return server_.port(); }
  // Until the service is asked to stop: commands at the command rate, status at the status rate.
  void run();

 private:
  using Clock = std::chrono::steady_clock;
  struct Connection {
    RateLimiter limiter;
    std::uint64_t refused = 0;
  };
  struct Seen {
    std::optional<msg::VehicleState> state;
    Clock::time_point at{};
  };

  double now_s() const;
  void on_message(const web::SessionPtr& s, std::string&& text, bool binary);
  void refuse(const web::SessionPtr& s, const std::string& reason, const std::string& what = {});
  void publish_tick(const StreamTick& t);
  void publish_action(Action a, double altitude_m, const web::SessionPtr& s);
  void publish_engagement(Engagement e, const web::SessionPtr& s);
  std::string status_json();
  std::string hello_json() const;

  runtime::ServiceContext& ctx_;
  ConsoleConfig config_;
  Clock::time_point start_ = Clock::now();
  mutable std::mutex mutex_;  // everything below is shared by the bus listeners, the server thread and run()
  Seen twin_, physical_;
  std::optional<msg::LinkStatus> link_;
  Clock::time_point link_at_{};
  struct HealthEntry {
    msg::ServiceHealth health;
    bool alive = true;
    Clock::time_point at{};
  };
  std::map<std::string, HealthEntry> health_;
  std::map<std::uint64_t, Connection> connections_;
  DeadmanStreamer streamer_;
  ConfirmationBook confirmations_;
  std::uint32_t sequence_ = 0, engagement_sequence_ = 0;
  std::uint64_t commands_sent_ = 0, refused_total_ = 0;

  bus::Writer<msg::OperatorCommand> commands_;
  bus::Writer<msg::EngagementCommand> engagements_;
  web::Server server_;
  // Content-filtered: only the vehicle shown is delivered (a fleet on the bus costs this process nothing).
  std::unique_ptr<bus::FilteredReader<msg::VehicleState>> twin_reader_, physical_reader_;
  std::unique_ptr<bus::FilteredReader<msg::LinkStatus>> link_reader_;
  std::unique_ptr<bus::Reader<msg::ServiceHealth>> health_reader_;
  std::unique_ptr<bus::Reader<msg::Event>> event_reader_;
};

}  // namespace vdt::console
