#pragma once

// The router's periodic statistics as structured log lines: one per endpoint, one for the routing.

#include "vdt/app/logger.hpp"
#include "vdt/mavlink_router/udp_router.hpp"

namespace vdt::mavlink_router_service {

void log_endpoints_opened(const app::Logger& log, const mavlink_router::UdpRouter& router);
void log_stats(const app::Logger& log, const mavlink_router::UdpRouter& router, bool final);

}  // namespace vdt::mavlink_router_service
