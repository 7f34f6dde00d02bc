#pragma once

// Everything of vdt::mavlink_router.

#include "vdt/mavlink_router/address.hpp"
#include "vdt/mavlink_router/config.hpp"
#include "vdt/mavlink_router/endpoint.hpp"
#include "vdt/mavlink_router/endpoint_stats.hpp"
#include "vdt/mavlink_router/error.hpp"
#include "vdt/mavlink_router/filter.hpp"
#include "vdt/mavlink_router/peer_lock.hpp"
#include "vdt/mavlink_router/router.hpp"
#include "vdt/mavlink_router/routing_table.hpp"
#include "vdt/mavlink_router/targets.hpp"
#include "vdt/mavlink_router/udp_router.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
