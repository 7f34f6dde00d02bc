#include "stats_log.hpp"

#include <string>

namespace vdt::mavlink_router_service {

using mavlink_router::UdpRouter;

namespace {
std::string peer_text(const mavlink_router::Endpoint& e) {
  const auto p = e.peer();
  return p ? mavlink_router::to_string(*p) : std::string("none");
}
}  // namespace

void log_endpoints_opened(const app::Logger& log, const UdpRouter& router) {
  for (std::size_t i = 0; i < router.endpoint_count(); ++i) {
    const auto& e = router.endpoint(i);
    log.info("endpoint.open", {{"endpoint", e.name()},
                               {"mode", mavlink_router::to_string(e.config().mode)},
                               {"local", mavlink_router::to_string(e.local_address())},
                               {"peer", peer_text(e)},
                               {"allow_remote", e.config().allow_remote}});
  }
}

void log_stats(const app::Logger& log, const UdpRouter& router, bool final) {
  const char* event = final ? "router.final_stats" : "router.stats";
  for (std::size_t i = 0; i < router.endpoint_count(); ++i) {
    const auto& e = router.endpoint(i);
    const auto& s = e.stats();
    const auto& p = e.parser_stats();
    log.info(event, {{"endpoint", e.name()},
                     {"peer", peer_text(e)},
                     {"rx_datagrams", s.rx_datagrams},
                     {"rx_bytes", s.rx_bytes},
                     {"rx_frames", p.frames},
                     {"rx_unknown_id", p.unknown_id},
                     {"rx_discarded_bytes", p.bytes_discarded},
                     {"parse_errors", p.errors()},
                     {"bad_crc", p.bad_crc},
                     {"truncated", p.truncated},
                     {"bad_length", p.bad_length},
                     {"bad_incompat_flags", p.bad_incompat_flags},
                     {"invalid_source", p.invalid_source},
                     {"rx_foreign", s.rx_foreign},
                     {"rx_errors", s.rx_errors},
                     {"tx_frames", s.tx_frames},
                     {"tx_bytes", s.tx_bytes},
                     {"drops", s.drops()},
                     {"drop_filtered", s.drop_filtered},
                     {"drop_no_peer", s.drop_no_peer},
                     {"drop_would_block", s.drop_would_block},
                     {"tx_errors", s.tx_errors},
                     {"peer_locks", s.peer_locks}});
  }
  const auto& r = router.router().stats();
  log.info(final ? "router.final_routing" : "router.routing",
           {{"frames", r.frames},
            {"broadcast", r.broadcast},
            {"targeted", r.targeted},
            {"flooded", r.flooded},
            {"unroutable", r.unroutable},
            {"loop_blocked", r.loop_blocked},
            {"unchecked", r.unchecked},
            {"known_components", router.router().table().known_components()}});
}

}  // namespace vdt::mavlink_router_service
