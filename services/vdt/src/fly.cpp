// vdt fly: fly a twin by hand from a terminal until the operator console exists. Keys set a velocity relative
// to the vehicle's heading (sent as OperatorCommand VELOCITY, repeated at --rate so the twin knows the
// operator is there), or send takeoff / land / hold / transition; a status line shows the twin's state and the
// last event about the vehicle (e.g. a rejected command).
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <mutex>

#include "commands.hpp"
#include "fly_keys.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"

namespace vdt::cli {
namespace {

// Puts the terminal in raw mode for the lifetime of the object; a no-op when stdin is not a terminal.
class RawTerminal {
 public:
  RawTerminal() {
    if (!isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

 private:
  termios saved_{};
  bool active_ = false;
};

// Reads one key within timeout; arrow keys (ESC [ A..D) become FlyKeys codes. -1: nothing, -2: end of input.
int read_key(std::chrono::milliseconds timeout) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return -1;
  unsigned char c = 0;
  if (read(STDIN_FILENO, &c, 1) != 1) return -2;
  if (c != 27) return c;
  unsigned char seq[2];
  pollfd q{STDIN_FILENO, POLLIN, 0};
  if (poll(&q, 1, 20) <= 0 || read(STDIN_FILENO, &seq[0], 1) != 1 || seq[0] != '[') return 27;
  if (read(STDIN_FILENO, &seq[1], 1) != 1) return 27;
  switch (seq[1]) {
    case 'A': return FlyKeys::kUp;
    case 'B': return FlyKeys::kDown;
    case 'C': return FlyKeys::kRight;
    case 'D': return FlyKeys::kLeft;
    default: return -1;
  }
}

double yaw_of(const msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

struct FlyOptions {
  std::string vehicle = "kp2-1";
  std::string operator_id = "vdt-fly";
  double rate_hz = 10;
  double takeoff_altitude_m = 10;
};

int fly(const FlyOptions& o, Shared& shared) {
  auto participant = join_bus(shared.bus, "fly");
  std::mutex m;
  std::optional<msg::VehicleState> twin;
  std::string last_event;
  bus::Reader<msg::VehicleState> states(participant, bus::topics::twin_state,
                                        [&](const msg::VehicleState& s, const bus::SampleMeta& meta) {
                                          if (!meta.valid_data || o.vehicle != s.vehicle_id().c_str()) return;
                                          std::lock_guard lock(m);
                                          twin = s;
                                        });
  bus::Reader<msg::Event> events(participant, bus::topics::event, [&](const msg::Event& e, const bus::SampleMeta& meta) {
    if (!meta.valid_data || o.vehicle != e.vehicle_id().c_str()) return;
    std::lock_guard lock(m);
    last_event = std::string(e.code().c_str()) + ": " + e.text().c_str();
  });
  bus::Writer<msg::OperatorCommand> commands(participant, bus::topics::operator_command);
  FlyKeys keys;
  uint32_t sequence = 0;
  auto send = [&](msg::CommandKind kind) {
    msg::OperatorCommand c;
    c.vehicle_id(o.vehicle);
    c.operator_id(o.operator_id);
    c.sequence_number(++sequence);
    c.stamp_ns(now_ns());
    c.kind(kind);
    double yaw = 0;
    {
      std::lock_guard lock(m);
      if (twin) yaw = yaw_of(twin->attitude());
    }
    c.velocity_ned_mps(keys.velocity_ned(yaw));
    c.yaw_mode(keys.intent().yaw_rate_radps != 0 ? msg::YAW_MODE_RATE : msg::YAW_MODE_HOLD);
    c.yaw_rate_radps(keys.intent().yaw_rate_radps);
    c.takeoff_altitude_m(o.takeoff_altitude_m);
    commands.write(c);
  };

  RawTerminal raw;
  std::fprintf(stderr, "vdt fly %s: %s\n", o.vehicle.c_str(), fly_key_help());
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  auto next_repeat = std::chrono::steady_clock::now();
  bool velocity_mode = false;
  while (!shared.stop.stop_requested()) {
    const int key = read_key(std::chrono::milliseconds(50));
    if (key == -2) break;
    if (key >= 0) {
      switch (keys.press(key)) {
        case FlyAction::SendVelocity: send(msg::COMMAND_KIND_VELOCITY); velocity_mode = true; break;
        case FlyAction::Takeoff: send(msg::COMMAND_KIND_TAKEOFF); velocity_mode = false; break;
        case FlyAction::Land: send(msg::COMMAND_KIND_LAND); velocity_mode = false; break;
        case FlyAction::Hold: send(msg::COMMAND_KIND_HOLD); velocity_mode = false; break;
        case FlyAction::TransitionFw: send(msg::COMMAND_KIND_TRANSITION_FW); break;
        case FlyAction::TransitionMc: send(msg::COMMAND_KIND_TRANSITION_MC); break;
        case FlyAction::Quit: shared.stop.request_stop(); break;
        case FlyAction::None: break;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (velocity_mode && now >= next_repeat) {
      send(msg::COMMAND_KIND_VELOCITY);
      next_repeat = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    }
    std::lock_guard lock(m);
    if (twin) {
      const auto& p = twin->position_ned_m();
      const auto& v = twin->velocity_ned_mps();
      std::fprintf(stderr, "\r\x1b[2K%s N %7.1f E %7.1f alt %6.1f m | v %5.1f %5.1f %5.1f m/s | hdg %4.0f | %s %s | %3.0f%% | %s",
                   twin->vehicle_id().c_str(), p.x(), p.y(), -p.z(), v.x(), v.y(), v.z(),
                   std::fmod(yaw_of(twin->attitude()) * 180.0 / M_PI + 360.0, 360.0),
                   std::string(msg::reflect::enum_name(twin->flight_mode())).substr(12).c_str(),
                   std::string(msg::reflect::enum_name(twin->vtol_phase())).substr(11).c_str(),
                   twin->battery().state_of_charge() * 100.0, last_event.c_str());
    } else {
      std::fprintf(stderr, "\r\x1b[2Kwaiting for the twin state of %s on %s ...", o.vehicle.c_str(),
                   std::string(bus::topics::twin_state.name).c_str());
    }
    std::fflush(stderr);
  }
  std::fprintf(stderr, "\n");
  return 0;
}

}  // namespace

void register_fly(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<FlyOptions>();
  auto* cmd = root.add_subcommand("fly", "fly a twin by hand from the keyboard, with a live status line");
  cmd->add_option("-v,--vehicle", o->vehicle, "vehicle_id")->capture_default_str();
  cmd->add_option("--operator", o->operator_id, "operator_id in the commands")->capture_default_str();
  cmd->add_option("--rate", o->rate_hz, "velocity command repeat rate (Hz)")->check(CLI::Range(1.0, 50.0))->capture_default_str();
  cmd->add_option("--takeoff-altitude", o->takeoff_altitude_m, "metres above the take-off point")
      ->check(CLI::Range(1.0, 120.0))
      ->capture_default_str();
  cmd->callback([&shared, o] { shared.exit_code = fly(*o, shared); });
}

}  // namespace vdt::cli
