// Maps each message type to its generated Fast DDS type support, and says whether it is keyed.
#pragma once

#include <vdt/msg/aerodbPubSubTypes.h>
#include <vdt/msg/control_setpointPubSubTypes.h>
#include <vdt/msg/engagement_commandPubSubTypes.h>
#include <vdt/msg/eventPubSubTypes.h>
#include <vdt/msg/link_statusPubSubTypes.h>
#include <vdt/msg/operator_commandPubSubTypes.h>
#include <vdt/msg/service_healthPubSubTypes.h>
#include <vdt/msg/training_progressPubSubTypes.h>
#include <vdt/msg/vehicle_statePubSubTypes.h>

#include "vdt/msg/reflect.hpp"

namespace vdt::bus {

template <class T>
struct TypeSupport;

#define VDT_BUS_TYPE_SUPPORT(Type)         \
  template <>                              \
  struct TypeSupport<msg::Type> {          \
    using PubSubType = msg::Type##PubSubType; \
  };
VDT_BUS_TYPE_SUPPORT(VehicleState)
VDT_BUS_TYPE_SUPPORT(OperatorCommand)
VDT_BUS_TYPE_SUPPORT(ControlSetpoint)
VDT_BUS_TYPE_SUPPORT(LinkStatus)
VDT_BUS_TYPE_SUPPORT(ServiceHealth)
VDT_BUS_TYPE_SUPPORT(Event)
VDT_BUS_TYPE_SUPPORT(AeroDbAnnouncement)
VDT_BUS_TYPE_SUPPORT(AeroDbContent)
VDT_BUS_TYPE_SUPPORT(AeroDbSelection)
VDT_BUS_TYPE_SUPPORT(TrainingProgress)
VDT_BUS_TYPE_SUPPORT(TrainingRequest)
VDT_BUS_TYPE_SUPPORT(EngagementCommand)
#undef VDT_BUS_TYPE_SUPPORT

template <class T>
constexpr bool is_keyed() {
  return !msg::reflect::StructInfo<T>::key_field.empty();
}

}  // namespace vdt::bus
