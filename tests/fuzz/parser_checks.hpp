#pragma once
// Invariant checks for every parser a stranger can feed besides MAVLink: the MCAP reader, `vdt recover`
// (vdt::mcap::recover), the AeroDB reader, the YAML configuration loader (libs/config) and the scenario file.
// Each takes arbitrary bytes and returns a description of a violated invariant, or nullopt. The contract
// checked: bad input is refused with the parser's own typed error (McapError, AeroDbError, ConfigError) that
// names what is wrong; nothing else escapes (no std::bad_alloc from a length field, no std::out_of_range,
// no crash, no hang under the sanitizers); what is accepted is usable (a recovered file verifies and holds the
// messages the report says; an accepted YAML document can be walked). Used by the libFuzzer targets
// (parser_fuzz.cpp) and by the deterministic corpus run in the suite (test_parser_fuzz_corpus.cpp).
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace vdt::fuzz {

using Bytes = std::span<const std::uint8_t>;

std::optional<std::string> check_mcap_reader(Bytes input);
std::optional<std::string> check_mcap_recover(Bytes input);
std::optional<std::string> check_aerodb(Bytes input);
std::optional<std::string> check_yaml_config(Bytes input);
std::optional<std::string> check_scenario_file(Bytes input);

}  // namespace vdt::fuzz
