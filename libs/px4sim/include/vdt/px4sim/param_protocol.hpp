#pragma once
// PX4's side of the MAVLink parameter protocol over the parameter table (params.hpp): PARAM_REQUEST_LIST
// streams every parameter with its index and the count, PARAM_REQUEST_READ answers by name or by index,
// PARAM_SET answers with PARAM_VALUE holding the value the vehicle now has. Integer parameters travel
// byte-wise in the float field (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE, as PX4).
// Refusals: an unknown name gets no PARAM_VALUE and a STATUSTEXT (PX4's "unknown param"); a value out of
// range, of the wrong type or a parameter that needs a restart is answered with the unchanged value and a
// STATUSTEXT naming the reason, so a ground station sees that the set did not take.
#include <cstdint>
#include <optional>
#include <vector>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/messages_protocol.hpp"
#include "vdt/mavlink/sender.hpp"
#include "vdt/px4sim/commander.hpp"

namespace vdt::px4sim {

// The float of the wire for a parameter value (integers byte-wise) and back.
float encode_param_value(const ParamDef& d, double value);
double decode_param_value(const ParamDef& d, float wire);
mavlink::ParamValue param_value_message(const Px4Params& p, std::size_t index);

struct ParamCounters {
  std::uint64_t lists = 0;
  std::uint64_t reads = 0;
  std::uint64_t sets_accepted = 0;
  std::uint64_t sets_refused = 0;
};

class ParamProtocol {
 public:
  explicit ParamProtocol(Commander& commander) : commander_(commander) {}

  // Handles PARAM_REQUEST_LIST / PARAM_REQUEST_READ / PARAM_SET (targets already checked); false for any
  // other frame. Replies (PARAM_VALUE, STATUSTEXT) are appended to out.
  bool handle(const mavlink::Frame& f, mavlink::Sender& sender, std::vector<mavlink::Frame>& out);
  [[nodiscard]] const ParamCounters& counters() const { return counters_; }

 private:
  void refuse(std::string text, mavlink::Sender& sender, std::vector<mavlink::Frame>& out);

  Commander& commander_;
  ParamCounters counters_{};
};

}  // namespace vdt::px4sim
