#include "vdt/mavlink_router/router.hpp"

#include <string>

#include "vdt/mavlink_router/error.hpp"
#include "vdt/mavlink_router/targets.hpp"

namespace vdt::mavlink_router {

Router::Router(std::size_t endpoint_count)
    : count_(endpoint_count),
      all_(endpoint_count >= kMaxEndpoints ? ~EndpointMask{0} : endpoint_bit(endpoint_count) - 1) {
  if (endpoint_count == 0 || endpoint_count > kMaxEndpoints) {
    throw RouterError("mavlink router: " + std::to_string(endpoint_count) + " endpoints; 1 to " +
                      std::to_string(kMaxEndpoints) + " are supported");
  }
}

EndpointMask Router::route(std::size_t source, const mavlink::Frame& frame) noexcept {
  ++stats_.frames;
  if (source >= count_) {
    ++stats_.unroutable;
    return 0;
  }
  if (frame.crc_checked) {
    table_.learn(frame.sysid(), frame.compid(), source);
  } else {
    ++stats_.unchecked;
  }
  const EndpointMask others = all_ & ~endpoint_bit(source);
  EndpointMask out = others;
  const auto target = frame_target(frame);
  if (!target || target->system == 0) {
    ++stats_.broadcast;
  } else if (const EndpointMask sys = table_.system(target->system); sys == 0) {
    ++stats_.flooded;
  } else {
    ++stats_.targeted;
    const EndpointMask comp =
        target->component == 0 ? 0 : table_.component(target->system, target->component);
    out = (comp != 0 ? comp : sys) & others;
  }
  // Where the source itself lives, beyond the endpoint it came in on, is a loop back towards it.
  const EndpointMask source_elsewhere = table_.component(frame.sysid(), frame.compid()) & out;
  if (source_elsewhere != 0) {
    stats_.loop_blocked += static_cast<std::uint64_t>(std::popcount(source_elsewhere));
    out &= ~source_elsewhere;
  }
  if (out == 0) {
    ++stats_.unroutable;
  }
  return out;
}

}  // namespace vdt::mavlink_router
