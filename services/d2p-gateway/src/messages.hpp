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

// Frames from the aircraft link that the signature verifier refused (every reason).
std::uint64_t signing_rejections(const mavlink::ParserStats& ps) noexcept;
// LinkStatus signing_* from the bridge's parser counters.
void set_signing(msg::LinkStatus& s, bool enabled, const mavlink::ParserStats& ps);
// The signing.rejected event's text: "12 frames refused since start: 10 unsigned, 1 bad signature, 1 replayed, 0 other".
std::string signing_rejection_text(const mavlink::ParserStats& ps);

}  // namespace vdt::d2p_gateway
