#pragma once

// Conversions between the bridge's plain values and the bus messages.

#include "vdt/d2p/bridge.hpp"
#include "vdt/msg/control_setpoint.h"
#include "vdt/msg/link_status.h"
#include "vdt/msg/vehicle_state.h"
#include "vdt/msg/event.h"

namespace vdt::d2p_gateway {

d2p::TwinSample twin_sample(const msg::VehicleState& s);
// The physical state (source PHYSICAL) or, for a re-anchor, the state the twin must take.
msg::VehicleState vehicle_state(const std::string& vehicle_id, const d2p::AircraftState& a, std::uint32_t sequence,
                                msg::StateSource source);
msg::ControlSetpoint control_setpoint(const std::string& vehicle_id, const d2p::Setpoint& sp, std::uint32_t sequence,
                                      std::int64_t sent_ns);
msg::LinkStatus link_status(const std::string& vehicle_id, const std::string& endpoint, const d2p::LinkReport& r,
                            std::int64_t stamp_ns);
msg::Severity severity(d2p::EventSeverity s);

}  // namespace vdt::d2p_gateway
