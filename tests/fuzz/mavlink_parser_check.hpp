#pragma once

// One fuzz input through vdt::mavlink's StreamParser, with the invariants that must hold for any bytes.
// Shared by the libFuzzer target (mavlink_parser_fuzz.cpp) and the deterministic corpus run in CTest.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "vdt/mavlink/mavlink.hpp"

namespace vdt::mavlink::fuzz {

// Input layout: byte 0 selects the receiver configuration (bits below), the rest is the received byte stream.
namespace config_bit {
inline constexpr std::uint8_t deliver_unknown = 1;
inline constexpr std::uint8_t verify_signatures = 2;
inline constexpr std::uint8_t require_signed = 4;
inline constexpr std::uint8_t reject_v1 = 8;
inline constexpr std::uint8_t reject_zero_source = 16;
}  // namespace config_bit

// The receiver's signing key and clock, so that generated signed frames can be valid.
SigningKey fuzz_key();
inline constexpr std::uint64_t kFuzzClockUnixUs = kSigningEpochUnixUs + 250'000'000'000ULL;

// Parses `input` once as a datagram and once fed in pseudo-random chunks, then checks: same frames and
// stats both ways; stats balance; every delivered frame is well formed, CRC-valid when checked, allowed by
// the configuration; decode/encode of known messages reproduces the zero-filled payload. Returns a
// description of the first violated invariant, or nullopt. `totals` (optional) accumulates the stats.
std::optional<std::string> check_parser_input(std::span<const std::uint8_t> input,
                                              ParserStats* totals = nullptr);

}  // namespace vdt::mavlink::fuzz
