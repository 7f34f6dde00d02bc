// Written out field by field from the generated C structs: this is the other vendor's reading of the wire,
// kept apart from our reflection (reflect.hpp), so that the interop test compares two independent decodings.
#include <vdt_cyclone/aerodb.h>
#include <vdt_cyclone/common.h>
#include <vdt_cyclone/control_setpoint.h>
#include <vdt_cyclone/engagement_command.h>
#include <vdt_cyclone/event.h>
#include <vdt_cyclone/link_status.h>
#include <vdt_cyclone/operator_command.h>
#include <vdt_cyclone/service_health.h>
#include <vdt_cyclone/training_progress.h>
#include <vdt_cyclone/vehicle_state.h>

#include <array>
#include <cstring>
#include <type_traits>

#include "cyclone_types.hpp"
#include "observer_error.hpp"

namespace vdt::cyclone {
namespace {

// A bounded IDL string is a char[N + 1]; never read past it, even if the terminator were missing.
template <size_t N>
Json to_j(const char (&s)[N]) {
  return std::string(s, strnlen(s, N));
}
template <class E>
requires std::is_enum_v<E> Json to_j(E e) {
  return static_cast<int64_t>(e);
}
template <class T>
requires std::is_arithmetic_v<T> Json to_j(T v) {
  return v;
}
template <class E, size_t N>
Json to_j(const E (&a)[N]) {
  Json j = Json::array();
  for (const auto& e : a) j.push_back(to_j(e));
  return j;
}
Json to_j(const dds_sequence_vdt_msg_Vector3& s);

#define VDT_F(field) \
  { #field, to_j(s.field) }

Json to_j(const vdt_msg_Vector3& s) {
  return Json{VDT_F(x), VDT_F(y), VDT_F(z)};
}
Json to_j(const vdt_msg_Quaternion& s) {
  return Json{VDT_F(w), VDT_F(x), VDT_F(y), VDT_F(z)};
}
Json to_j(const vdt_msg_GeoOrigin& s) {
  return Json{VDT_F(latitude_rad), VDT_F(longitude_rad), VDT_F(altitude_amsl_m)};
}
Json to_j(const vdt_msg_ActuatorOutputs& s) {
  return Json{VDT_F(rotor_throttle), VDT_F(front_tilt_cmd_rad), VDT_F(aileron_rad),
              VDT_F(ruddervator_left_rad), VDT_F(ruddervator_right_rad)};
}
Json to_j(const vdt_msg_BatteryState& s) {
  return Json{VDT_F(voltage_v), VDT_F(current_a), VDT_F(state_of_charge), VDT_F(consumed_ah)};
}
Json to_j(const dds_sequence_vdt_msg_Vector3& s) {
  Json j = Json::array();
  for (uint32_t i = 0; i < s._length; ++i) j.push_back(to_j(s._buffer[i]));
  return j;
}

Json to_j(const vdt_msg_VehicleState& s) {
  return Json{VDT_F(vehicle_id),     VDT_F(source),           VDT_F(sequence_number),
              VDT_F(stamp_ns),       VDT_F(sim_time_s),       VDT_F(origin),
              VDT_F(position_ned_m), VDT_F(velocity_ned_mps), VDT_F(acceleration_ned_mps2),
              VDT_F(attitude),       VDT_F(body_rates_radps), VDT_F(airspeed_mps),
              VDT_F(alpha_rad),      VDT_F(beta_rad),         VDT_F(front_tilt_rad),
              VDT_F(flight_mode),    VDT_F(vtol_phase),       VDT_F(landed_state),
              VDT_F(armed),          VDT_F(actuators),        VDT_F(force_body_n),
              VDT_F(moment_body_nm), VDT_F(battery),          VDT_F(aerodb_version)};
}
Json to_j(const vdt_msg_OperatorCommand& s) {
  return Json{VDT_F(vehicle_id),
              VDT_F(sequence_number),
              VDT_F(stamp_ns),
              VDT_F(operator_id),
              VDT_F(kind),
              VDT_F(velocity_ned_mps),
              VDT_F(yaw_mode),
              VDT_F(yaw_rad),
              VDT_F(yaw_rate_radps),
              VDT_F(position_ned_m),
              VDT_F(waypoints_ned_m),
              VDT_F(speed_mps),
              VDT_F(takeoff_altitude_m)};
}
Json to_j(const vdt_msg_ControlSetpoint& s) {
  return Json{VDT_F(vehicle_id),     VDT_F(sequence_number),  VDT_F(stamp_ns),
              VDT_F(twin_stamp_ns),  VDT_F(coordinate_frame), VDT_F(type_mask),
              VDT_F(position_ned_m), VDT_F(velocity_ned_mps), VDT_F(acceleration_ned_mps2),
              VDT_F(yaw_rad),        VDT_F(yaw_rate_radps),   VDT_F(clamped)};
}
Json to_j(const vdt_msg_LinkStatus& s) {
  return Json{VDT_F(vehicle_id),
              VDT_F(stamp_ns),
              VDT_F(endpoint),
              VDT_F(link_up),
              VDT_F(engagement),
              VDT_F(aircraft_custom_mode),
              VDT_F(aircraft_armed),
              VDT_F(setpoint_rate_hz),
              VDT_F(setpoints_sent),
              VDT_F(setpoints_withheld),
              VDT_F(telemetry_loss_ratio),
              VDT_F(round_trip_time_s),
              VDT_F(twin_state_age_s),
              VDT_F(sync_position_error_m),
              VDT_F(sync_velocity_error_mps),
              VDT_F(mavlink_errors),
              VDT_F(signing_enabled),
              VDT_F(signing_unsigned_rejected),
              VDT_F(signing_bad_signature),
              VDT_F(signing_replayed),
              VDT_F(signing_other_rejected)};
}
Json to_j(const vdt_msg_ServiceHealth& s) {
  return Json{VDT_F(instance_id), VDT_F(service),  VDT_F(host),     VDT_F(pid),   VDT_F(version),
              VDT_F(state),       VDT_F(stamp_ns), VDT_F(uptime_s), VDT_F(detail)};
}
Json to_j(const vdt_msg_Event& s) {
  return Json{VDT_F(stamp_ns), VDT_F(severity),         VDT_F(source), VDT_F(vehicle_id),
              VDT_F(code),     VDT_F(related_sequence), VDT_F(text)};
}
Json to_j(const vdt_msg_AeroDbAnnouncement& s) {
  return Json{VDT_F(db_id),      VDT_F(version),    VDT_F(format_version), VDT_F(checksum), VDT_F(uri),
              VDT_F(size_bytes), VDT_F(provenance), VDT_F(stamp_ns),       VDT_F(active)};
}
Json to_j(const dds_sequence_octet& s) {
  Json j = Json::array();
  for (uint32_t i = 0; i < s._length; ++i) j.push_back(static_cast<int64_t>(s._buffer[i]));
  return j;
}
Json to_j(const vdt_msg_AeroDbContent& s) {
  return Json{VDT_F(db_id), VDT_F(version), VDT_F(checksum), VDT_F(format_version), VDT_F(bytes)};
}
Json to_j(const vdt_msg_AeroDbSelection& s) {
  return Json{VDT_F(vehicle_id), VDT_F(sequence_number), VDT_F(stamp_ns), VDT_F(operator_id), VDT_F(db_id), VDT_F(force)};
}
Json to_j(const vdt_msg_TrainingProgress& s) {
  return Json{VDT_F(job_id),        VDT_F(stamp_ns),       VDT_F(stage),          VDT_F(coefficient),
              VDT_F(iteration),     VDT_F(max_iterations), VDT_F(log_likelihood), VDT_F(validation_rmse),
              VDT_F(fraction_done), VDT_F(eta_s),          VDT_F(detail)};
}
Json to_j(const vdt_msg_TrainingRequest& s) {
  return Json{VDT_F(job_id), VDT_F(stamp_ns), VDT_F(requester), VDT_F(spec_path)};
}

Json to_j(const vdt_msg_EngagementCommand& s) {
  return Json{VDT_F(vehicle_id), VDT_F(sequence_number), VDT_F(stamp_ns), VDT_F(operator_id), VDT_F(action)};
}

#undef VDT_F

template <class CType>
Json sample_to_json(const void* sample) {
  return to_j(*static_cast<const CType*>(sample));
}

const std::array<TypeEntry, 12> kTypes{{
    {"VehicleState", &vdt_msg_VehicleState_desc, &sample_to_json<vdt_msg_VehicleState>},
    {"OperatorCommand", &vdt_msg_OperatorCommand_desc, &sample_to_json<vdt_msg_OperatorCommand>},
    {"ControlSetpoint", &vdt_msg_ControlSetpoint_desc, &sample_to_json<vdt_msg_ControlSetpoint>},
    {"LinkStatus", &vdt_msg_LinkStatus_desc, &sample_to_json<vdt_msg_LinkStatus>},
    {"ServiceHealth", &vdt_msg_ServiceHealth_desc, &sample_to_json<vdt_msg_ServiceHealth>},
    {"Event", &vdt_msg_Event_desc, &sample_to_json<vdt_msg_Event>},
    {"AeroDbAnnouncement", &vdt_msg_AeroDbAnnouncement_desc, &sample_to_json<vdt_msg_AeroDbAnnouncement>},
    {"AeroDbContent", &vdt_msg_AeroDbContent_desc, &sample_to_json<vdt_msg_AeroDbContent>},
    {"AeroDbSelection", &vdt_msg_AeroDbSelection_desc, &sample_to_json<vdt_msg_AeroDbSelection>},
    {"TrainingProgress", &vdt_msg_TrainingProgress_desc, &sample_to_json<vdt_msg_TrainingProgress>},
    {"TrainingRequest", &vdt_msg_TrainingRequest_desc, &sample_to_json<vdt_msg_TrainingRequest>},
    {"EngagementCommand", &vdt_msg_EngagementCommand_desc, &sample_to_json<vdt_msg_EngagementCommand>},
}};

}  // namespace

const TypeEntry& find_type(std::string_view name) {
  constexpr std::string_view module = "vdt::msg::";
  if (name.substr(0, module.size()) == module) name.remove_prefix(module.size());
  std::string known;
  for (const auto& t : kTypes) {
    if (t.name == name) return t;
    known += (known.empty() ? "" : ", ") + std::string(t.name);
  }
  throw ObserverError("--type '" + std::string(name) + "': not a message type of idl/ (known: " + known +
                      ")");
}

}  // namespace vdt::cyclone
