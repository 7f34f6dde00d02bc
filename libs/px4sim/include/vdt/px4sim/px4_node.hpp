#pragma once
// One of the vehicle's MAVLink links without a socket: datagrams in, frames out (PX4 runs one mavlink instance
// per link; several Px4Nodes share one Commander). It parses (and, with a key, verifies signatures), drops what
// PX4 drops (its own sysid/compid, other targets), answers COMMAND_LONG / COMMAND_INT with COMMAND_ACK,
// TIMESYNC requests, SET_MESSAGE_INTERVAL and REQUEST_MESSAGE (AUTOPILOT_VERSION among the messages), runs
// the parameter and mission protocols, passes setpoints to the commander and streams telemetry at its rates.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/parser.hpp"
#include "vdt/mavlink/sender.hpp"
#include "vdt/mavlink/signing.hpp"
#include "vdt/px4sim/commander.hpp"
#include "vdt/px4sim/mission_protocol.hpp"
#include "vdt/px4sim/param_protocol.hpp"
#include "vdt/px4sim/signing_store.hpp"
#include "vdt/px4sim/telemetry.hpp"

namespace vdt::px4sim {

struct SigningOptions {
  // A constructor rather than an aggregate, so that callers naming only the first fields stay warning-free.
  SigningOptions(std::optional<mavlink::SigningKey> key_, bool require_signed_ = true, std::uint8_t link_id_ = 0,
                 mavlink::UnixClock clock_ = mavlink::system_unix_us, std::shared_ptr<SigningKeyStore> store_ = {})
      : key(std::move(key_)),
        require_signed(require_signed_),
        link_id(link_id_),
        clock(std::move(clock_)),
        store(std::move(store_)) {}

  std::optional<mavlink::SigningKey> key;  // used when there is no store
  bool require_signed = true;  // MAV_SIGN_MODE "always": unsigned frames rejected except the allow-list
  std::uint8_t link_id = 0;
  mavlink::UnixClock clock = mavlink::system_unix_us;
  // The vehicle's key file (shared by its links): the key comes from here, SETUP_SIGNING on a trusted link
  // replaces it. Not provisioned yet and signing required: every frame is refused except on a trusted link.
  std::shared_ptr<SigningKeyStore> store;
};

// AUTOPILOT_VERSION.capabilities: what PX4 sets and this stand-in implements (PX4 also sets MISSION_FLOAT,
// FTP, SET_ATTITUDE_TARGET, SET_POSITION_TARGET_GLOBAL_INT, MISSION_FENCE and MISSION_RALLY, which it lacks).
inline constexpr std::uint64_t kCapabilities =
    mavlink::capability::mission_int | mavlink::capability::command_int |
    mavlink::capability::param_encode_bytewise | mavlink::capability::set_position_target_local_ned |
    mavlink::capability::mavlink2;

struct NodeCounters {
  std::uint64_t ignored_own_source = 0;  // frames carrying the vehicle's own sysid/compid
  std::uint64_t ignored_target = 0;      // commands and setpoints addressed to someone else
  std::uint64_t setpoints_accepted = 0;
  std::uint64_t setpoints_rejected = 0;
  std::uint64_t commands = 0;
  std::uint64_t unprovisioned_rejected = 0;   // signing required but no key yet (untrusted link)
  std::uint64_t setup_signing_accepted = 0;   // keys stored from SETUP_SIGNING
  std::uint64_t setup_signing_refused = 0;    // SETUP_SIGNING on an untrusted link, without a store, or unstorable
};

// Frames this link refused for signing reasons: the parser's counts plus the node's own.
std::uint64_t signing_rejections(const mavlink::ParserStats& parser, const NodeCounters& node) noexcept;

class Px4Node {
 public:
  Px4Node(Commander& commander, std::optional<SigningOptions> signing = std::nullopt);

  // One datagram from the peer at now_s; immediate replies are appended to `out`.
  void receive(std::span<const std::uint8_t> datagram, double now_s, std::vector<mavlink::Frame>& out);
  // Status texts and the telemetry due at now_s, from the measured snapshot (the only link: it takes the
  // commander's announcements itself).
  void emit(double now_s, const VehicleSnapshot& measured, std::vector<mavlink::Frame>& out);
  // The same for one of several links: the announcements were taken once and go to every link.
  void emit(double now_s, const VehicleSnapshot& measured, const Announcements& news, std::vector<mavlink::Frame>& out);

  [[nodiscard]] const mavlink::ParserStats& parser_stats() const { return parser_.stats(); }
  [[nodiscard]] const NodeCounters& counters() const { return counters_; }
  [[nodiscard]] const ParamCounters& param_counters() const { return params_.counters(); }
  [[nodiscard]] const MissionCounters& mission_counters() const { return missions_.counters(); }
  TelemetryRates& rates() { return rates_; }
  // PX4's USB link: SETUP_SIGNING is accepted here only, and unsigned frames are accepted here even when
  // signing is required (MAV_SIGN_MODE 1, "signing on non-USB links").
  void set_trusted_link(bool trusted);
  [[nodiscard]] bool trusted_link() const noexcept { return trusted_; }
  [[nodiscard]] bool signing_active() const noexcept { return sender_.signing(); }

  // One message of the telemetry set built from the last snapshot (REQUEST_MESSAGE); false if not one.
  bool build(std::uint32_t msgid, double now_s, std::vector<mavlink::Frame>& out);

 private:
  void dispatch(const mavlink::Frame& f, double now_s, std::vector<mavlink::Frame>& out);
  void command(const mavlink::CommandLong& c, std::uint8_t from_sys, std::uint8_t from_comp, double now_s,
               std::vector<mavlink::Frame>& out);
  [[nodiscard]] bool for_us(std::uint8_t target_system, std::uint8_t target_component) const;
  // Rebuilds verifier and signer when the store has a new key (or the link's trust changed).
  void sync_signing(bool force = false);
  void setup_signing(const mavlink::SetupSigning& s, std::vector<mavlink::Frame>& out);
  // A STATUSTEXT when signing rejections grew, at most every kRejectionReportPeriodS.
  void report_rejections(double now_s, std::vector<mavlink::Frame>& out);
  void status_text(mavlink::MavSeverity severity, const std::string& text, std::vector<mavlink::Frame>& out);

  Commander& commander_;
  mavlink::StreamParser parser_;
  mavlink::Sender sender_;
  TelemetryRates rates_;
  VehicleSnapshot last_{};
  NodeCounters counters_{};
  ParamProtocol params_;
  MissionProtocol missions_;
  std::optional<SigningOptions> signing_;
  bool trusted_ = false;
  std::uint64_t store_generation_ = 0;
  std::uint64_t rejections_reported_ = 0;
  double next_rejection_report_s_ = 0.0;
};

inline constexpr double kRejectionReportPeriodS = 5.0;

}  // namespace vdt::px4sim
