// The topic catalog: the one place where topic names, their types and QoS are defined. Services, the vdt
// observer, the recorder and docs/ARCHITECTURE.md (checked by a test) all take them from here.
#pragma once

#include <string_view>
#include <tuple>

#include "vdt/bus/qos.hpp"
#include "vdt/bus/type_support.hpp"

namespace vdt::bus {

template <class T>
struct Topic {
  using Type = T;
  std::string_view name;
  const QosSpec& qos;
  std::string_view description;
};

namespace topics {
inline constexpr Topic<msg::VehicleState> twin_state{"vdt/twin/vehicle_state", kStreamQos,
                                                     "state of each digital twin, from flight-dynamics"};
inline constexpr Topic<msg::VehicleState> physical_state{"vdt/physical/vehicle_state", kStreamQos,
                                                         "state of each aircraft from its telemetry, from d2p-gateway"};
inline constexpr Topic<msg::OperatorCommand> operator_command{"vdt/operator/command", kCommandQos,
                                                              "operator commands to a twin"};
inline constexpr Topic<msg::VehicleState> twin_reanchor{"vdt/twin/reanchor", kCommandQos,
                                                        "aircraft state a twin must jump to, from d2p-gateway at engagement"};
inline constexpr Topic<msg::EngagementCommand> engagement_command{"vdt/d2p/engagement_command", kCommandQos,
                                                                  "engage or disengage an aircraft from its twin"};
inline constexpr Topic<msg::ControlSetpoint> control_setpoint{"vdt/d2p/control_setpoint", kStreamQos,
                                                              "setpoints sent to each aircraft, as sent"};
inline constexpr Topic<msg::LinkStatus> link_status{"vdt/d2p/link_status", kStatusQos,
                                                    "D2P link and engagement state per aircraft"};
inline constexpr Topic<msg::ServiceHealth> service_health{"vdt/system/health", kHealthQos,
                                                          "health of every process, 1 Hz, with liveliness"};
inline constexpr Topic<msg::Event> event{"vdt/system/event", kEventQos,
                                         "warnings, rejected commands and notable happenings"};
inline constexpr Topic<msg::AeroDbAnnouncement> aerodb{"vdt/aerodb/announcement", kStatusQos,
                                                       "aerodynamic databases on offer, from aerodb-service"};
inline constexpr Topic<msg::AeroDbContent> aerodb_content{"vdt/aerodb/content", kDocumentQos,
                                                          "content of each database on offer, from aerodb-service"};
inline constexpr Topic<msg::AeroDbSelection> aerodb_selection{"vdt/aerodb/selection", kCommandQos,
                                                              "operator requests to fly a twin on another database"};
inline constexpr Topic<msg::TrainingRequest> training_request{"vdt/surrogate/training_request", kCommandQos,
                                                              "requests for surrogate-trainer jobs"};
inline constexpr Topic<msg::TrainingProgress> training_progress{"vdt/surrogate/training_progress", kStatusQos,
                                                                "progress of surrogate-trainer jobs"};
}  // namespace topics

// Calls f(topic) for every topic of the catalog, each with its own type.
template <class F>
void for_each_topic(F&& f) {
  f(topics::twin_state);
  f(topics::physical_state);
  f(topics::operator_command);
  f(topics::twin_reanchor);
  f(topics::engagement_command);
  f(topics::control_setpoint);
  f(topics::link_status);
  f(topics::service_health);
  f(topics::event);
  f(topics::aerodb);
  f(topics::aerodb_content);
  f(topics::aerodb_selection);
  f(topics::training_request);
  f(topics::training_progress);
}

}  // namespace vdt::bus
