#pragma once

// Per-id facts the framing layer needs (CRC_EXTRA and lengths), looked up by message id. A table is a sorted
// view over constant storage, so a router or a custom dialect can supply its own without any global state.

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string_view>

#include "vdt/mavlink/definition.hpp"

namespace vdt::mavlink {

struct MessageInfo {
  std::uint32_t id = 0;
  std::string_view name;
  std::uint8_t crc_extra = 0;
  std::uint8_t base_length = 0;  // MAVLink 1 length, without extensions
  std::uint8_t max_length = 0;   // with extensions
};

template <Message M>
constexpr MessageInfo info_of() noexcept {
  return {M::kId, M::kName, kLayout<M>.crc_extra, kLayout<M>.base_length, kLayout<M>.max_length};
}

// The table of a message set, sorted by id; duplicate ids are a compile-time error when used in constexpr.
template <Message... M>
constexpr std::array<MessageInfo, sizeof...(M)> make_message_infos() {
  std::array<MessageInfo, sizeof...(M)> out{info_of<M>()...};
  std::sort(out.begin(), out.end(), [](const MessageInfo& a, const MessageInfo& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < out.size(); ++i) {
    if (out[i - 1].id == out[i].id) {
      throw std::logic_error("MAVLink message table: duplicate message id");
    }
  }
  return out;
}

class MessageTable {
 public:
  constexpr explicit MessageTable(std::span<const MessageInfo> sorted_by_id) noexcept
      : entries_(sorted_by_id) {}

  // nullptr when the id is not in the table (the frame's CRC cannot be checked).
  [[nodiscard]] constexpr const MessageInfo* find(std::uint32_t id) const noexcept {
    const auto it = std::lower_bound(entries_.begin(), entries_.end(), id,
                                     [](const MessageInfo& e, std::uint32_t v) { return e.id < v; });
    return (it != entries_.end() && it->id == id) ? &*it : nullptr;
  }
  [[nodiscard]] constexpr std::span<const MessageInfo> entries() const noexcept { return entries_; }

 private:
  std::span<const MessageInfo> entries_;
};

}  // namespace vdt::mavlink
