#pragma once

// Stream parser: bytes in, frames out. Works for byte streams (serial, TCP) and for datagrams (UDP: one
// datagram may carry several frames). Resynchronises after garbage by rescanning from the byte after a
// rejected start byte, so a real frame hidden behind a false start is still found. No heap use per frame:
// bytes live in a fixed buffer and the delivered Frame is a member.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/message_table.hpp"
#include "vdt/mavlink/messages.hpp"
#include "vdt/mavlink/verifier.hpp"

namespace vdt::mavlink {

// Error counters by kind. Invariant (checked by the fuzz run):
// bytes_in == bytes of delivered frames + bytes_discarded + pending().
struct ParserStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_delivered = 0;
  std::uint64_t bytes_discarded = 0;  // garbage and rejected frames
  std::uint64_t frames = 0;           // delivered, including unknown ids in router mode
  std::uint64_t frames_v1 = 0;
  std::uint64_t frames_signed = 0;
  std::uint64_t unknown_id = 0;  // id not in the table: delivered unchecked, or dropped when strict
  std::uint64_t bad_crc = 0;
  std::uint64_t bad_signature = 0;
  std::uint64_t replay = 0;
  std::uint64_t stale_stream = 0;  // new signing stream too old
  std::uint64_t stream_table_full = 0;
  std::uint64_t unsigned_rejected = 0;   // includes MAVLink 1 frames when signing is required
  std::uint64_t truncated = 0;           // frame cut short by the end of a datagram or of the input
  std::uint64_t bad_incompat_flags = 0;  // an incompat bit other than "signed"
  std::uint64_t bad_length = 0;          // payload longer than the message's full length (v1: not base..full)
  std::uint64_t invalid_source = 0;      // sysid or compid 0 with reject_zero_source
  std::uint64_t v1_rejected = 0;         // MAVLink 1 frame while accept_v1 is off

  [[nodiscard]] std::uint64_t errors() const noexcept {
    return bad_crc + bad_signature + replay + stale_stream + stream_table_full + unsigned_rejected +
           truncated + bad_incompat_flags + bad_length + invalid_source + v1_rejected;
  }
};

// "frames=12 bad_crc=1 ..." with every non-zero counter, for logs and test diagnostics.
std::string to_string(const ParserStats& stats);

struct ParserConfig {
  MessageTable messages = kCommonMessages;
  bool accept_v1 = true;
  // Router behaviour: a frame whose id is not in `messages` is delivered with crc_checked == false so it can
  // be forwarded. Off (strict endpoint): such a frame is counted and skipped like garbage.
  bool deliver_unknown = true;
  // sysid 0 and compid 0 are broadcast addresses, never a valid source; a strict receiver drops them.
  bool reject_zero_source = true;
};

// True when the datagram carries at least one whole frame of a known message whose CRC checks: enough to
// believe that its sender speaks MAVLink (a peer lock asks this before it trusts a new sender).
[[nodiscard]] bool holds_checked_frame(std::span<const std::uint8_t> datagram);

class StreamParser {
 public:
  explicit StreamParser(ParserConfig config = {}, std::optional<SignatureVerifier> verifier = std::nullopt);

  // Stream semantics: an incomplete frame at the end waits for the next call.
  template <class Sink>
  void feed(std::span<const std::uint8_t> bytes, Sink&& sink) {
    stats_.bytes_in += bytes.size();
    while (!bytes.empty()) {
      const std::size_t taken = ingest(bytes);
      bytes = bytes.subspan(taken);
      // A full buffer always holds a complete candidate, so waiting can never be right then; the guard keeps
      // that argument from being load-bearing for termination.
      drain(taken == 0, sink);
    }
  }

  // Datagram semantics: the datagram ends here, so leftover bytes are a truncated frame (or garbage) and are
  // rescanned, then dropped. Also use at the end of a finite stream.
  template <class Sink>
  void feed_datagram(std::span<const std::uint8_t> datagram, Sink&& sink) {
    feed(datagram, sink);
    flush(sink);
  }

  template <class Sink>
  void flush(Sink&& sink) {
    drain(true, sink);
  }

  [[nodiscard]] const ParserStats& stats() const noexcept { return stats_; }
  [[nodiscard]] std::size_t pending() const noexcept { return tail_ - head_; }
  [[nodiscard]] const ParserConfig& config() const noexcept { return config_; }
  [[nodiscard]] const std::optional<SignatureVerifier>& verifier() const noexcept { return verifier_; }
  // A new key (SETUP_SIGNING) or none: the stream table starts empty, counters are kept.
  void set_verifier(std::optional<SignatureVerifier> verifier) { verifier_ = std::move(verifier); }

 private:
  enum class Step : std::uint8_t { need_more, discarded, frame };

  template <class Sink>
  void drain(bool at_end, Sink& sink) {
    for (;;) {
      const Step s = step(at_end);
      if (s == Step::need_more) {
        return;
      }
      if (s == Step::frame) {
        sink(std::as_const(frame_));
      }
    }
  }

  std::size_t ingest(std::span<const std::uint8_t> bytes) noexcept;
  Step step(bool at_end);
  Step discard(std::size_t n) noexcept;
  Step incomplete(bool at_end) noexcept;
  Step accept(std::size_t total, const MessageInfo* info);

  ParserConfig config_;
  std::optional<SignatureVerifier> verifier_;
  // Twice a maximal frame: after compaction a pending partial frame (< 280 bytes) always leaves room.
  std::array<std::uint8_t, 2 * kMaxFrameLen> buf_{};
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  Frame frame_{};
  ParserStats stats_{};
};

}  // namespace vdt::mavlink
