#pragma once

// Payload encode/decode for any Message, driven by its derived Layout. Little endian on the wire regardless
// of the host. Decoding zero-fills what a truncated (MAVLink 2) or short payload left out.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <utility>

#include "vdt/mavlink/definition.hpp"

namespace vdt::mavlink {

inline constexpr std::size_t kMaxPayloadLen = 255;

namespace detail {

template <std::size_t Size>
struct UnsignedOfSize;
template <>
struct UnsignedOfSize<1> {
  using type = std::uint8_t;
};
template <>
struct UnsignedOfSize<2> {
  using type = std::uint16_t;
};
template <>
struct UnsignedOfSize<4> {
  using type = std::uint32_t;
};
template <>
struct UnsignedOfSize<8> {
  using type = std::uint64_t;
};

template <class T>
inline void store_scalar(std::uint8_t* p, T value) noexcept {
  using U = typename UnsignedOfSize<sizeof(T)>::type;
  U bits{};
  if constexpr (std::is_enum_v<T>) {
    bits = static_cast<U>(static_cast<std::underlying_type_t<T>>(value));
  } else {
    bits = std::bit_cast<U>(value);
  }
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(p, &bits, sizeof(U));
  } else {
    for (std::size_t i = 0; i < sizeof(U); ++i) {
      p[i] = static_cast<std::uint8_t>(bits >> (8U * i));
    }
  }
}

template <class T>
inline T load_scalar(const std::uint8_t* p) noexcept {
  using U = typename UnsignedOfSize<sizeof(T)>::type;
  U bits{};
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&bits, p, sizeof(U));
  } else {
    for (std::size_t i = 0; i < sizeof(U); ++i) {
      bits = static_cast<U>(bits | (U{p[i]} << (8U * i)));
    }
  }
  if constexpr (std::is_enum_v<T>) {
    return static_cast<T>(static_cast<std::underlying_type_t<T>>(bits));
  } else {
    return std::bit_cast<T>(bits);
  }
}

template <class T>
inline void store_value(std::uint8_t* p, const T& value) noexcept {
  if constexpr (ArrayTraits<T>::length > 0) {
    using E = typename ArrayTraits<T>::element;
    for (std::size_t i = 0; i < value.size(); ++i) {
      store_scalar<E>(p + i * sizeof(E), value[i]);
    }
  } else {
    store_scalar<T>(p, value);
  }
}

template <class T>
inline void load_value(const std::uint8_t* p, T& value) noexcept {
  if constexpr (ArrayTraits<T>::length > 0) {
    using E = typename ArrayTraits<T>::element;
    for (std::size_t i = 0; i < value.size(); ++i) {
      value[i] = load_scalar<E>(p + i * sizeof(E));
    }
  } else {
    value = load_scalar<T>(p);
  }
}

}  // namespace detail

// Writes the full (untruncated) payload of `msg` and returns its length, kLayout<M>.max_length.
template <Message M>
std::size_t encode_payload(const M& msg, std::span<std::uint8_t, kMaxPayloadLen> out) noexcept {
  constexpr auto& layout = kLayout<M>;
  constexpr auto members = M::fields();
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (detail::store_value(out.data() + layout.offset[I], msg.*(std::get<I>(members).ptr)), ...);
  }
  (std::make_index_sequence<std::tuple_size_v<decltype(members)>>{});
  return layout.max_length;
}

// Reads a payload as received: bytes beyond payload.size() read as zero, bytes beyond the full length are
// ignored (a newer peer's extensions).
template <Message M>
M decode_payload(std::span<const std::uint8_t> payload) noexcept {
  constexpr auto& layout = kLayout<M>;
  constexpr auto members = M::fields();
  std::array<std::uint8_t, layout.max_length> full{};
  std::memcpy(full.data(), payload.data(), std::min<std::size_t>(payload.size(), full.size()));
  M msg{};
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (detail::load_value(full.data() + layout.offset[I], msg.*(std::get<I>(members).ptr)), ...);
  }
  (std::make_index_sequence<std::tuple_size_v<decltype(members)>>{});
  return msg;
}

}  // namespace vdt::mavlink
