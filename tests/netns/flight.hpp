// The square of config/scenarios/square.yaml flown across the site: the operator host sends the commands
// with `vdt pub` (as a user would), the observer host watches with `vdt echo`, and the verdict is made from
// what the observer saw, never from inside the parts that fly.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "site.hpp"

namespace vdt::netns_test {

// What the observer host records, one `vdt echo` per topic, JSON lines in the work directory.
class Observer {
 public:
  // with_twin: also the 100 Hz twin state (a JSON line each: CPU the twin may need on a small machine).
  explicit Observer(Site& site, bool with_twin = false, const std::string& host = "observer");
  std::vector<nlohmann::json> link_status() const { return read_json_lines(file("link_status")); }
  std::vector<nlohmann::json> physical() const { return read_json_lines(file("physical")); }
  std::vector<nlohmann::json> twin() const { return read_json_lines(file("twin")); }
  std::vector<nlohmann::json> events() const { return read_json_lines(file("event")); }
  std::vector<nlohmann::json> health() const { return read_json_lines(file("health")); }
  std::optional<nlohmann::json> last_link() const;
  std::optional<nlohmann::json> last_physical() const;
  fs::path file(const std::string& topic) const;

 private:
  Site& site_;
  std::string host_;
};

// Sends operator and engagement commands from the operator host.
class Operator {
 public:
  explicit Operator(Site& site, std::string vehicle = "kp2-1", std::string host = "operator");
  // One command, repeated `count` times at `rate_hz` (a held stick); returns vdt's exit code.
  int command(const std::string& kind_json_fields, int count = 1, double rate_hz = 2.0);
  int engage(const std::string& action = "ENGAGEMENT_ACTION_ENGAGE");

 private:
  Site& site_;
  std::string vehicle_, host_;
};

struct SquareResult {
  bool engaged = false;
  double max_north_m = 0, max_east_m = 0, max_altitude_m = 0;
  double end_distance_from_start_m = 1e9;  // horizontal, after the west leg
  double max_sync_error_m = 0;             // link_status while engaged
  double min_setpoint_rate_hz = 1e9;       // link_status while engaged, after the first second
  bool landed = false;
  std::string log;                         // what happened, for messages
};

// Waits for the link, engages, flies takeoff / north / east / south / west / hold / land, disengages.
SquareResult fly_square(Site& site, Observer& observer, Operator& op);

// Waits until pred() or timeout; true if pred() came true.
template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout, std::chrono::milliseconds step = std::chrono::milliseconds(200)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(step);
  }
  return pred();
}

}  // namespace vdt::netns_test
