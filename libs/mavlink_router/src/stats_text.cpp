#include <string>

#include "vdt/mavlink_router/endpoint_stats.hpp"
#include "vdt/mavlink_router/router.hpp"

namespace vdt::mavlink_router {
namespace {
void add(std::string& s, const char* key, std::uint64_t v) {
  s += (s.empty() ? "" : " ") + std::string(key) + "=" + std::to_string(v);
}
}  // namespace

std::string to_string(const EndpointStats& st) {
  std::string s;
  add(s, "rx_datagrams", st.rx_datagrams);
  add(s, "rx_bytes", st.rx_bytes);
  add(s, "rx_foreign", st.rx_foreign);
  add(s, "rx_errors", st.rx_errors);
  add(s, "tx_frames", st.tx_frames);
  add(s, "tx_bytes", st.tx_bytes);
  add(s, "drop_filtered", st.drop_filtered);
  add(s, "drop_no_peer", st.drop_no_peer);
  add(s, "drop_would_block", st.drop_would_block);
  add(s, "tx_errors", st.tx_errors);
  add(s, "peer_locks", st.peer_locks);
  return s;
}

std::string to_string(const RouteStats& st) {
  std::string s;
  add(s, "frames", st.frames);
  add(s, "broadcast", st.broadcast);
  add(s, "targeted", st.targeted);
  add(s, "flooded", st.flooded);
  add(s, "unroutable", st.unroutable);
  add(s, "loop_blocked", st.loop_blocked);
  add(s, "unchecked", st.unchecked);
  return s;
}

}  // namespace vdt::mavlink_router
