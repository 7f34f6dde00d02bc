// Reading recordings back into typed samples: each channel of an MCAP file whose schema is a catalog type of
// this build (same name, same IDL text, cdr encoding) gets a decoder into flat rows (export, reports).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "vdt/mcap/reader.hpp"
#include "vdt/msg/flatten.hpp"

namespace vdt::recorder {

struct DecodedChannel {
  uint16_t id = 0;
  std::string topic;
  std::string type_name;
  std::vector<msg::flat::Column> columns;
  // CDR bytes -> cells in the order of columns; throws CdrError on malformed bytes.
  std::function<std::vector<msg::flat::Value>(std::span<const uint8_t>)> decode;
};

struct ChannelProblem {
  std::string topic;
  std::string reason;
};

// The decodable channels by id; the others are listed in problems with why (unknown type, other encoding, a
// schema that differs from this build's IDL).
std::map<uint16_t, DecodedChannel> decodable_channels(const mcap::Reader& reader,
                                                      std::vector<ChannelProblem>* problems = nullptr);

// The channel's schema checked against the catalog type T; empty if it fits, else the reason.
std::string schema_mismatch(const mcap::Channel& channel, const mcap::Schema* schema,
                            std::string_view type_name, std::string_view idl);

}  // namespace vdt::recorder
