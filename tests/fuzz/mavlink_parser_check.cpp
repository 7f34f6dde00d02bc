#include "mavlink_parser_check.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

namespace vdt::mavlink::fuzz {
namespace {

struct Collect {
  std::vector<Frame>* frames;
  void operator()(const Frame& f) const { frames->push_back(f); }
};

StreamParser make_parser(std::uint8_t cfg) {
  ParserConfig config;
  config.deliver_unknown = (cfg & config_bit::deliver_unknown) != 0;
  config.accept_v1 = (cfg & config_bit::reject_v1) == 0;
  config.reject_zero_source = (cfg & config_bit::reject_zero_source) != 0;
  std::optional<SignatureVerifier> verifier;
  if ((cfg & config_bit::verify_signatures) != 0) {
    SigningPolicy policy;
    policy.require_signed = (cfg & config_bit::require_signed) != 0;
    verifier.emplace(fuzz_key(), policy, [] { return kFuzzClockUnixUs; });
  }
  return StreamParser(config, std::move(verifier));
}

bool same_stats(const ParserStats& a, const ParserStats& b) {
  return a.bytes_in == b.bytes_in && a.bytes_delivered == b.bytes_delivered &&
         a.bytes_discarded == b.bytes_discarded && a.frames == b.frames && a.frames_v1 == b.frames_v1 &&
         a.frames_signed == b.frames_signed && a.unknown_id == b.unknown_id && a.bad_crc == b.bad_crc &&
         a.bad_signature == b.bad_signature && a.replay == b.replay && a.stale_stream == b.stale_stream &&
         a.stream_table_full == b.stream_table_full && a.unsigned_rejected == b.unsigned_rejected &&
         a.truncated == b.truncated && a.bad_incompat_flags == b.bad_incompat_flags &&
         a.bad_length == b.bad_length && a.invalid_source == b.invalid_source &&
         a.v1_rejected == b.v1_rejected;
}

void add(ParserStats& t, const ParserStats& s) {
  t.bytes_in += s.bytes_in;
  t.bytes_delivered += s.bytes_delivered;
  t.bytes_discarded += s.bytes_discarded;
  t.frames += s.frames;
  t.frames_v1 += s.frames_v1;
  t.frames_signed += s.frames_signed;
  t.unknown_id += s.unknown_id;
  t.bad_crc += s.bad_crc;
  t.bad_signature += s.bad_signature;
  t.replay += s.replay;
  t.stale_stream += s.stale_stream;
  t.stream_table_full += s.stream_table_full;
  t.unsigned_rejected += s.unsigned_rejected;
  t.truncated += s.truncated;
  t.bad_incompat_flags += s.bad_incompat_flags;
  t.bad_length += s.bad_length;
  t.invalid_source += s.invalid_source;
  t.v1_rejected += s.v1_rejected;
}

// Known message: the zero-filled payload must survive decode and re-encode byte for byte.
std::optional<std::string> check_codec(const Frame& f) {
  std::optional<std::string> problem;
  for_each_message(CommonMessages{}, [&](auto tag) {
    using M = decltype(tag);
    if (M::kId != f.msgid()) {
      return;
    }
    const auto msg = decode<M>(f);
    std::array<std::uint8_t, kMaxPayloadLen> encoded{};
    const std::size_t n = encode_payload(*msg, encoded);
    std::array<std::uint8_t, kMaxPayloadLen> expected{};
    const auto payload = f.payload();
    std::copy_n(payload.begin(), std::min<std::size_t>(payload.size(), n), expected.begin());
    if (std::memcmp(encoded.data(), expected.data(), n) != 0) {
      problem = std::string("decode/encode changed the payload of ") + std::string(M::kName);
    }
  });
  return problem;
}

std::optional<std::string> check_frame(const Frame& f, std::uint8_t cfg) {
  const std::size_t expected_size =
      f.header_length() + f.payload_length() + kChecksumLen + (f.is_signed() ? kSignatureBlockLen : 0);
  if (f.size != expected_size || f.size > kMaxFrameLen) {
    return "frame size does not match its header";
  }
  if (f.raw[0] != kStxV1 && f.raw[0] != kStxV2) {
    return "frame does not start with a start byte";
  }
  if ((f.incompat_flags() & ~kIncompatKnownMask) != 0) {
    return "frame with unknown incompat flags delivered";
  }
  const MessageInfo* info = kCommonMessages.find(f.msgid());
  if (f.crc_checked != (info != nullptr)) {
    return "crc_checked does not reflect the message table";
  }
  if (info != nullptr) {
    std::uint16_t crc =
        crc_x25(std::span<const std::uint8_t>(f.raw.data() + 1, f.header_length() - 1 + f.payload_length()));
    crc = crc_accumulate(info->crc_extra, crc);
    if (crc != f.checksum()) {
      return "checked frame with a wrong CRC delivered";
    }
    if (f.payload_length() > info->max_length) {
      return "over-long payload delivered";
    }
    if (auto p = check_codec(f)) {
      return p;
    }
  } else if ((cfg & config_bit::deliver_unknown) == 0) {
    return "unknown id delivered by a strict receiver";
  }
  if (f.is_v1() && (cfg & config_bit::reject_v1) != 0) {
    return "MAVLink 1 frame delivered although rejected by configuration";
  }
  if ((cfg & config_bit::reject_zero_source) != 0 && (f.sysid() == 0 || f.compid() == 0)) {
    return "frame from source 0 delivered";
  }
  const bool verifying = (cfg & config_bit::verify_signatures) != 0;
  if (verifying && f.is_signed() && (!f.signature_checked || !signature_matches(fuzz_key(), f))) {
    return "signed frame delivered without a valid signature";
  }
  if (verifying && (cfg & config_bit::require_signed) != 0 && !f.is_signed()) {
    const auto& allowed = SigningPolicy{}.unsigned_allowed;
    if (std::find(allowed.begin(), allowed.end(), f.msgid()) == allowed.end()) {
      return "unsigned frame delivered although signing is required";
    }
  }
  return std::nullopt;
}

}  // namespace

SigningKey fuzz_key() {
  return SigningKey::from_passphrase("vdt-fuzz");
}

std::optional<std::string> check_parser_input(std::span<const std::uint8_t> input, ParserStats* totals) {
  if (input.empty()) {
    return std::nullopt;
  }
  const std::uint8_t cfg = input[0];
  const auto stream = input.subspan(1);

  StreamParser whole = make_parser(cfg);
  std::vector<Frame> frames_whole;
  whole.feed_datagram(stream, Collect{&frames_whole});

  StreamParser chunked = make_parser(cfg);
  std::vector<Frame> frames_chunked;
  std::uint32_t lcg = static_cast<std::uint32_t>(stream.size()) * 2654435761U + cfg;
  for (std::size_t pos = 0; pos < stream.size();) {
    lcg = lcg * 1664525U + 1013904223U;
    const std::size_t n = std::min<std::size_t>(stream.size() - pos, 1 + (lcg >> 24U) % 97U);
    chunked.feed(stream.subspan(pos, n), Collect{&frames_chunked});
    pos += n;
  }
  chunked.flush(Collect{&frames_chunked});

  const ParserStats& s = whole.stats();
  if (totals != nullptr) {
    add(*totals, s);
  }
  if (!same_stats(s, chunked.stats())) {
    return "stats differ between whole and chunked input: " + to_string(s) + " vs " +
           to_string(chunked.stats());
  }
  if (frames_whole.size() != frames_chunked.size()) {
    return "frame count differs between whole and chunked input";
  }
  for (std::size_t i = 0; i < frames_whole.size(); ++i) {
    if (!std::ranges::equal(frames_whole[i].bytes(), frames_chunked[i].bytes())) {
      return "frame " + std::to_string(i) + " differs between whole and chunked input";
    }
  }
  if (whole.pending() != 0 || chunked.pending() != 0) {
    return "bytes left pending after flush";
  }
  if (s.bytes_in != stream.size() || s.bytes_in != s.bytes_delivered + s.bytes_discarded) {
    return "byte accounting does not balance: " + to_string(s);
  }
  std::uint64_t delivered_bytes = 0;
  std::uint64_t signed_count = 0;
  std::uint64_t v1_count = 0;
  std::uint64_t unchecked = 0;
  for (const Frame& f : frames_whole) {
    if (auto p = check_frame(f, cfg)) {
      return p;
    }
    delivered_bytes += f.size;
    signed_count += f.is_signed() ? 1U : 0U;
    v1_count += f.is_v1() ? 1U : 0U;
    unchecked += f.crc_checked ? 0U : 1U;
  }
  if (s.frames != frames_whole.size() || s.bytes_delivered != delivered_bytes ||
      s.frames_signed != signed_count || s.frames_v1 != v1_count) {
    return "frame counters do not match the delivered frames: " + to_string(s);
  }
  if ((cfg & config_bit::deliver_unknown) != 0 && s.unknown_id != unchecked) {
    return "unknown_id does not count the unchecked frames delivered";
  }
  return std::nullopt;
}

}  // namespace vdt::mavlink::fuzz
