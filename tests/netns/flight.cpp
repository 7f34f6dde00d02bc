#include "flight.hpp"

#include <cmath>
#include <thread>

namespace vdt::netns_test {
using namespace std::chrono_literals;

Observer::Observer(Site& site, bool with_twin, const std::string& host) : site_(site), host_(host) {
  std::vector<std::pair<std::string, std::string>> topics{{"link_status", "vdt/d2p/link_status"},
                                                          {"physical", "vdt/physical/vehicle_state"},
                                                          {"event", "vdt/system/event"},
                                                          {"health", "vdt/system/health"}};
  if (with_twin) topics.emplace_back("twin", "vdt/twin/vehicle_state");
  for (const auto& [name, topic] : topics)
    site_.start(host_, "observer-" + name, "vdt", {"echo", topic}, site_.observer_profile());
}

fs::path Observer::file(const std::string& topic) const { return site_.work_dir() / ("observer-" + topic + ".log"); }

std::optional<nlohmann::json> Observer::last_link() const {
  auto l = link_status();
  if (l.empty()) return std::nullopt;
  return l.back();
}

std::optional<nlohmann::json> Observer::last_physical() const {
  auto p = physical();
  if (p.empty()) return std::nullopt;
  return p.back();
}

Operator::Operator(Site& site, std::string vehicle, std::string host)
    : site_(site), vehicle_(std::move(vehicle)), host_(std::move(host)) {}

int Operator::command(const std::string& fields, int count, double rate_hz) {
  const std::string json = R"({"vehicle_id":")" + vehicle_ + R"(","operator_id":"netns-operator",)" + fields + "}";
  return site_
      .vdt(host_, {"pub", "vdt/operator/command", json, "-n", std::to_string(count), "-r", std::to_string(rate_hz),
                   "--wait-readers", "5"},
           site_.client_profile())
      .first;
}

int Operator::engage(const std::string& action) {
  const std::string json =
      R"({"vehicle_id":")" + vehicle_ + R"(","operator_id":"netns-operator","action":")" + action + R"("})";
  // Three times at 2 Hz: a single sample from a participant that lives 200 ms after writing can be lost when
  // the reader has not yet matched the writer (one-sided match); the gateway ignores a repeated ENGAGE.
  return site_.vdt(host_, {"pub", "vdt/d2p/engagement_command", json, "-n", "3", "-r", "2", "--wait-readers", "5"},
                   site_.client_profile())
      .first;
}

namespace {
bool engaged_now(const Observer& obs) {
  auto l = obs.last_link();
  return l && l->value("engagement", "") == "ENGAGEMENT_ENGAGED";
}
std::string velocity(double n, double e) {
  return R"("kind":"COMMAND_KIND_VELOCITY","velocity_ned_mps":{"x":)" + std::to_string(n) + R"(,"y":)" +
         std::to_string(e) + R"(,"z":0})";
}
}  // namespace

SquareResult fly_square(Site& /*site*/, Observer& obs, Operator& op) {
  SquareResult r;
  auto note = [&](const std::string& s) { r.log += s + "\n"; };
  if (!wait_for([&] { auto l = obs.last_link(); return l && l->value("link_up", false); }, 90s)) {
    note("no link_status with link_up within 90 s");
    return r;
  }
  note("link up");
  for (int attempt = 0; attempt < 3 && !r.engaged; ++attempt) {
    note("ENGAGE: vdt pub exit " + std::to_string(op.engage()));
    r.engaged = wait_for([&] { return engaged_now(obs); }, 10s);
  }
  if (!r.engaged) {
    note("not engaged");
    return r;
  }
  note("engaged");
  const int64_t engaged_from_ns = obs.last_link()->value("stamp_ns", int64_t{0});
  // One-shot commands are repeated like a held button: a new participant's first samples can be lost while
  // DDS Security still exchanges its keys, although the endpoints have matched.
  note("takeoff: " + std::to_string(op.command(R"("kind":"COMMAND_KIND_TAKEOFF","takeoff_altitude_m":5)", 4)));
  wait_for([&] { auto p = obs.last_physical(); return p && -(*p)["position_ned_m"]["z"].get<double>() > 4.5; }, 20s);
  std::this_thread::sleep_for(3s);
  note("north: " + std::to_string(op.command(velocity(3, 0), 16)));
  note("east: " + std::to_string(op.command(velocity(0, 3), 16)));
  note("south: " + std::to_string(op.command(velocity(-3, 0), 16)));
  note("west: " + std::to_string(op.command(velocity(0, -3), 16)));
  note("hold: " + std::to_string(op.command(R"("kind":"COMMAND_KIND_HOLD")", 4)));
  std::this_thread::sleep_for(2s);
  if (auto p = obs.last_physical()) {
    const double x = (*p)["position_ned_m"]["x"].get<double>(), y = (*p)["position_ned_m"]["y"].get<double>();
    r.end_distance_from_start_m = std::hypot(x, y);
  }
  note("land: " + std::to_string(op.command(R"("kind":"COMMAND_KIND_LAND")", 4)));
  r.landed = wait_for(
      [&] { auto p = obs.last_physical(); return p && p->value("landed_state", "") == "LANDED_STATE_ON_GROUND"; }, 30s);
  note("disengage: " + std::to_string(op.engage("ENGAGEMENT_ACTION_DISENGAGE_LAND")));
  wait_for([&] { return !engaged_now(obs); }, 5s);

  for (const auto& p : obs.physical()) {
    const auto& pos = p["position_ned_m"];
    r.max_north_m = std::max(r.max_north_m, pos["x"].get<double>());
    r.max_east_m = std::max(r.max_east_m, pos["y"].get<double>());
    r.max_altitude_m = std::max(r.max_altitude_m, -pos["z"].get<double>());
  }
  for (const auto& l : obs.link_status()) {
    if (l.value("engagement", "") != "ENGAGEMENT_ENGAGED") continue;
    r.max_sync_error_m = std::max(r.max_sync_error_m, l.value("sync_position_error_m", 0.0));
    if (l.value("stamp_ns", int64_t{0}) > engaged_from_ns + 2'000'000'000)
      r.min_setpoint_rate_hz = std::min(r.min_setpoint_rate_hz, l.value("setpoint_rate_hz", 0.0));
  }
  return r;
}

}  // namespace vdt::netns_test
