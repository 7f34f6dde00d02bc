#include "vdt/mavlink/parser.hpp"

#include <algorithm>
#include <cstring>

#include "vdt/mavlink/crc.hpp"

namespace vdt::mavlink {
namespace {

bool is_stx(std::uint8_t b) noexcept {
  return b == kStxV2 || b == kStxV1;
}

bool crc_matches(const std::uint8_t* p, std::size_t header_len, std::size_t len,
                 std::uint8_t crc_extra) noexcept {
  std::uint16_t crc = crc_x25(std::span<const std::uint8_t>(p + 1, header_len - 1 + len));
  crc = crc_accumulate(crc_extra, crc);
  return crc == static_cast<std::uint16_t>(p[header_len + len] | (p[header_len + len + 1] << 8U));
}

enum class Embedded : std::uint8_t { none, checked_frame, maybe };

// An unknown id cannot be checked, so a false start byte in garbage can pose as an unknown frame and swallow
// the real frames behind it. Before such a candidate is delivered, look for a frame of a *known* id with a
// good CRC starting inside it: if there is one, the candidate was a false start. `maybe` means a plausible
// known header whose frame is not complete yet.
Embedded find_embedded_checked_frame(const std::uint8_t* p, std::size_t total, std::size_t avail,
                                     const MessageTable& table) noexcept {
  bool maybe = false;
  for (std::size_t off = 1; off < total; ++off) {
    if (!is_stx(p[off])) {
      continue;
    }
    const std::uint8_t* q = p + off;
    const std::size_t qa = avail - off;
    const bool v1 = q[0] == kStxV1;
    const std::size_t header_len = v1 ? kHeaderLenV1 : kHeaderLenV2;
    if (qa < header_len) {
      maybe = true;
      continue;
    }
    if (!v1 && (q[2] & ~kIncompatKnownMask) != 0) {
      continue;
    }
    const std::uint32_t msgid =
        v1 ? q[5] : (std::uint32_t{q[7]} | (std::uint32_t{q[8]} << 8U) | (std::uint32_t{q[9]} << 16U));
    const MessageInfo* info = table.find(msgid);
    const std::size_t len = q[1];
    if (info == nullptr || len > info->max_length) {
      continue;
    }
    const bool is_signed = !v1 && (q[2] & kIncompatSigned) != 0;
    const std::size_t qtotal = header_len + len + kChecksumLen + (is_signed ? kSignatureBlockLen : 0);
    if (qa < qtotal) {
      maybe = true;
      continue;
    }
    if (crc_matches(q, header_len, len, info->crc_extra)) {
      return Embedded::checked_frame;
    }
  }
  return maybe ? Embedded::maybe : Embedded::none;
}

}  // namespace

bool holds_checked_frame(std::span<const std::uint8_t> datagram) {
  ParserConfig strict;
  strict.deliver_unknown = false;
  StreamParser parser(strict);
  bool checked = false;
  parser.feed_datagram(datagram, [&](const Frame& f) { checked = checked || f.crc_checked; });
  return checked;
}

StreamParser::StreamParser(ParserConfig config, std::optional<SignatureVerifier> verifier)
    : config_(config), verifier_(std::move(verifier)) {}

std::size_t StreamParser::ingest(std::span<const std::uint8_t> bytes) noexcept {
  if (head_ > 0) {
    const std::size_t n = tail_ - head_;
    std::memmove(buf_.data(), buf_.data() + head_, n);
    head_ = 0;
    tail_ = n;
  }
  const std::size_t take = std::min(bytes.size(), buf_.size() - tail_);
  std::memcpy(buf_.data() + tail_, bytes.data(), take);
  tail_ += take;
  return take;
}

StreamParser::Step StreamParser::discard(std::size_t n) noexcept {
  head_ += n;
  stats_.bytes_discarded += n;
  return Step::discarded;
}

// Without more input the candidate at head_ can never complete: count it and rescan from the next byte.
StreamParser::Step StreamParser::incomplete(bool at_end) noexcept {
  if (!at_end) {
    return Step::need_more;
  }
  ++stats_.truncated;
  return discard(1);
}

StreamParser::Step StreamParser::step(bool at_end) {
  const std::size_t avail = tail_ - head_;
  if (avail == 0) {
    if (head_ != 0) {
      head_ = tail_ = 0;
    }
    return Step::need_more;
  }
  const std::uint8_t* p = buf_.data() + head_;
  if (!is_stx(p[0])) {
    const auto* next = std::find_if(p + 1, p + avail, is_stx);
    return discard(static_cast<std::size_t>(next - p));
  }
  const bool v1 = p[0] == kStxV1;
  const std::size_t header_len = v1 ? kHeaderLenV1 : kHeaderLenV2;
  if (!v1 && avail >= 3 && (p[2] & ~kIncompatKnownMask) != 0) {
    // An unknown incompat flag may change the framing itself: nothing after it can be trusted.
    ++stats_.bad_incompat_flags;
    return discard(1);
  }
  if (avail < header_len) {
    return incomplete(at_end);
  }
  const std::size_t len = p[1];
  const bool is_signed = !v1 && (p[2] & kIncompatSigned) != 0;
  const std::size_t total = header_len + len + kChecksumLen + (is_signed ? kSignatureBlockLen : 0);
  if (avail < total) {
    return incomplete(at_end);
  }
  const std::uint32_t msgid =
      v1 ? p[5] : (std::uint32_t{p[7]} | (std::uint32_t{p[8]} << 8U) | (std::uint32_t{p[9]} << 16U));
  const MessageInfo* info = config_.messages.find(msgid);
  if (info == nullptr) {
    if (!config_.deliver_unknown) {
      ++stats_.unknown_id;
      return discard(1);
    }
    switch (find_embedded_checked_frame(p, total, avail, config_.messages)) {
      case Embedded::checked_frame:
        return discard(1);
      case Embedded::maybe:
        if (!at_end) {
          return Step::need_more;
        }
        break;
      case Embedded::none:
        break;
    }
  } else {
    if (!crc_matches(p, header_len, len, info->crc_extra)) {
      ++stats_.bad_crc;
      return discard(1);
    }
    const bool length_ok =
        v1 ? (len >= info->base_length && len <= info->max_length) : len <= info->max_length;
    if (!length_ok) {
      ++stats_.bad_length;
      return discard(total);
    }
  }
  if (v1 && !config_.accept_v1) {
    ++stats_.v1_rejected;
    return discard(total);
  }
  const std::uint8_t sysid = v1 ? p[3] : p[5];
  const std::uint8_t compid = v1 ? p[4] : p[6];
  if (config_.reject_zero_source && (sysid == 0 || compid == 0)) {
    ++stats_.invalid_source;
    return discard(total);
  }
  return accept(total, info);
}

StreamParser::Step StreamParser::accept(std::size_t total, const MessageInfo* info) {
  std::memcpy(frame_.raw.data(), buf_.data() + head_, total);
  frame_.size = static_cast<std::uint16_t>(total);
  frame_.crc_checked = info != nullptr;
  frame_.signature_checked = false;
  if (verifier_) {
    switch (verifier_->check(frame_)) {
      case SignatureCheck::accepted:
        frame_.signature_checked = true;
        break;
      case SignatureCheck::unsigned_accepted:
      case SignatureCheck::unsigned_allowed:
        break;
      case SignatureCheck::bad_signature:
        ++stats_.bad_signature;
        return discard(total);
      case SignatureCheck::replay:
        ++stats_.replay;
        return discard(total);
      case SignatureCheck::stale_stream:
        ++stats_.stale_stream;
        return discard(total);
      case SignatureCheck::stream_table_full:
        ++stats_.stream_table_full;
        return discard(total);
      case SignatureCheck::unsigned_rejected:
        ++stats_.unsigned_rejected;
        return discard(total);
    }
  }
  if (info == nullptr) {
    ++stats_.unknown_id;
  }
  if (frame_.is_v1()) {
    ++stats_.frames_v1;
  }
  if (frame_.is_signed()) {
    ++stats_.frames_signed;
  }
  ++stats_.frames;
  stats_.bytes_delivered += total;
  head_ += total;
  return Step::frame;
}

}  // namespace vdt::mavlink
