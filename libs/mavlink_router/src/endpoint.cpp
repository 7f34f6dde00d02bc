#include "vdt/mavlink_router/endpoint.hpp"

#include <utility>

namespace vdt::mavlink_router {

mavlink::ParserConfig router_parser_config() {
  mavlink::ParserConfig p;
  p.deliver_unknown = true;
  p.reject_zero_source = true;  // 0 is broadcast: no frame can come from it, and it cannot be learned
  p.accept_v1 = true;
  return p;
}

Endpoint::Endpoint(EndpointConfig config) : link_(std::move(config)), parser_(router_parser_config()) {}

}  // namespace vdt::mavlink_router
