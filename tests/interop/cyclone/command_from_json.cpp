#include "command_from_json.hpp"

#include <cstring>
#include <limits>
#include <set>
#include <string>

#include "observer_error.hpp"

namespace vdt::cyclone {
namespace {

// Reads the fields of one JSON object by name and, at the end, refuses any it was not asked for.
class FieldReader {
 public:
  FieldReader(const Json& object, std::string path) : object_(object), path_(std::move(path)) {
    if (!object_.is_object()) throw ObserverError(where() + ": expected a JSON object");
  }

  const Json& field(const char* name) {
    seen_.insert(name);
    auto it = object_.find(name);
    if (it == object_.end()) throw ObserverError(where(name) + ": missing");
    return *it;
  }
  std::string where(const char* name = nullptr) const {
    const std::string base = path_.empty() ? std::string("<root>") : path_;
    return name ? (path_.empty() ? std::string(name) : path_ + "." + name) : base;
  }
  void finish() const {
    for (const auto& [key, value] : object_.items())
      if (!seen_.count(key)) throw ObserverError(where(key.c_str()) + ": unknown field");
  }

  void read(const char* name, double& out) {
    const auto& j = field(name);
    if (!j.is_number()) throw ObserverError(where(name) + ": expected a number");
    out = j.get<double>();
  }
  void read(const char* name, uint32_t& out) { out = integer<uint32_t>(name); }
  void read(const char* name, int64_t& out) { out = integer<int64_t>(name); }
  template <size_t N>
  void read(const char* name, char (&out)[N]) {
    const auto& j = field(name);
    if (!j.is_string()) throw ObserverError(where(name) + ": expected a string");
    const auto& s = j.get_ref<const std::string&>();
    if (s.size() >= N)
      throw ObserverError(where(name) + ": string longer than " + std::to_string(N - 1) + " bytes");
    std::memcpy(out, s.c_str(), s.size() + 1);
  }
  template <class E>
  void read_enum(const char* name, E& out, E last) {
    const auto v = integer<int64_t>(name);
    if (v < 0 || v > static_cast<int64_t>(last))
      throw ObserverError(where(name) + ": enumerator " + std::to_string(v) + " out of range 0.." +
                          std::to_string(static_cast<int64_t>(last)));
    out = static_cast<E>(v);
  }
  void read(const char* name, vdt_msg_Vector3& out) { read_vector(field(name), where(name), out); }

  static void read_vector(const Json& j, const std::string& path, vdt_msg_Vector3& out) {
    FieldReader r(j, path);
    r.read("x", out.x);
    r.read("y", out.y);
    r.read("z", out.z);
    r.finish();
  }

 private:
  template <class T>
  T integer(const char* name) {
    const auto& j = field(name);
    if (!j.is_number_integer()) throw ObserverError(where(name) + ": expected an integer");
    if (j.is_number_unsigned()) {
      const auto v = j.get<uint64_t>();
      if (v > static_cast<uint64_t>(std::numeric_limits<T>::max()))
        throw ObserverError(where(name) + ": integer out of range");
      return static_cast<T>(v);
    }
    const auto v = j.get<int64_t>();
    if (v < static_cast<int64_t>(std::numeric_limits<T>::min()) ||
        (v > 0 && static_cast<uint64_t>(v) > static_cast<uint64_t>(std::numeric_limits<T>::max())))
      throw ObserverError(where(name) + ": integer out of range");
    return static_cast<T>(v);
  }

  const Json& object_;
  std::string path_;
  std::set<std::string, std::less<>> seen_;
};

// sequence<Vector3, 64> in idl/operator_command.idl.
constexpr size_t kMaxWaypoints = 64;

}  // namespace

OwnedCommand::OwnedCommand(const Json& document) {
  FieldReader r(document, "");
  auto& c = command_;
  r.read("vehicle_id", c.vehicle_id);
  r.read("sequence_number", c.sequence_number);
  r.read("stamp_ns", c.stamp_ns);
  r.read("operator_id", c.operator_id);
  r.read_enum("kind", c.kind, vdt_msg_COMMAND_KIND_TRANSITION_MC);
  r.read("velocity_ned_mps", c.velocity_ned_mps);
  r.read_enum("yaw_mode", c.yaw_mode, vdt_msg_YAW_MODE_RATE);
  r.read("yaw_rad", c.yaw_rad);
  r.read("yaw_rate_radps", c.yaw_rate_radps);
  r.read("position_ned_m", c.position_ned_m);
  const auto& waypoints = r.field("waypoints_ned_m");
  if (!waypoints.is_array() || waypoints.size() > kMaxWaypoints)
    throw ObserverError("waypoints_ned_m: expected an array of at most " + std::to_string(kMaxWaypoints) +
                        " vectors");
  waypoints_.resize(waypoints.size());
  for (size_t i = 0; i < waypoints.size(); ++i)
    FieldReader::read_vector(waypoints[i], "waypoints_ned_m[" + std::to_string(i) + "]", waypoints_[i]);
  c.waypoints_ned_m._maximum = static_cast<uint32_t>(waypoints_.size());
  c.waypoints_ned_m._length = static_cast<uint32_t>(waypoints_.size());
  c.waypoints_ned_m._buffer = waypoints_.empty() ? nullptr : waypoints_.data();
  c.waypoints_ned_m._release = false;  // the vector owns the buffer, not Cyclone
  r.read("speed_mps", c.speed_mps);
  r.read("takeoff_altitude_m", c.takeoff_altitude_m);
  r.finish();
}

}  // namespace vdt::cyclone
