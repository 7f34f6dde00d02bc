#pragma once
// PX4's side of the MAVLink mission protocol, one instance per link (a transfer belongs to the link that
// started it; the mission itself lives in the Commander and is shared):
//   upload    MISSION_COUNT -> MISSION_REQUEST_INT 0..n-1 (each re-sent after 0.5 s, 5 times, then the
//             transfer is dropped with MISSION_ACK OPERATION_CANCELLED) -> MISSION_ACK; every item is checked
//             (mission_item_problem) and the first bad one ends the transfer with its MISSION_ACK result;
//             the old mission stays until the whole new one has arrived. COUNT 0 clears.
//   download  MISSION_REQUEST_LIST -> MISSION_COUNT; MISSION_REQUEST_INT (or MISSION_REQUEST) i ->
//             MISSION_ITEM_INT i; the ground's MISSION_ACK ends it.
//   clear     MISSION_CLEAR_ALL -> MISSION_ACK ACCEPTED.
//   current   MISSION_SET_CURRENT -> MISSION_CURRENT.
// Geofence and rally points are not stored: their lists are empty (COUNT 0) and uploads are refused with
// MAV_MISSION_UNSUPPORTED.
#include <cstdint>
#include <optional>
#include <vector>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/messages_protocol.hpp"
#include "vdt/mavlink/sender.hpp"
#include "vdt/px4sim/commander.hpp"

namespace vdt::px4sim {

struct MissionCounters {
  std::uint64_t uploads = 0;       // completed
  std::uint64_t uploads_failed = 0;
  std::uint64_t downloads = 0;     // MISSION_COUNT answers
  std::uint64_t clears = 0;
};

mavlink::MissionCurrent mission_current_message(const Commander& c);

class MissionProtocol {
 public:
  explicit MissionProtocol(Commander& commander) : commander_(commander) {}

  // A mission message (targets already checked); false for any other frame.
  bool handle(const mavlink::Frame& f, double now_s, mavlink::Sender& sender, std::vector<mavlink::Frame>& out);
  // Re-sends an unanswered item request, or gives the transfer up.
  void tick(double now_s, mavlink::Sender& sender, std::vector<mavlink::Frame>& out);
  [[nodiscard]] bool uploading() const { return upload_.has_value(); }
  [[nodiscard]] const MissionCounters& counters() const { return counters_; }

  static constexpr double kRetryS = 0.5;
  static constexpr int kAttempts = 5;

 private:
  struct Upload {
    std::uint8_t sysid = 0, compid = 0;
    std::uint16_t count = 0;
    std::vector<mavlink::MissionItemInt> items;
    double requested_s = 0.0;
    int attempts = 0;
  };
  void request_next(double now_s, mavlink::Sender& sender, std::vector<mavlink::Frame>& out);
  void ack(std::uint8_t sysid, std::uint8_t compid, mavlink::MavMissionResult r, mavlink::MavMissionType type,
           mavlink::Sender& sender, std::vector<mavlink::Frame>& out);

  Commander& commander_;
  std::optional<Upload> upload_;
  MissionCounters counters_{};
};

}  // namespace vdt::px4sim
