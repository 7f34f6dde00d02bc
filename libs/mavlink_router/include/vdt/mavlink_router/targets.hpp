#pragma once

// Where a frame is addressed to. The offsets of target_system / target_component are taken from the message
// definitions of vdt::mavlink (kLayout), never written by hand, so a message added there is routed by its
// target without touching the router.

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/messages.hpp"

namespace vdt::mavlink_router {

inline constexpr std::int16_t kNoField = -1;

struct TargetFields {
  std::uint32_t msgid = 0;
  std::int16_t system_offset = kNoField;     // payload offset of target_system
  std::int16_t component_offset = kNoField;  // of target_component; SET_MODE has none
};

namespace detail {

template <mavlink::Message M>
constexpr TargetFields target_fields_of() {
  constexpr auto& layout = mavlink::kLayout<M>;
  TargetFields t{M::kId, kNoField, kNoField};
  for (std::size_t i = 0; i < layout.fields.size(); ++i) {
    if (layout.fields[i].name == std::string_view("target_system")) {
      t.system_offset = layout.offset[i];
    } else if (layout.fields[i].name == std::string_view("target_component")) {
      t.component_offset = layout.offset[i];
    }
  }
  return t;
}

template <mavlink::Message... M>
constexpr std::size_t count_targeted(mavlink::MessageList<M...> /*list*/) {
  return ((target_fields_of<M>().system_offset != kNoField ? 1U : 0U) + ... + 0U);
}

template <std::size_t N, mavlink::Message... M>
constexpr std::array<TargetFields, N> make_target_table(mavlink::MessageList<M...> /*list*/) {
  std::array<TargetFields, N> out{};
  std::size_t k = 0;
  ((target_fields_of<M>().system_offset != kNoField ? void(out[k++] = target_fields_of<M>()) : void()), ...);
  std::sort(out.begin(), out.end(),
            [](const TargetFields& a, const TargetFields& b) { return a.msgid < b.msgid; });
  return out;
}

}  // namespace detail

// Every message of vdt::mavlink's common set that carries a target_system field, sorted by id.
inline constexpr auto kTargetedMessages =
    detail::make_target_table<detail::count_targeted(mavlink::CommonMessages{})>(mavlink::CommonMessages{});

[[nodiscard]] constexpr const TargetFields* find_target_fields(std::uint32_t msgid) noexcept {
  const auto* it = std::lower_bound(kTargetedMessages.begin(), kTargetedMessages.end(), msgid,
                                    [](const TargetFields& e, std::uint32_t v) { return e.msgid < v; });
  return (it != kTargetedMessages.end() && it->msgid == msgid) ? it : nullptr;
}

struct Target {
  std::uint8_t system = 0;     // 0: every system
  std::uint8_t component = 0;  // 0: every component of the system
  bool operator==(const Target&) const = default;
};

// The frame's target, or nullopt for a message without target fields (and for an unchecked frame of an
// unknown id, whose layout is not known). A field cut off by truncation, or an extension missing from a
// MAVLink 1 frame, reads as 0 - the same zero-fill a receiver applies - i.e. broadcast.
[[nodiscard]] inline std::optional<Target> frame_target(const mavlink::Frame& frame) noexcept {
  if (!frame.crc_checked) {
    return std::nullopt;
  }
  const TargetFields* t = find_target_fields(frame.msgid());
  if (t == nullptr) {
    return std::nullopt;
  }
  const auto payload = frame.payload();
  const auto at = [&](std::int16_t offset) -> std::uint8_t {
    return (offset >= 0 && static_cast<std::size_t>(offset) < payload.size())
               ? payload[static_cast<std::size_t>(offset)]
               : std::uint8_t{0};
  };
  return Target{at(t->system_offset), at(t->component_offset)};
}

}  // namespace vdt::mavlink_router
