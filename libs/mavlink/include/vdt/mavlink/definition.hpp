#pragma once

// Message definitions as data. Each message struct lists its fields in XML declaration order as Member
// descriptors (name, member pointer, extension flag); element type and array length follow from the member's
// C++ type. Everything the wire needs - wire order, offsets, base and full length, CRC_EXTRA - is derived
// here at compile time, the way the MAVLink generator derives it from the XML, so there is no hand-written
// offset or magic number that could drift from the definition.

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "vdt/mavlink/crc.hpp"

namespace vdt::mavlink {

enum class FieldType : std::uint8_t { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64, ch };

constexpr std::size_t type_size(FieldType t) noexcept {
  switch (t) {
    case FieldType::u8:
    case FieldType::i8:
    case FieldType::ch:
      return 1;
    case FieldType::u16:
    case FieldType::i16:
      return 2;
    case FieldType::u32:
    case FieldType::i32:
    case FieldType::f32:
      return 4;
    case FieldType::u64:
    case FieldType::i64:
    case FieldType::f64:
      return 8;
  }
  return 0;
}

// The spelling the MAVLink XML uses; it enters CRC_EXTRA.
constexpr std::string_view type_name(FieldType t) noexcept {
  switch (t) {
    case FieldType::u8:
      return "uint8_t";
    case FieldType::i8:
      return "int8_t";
    case FieldType::u16:
      return "uint16_t";
    case FieldType::i16:
      return "int16_t";
    case FieldType::u32:
      return "uint32_t";
    case FieldType::i32:
      return "int32_t";
    case FieldType::u64:
      return "uint64_t";
    case FieldType::i64:
      return "int64_t";
    case FieldType::f32:
      return "float";
    case FieldType::f64:
      return "double";
    case FieldType::ch:
      return "char";
  }
  return {};
}

struct FieldDef {
  std::string_view name;
  FieldType type = FieldType::u8;
  std::uint8_t array_length = 0;  // 0: a scalar
  bool extension = false;

  [[nodiscard]] constexpr std::size_t element_size() const noexcept { return type_size(type); }
  [[nodiscard]] constexpr std::size_t size() const noexcept {
    return element_size() * (array_length == 0 ? 1U : array_length);
  }
};

namespace detail {

template <class T>
struct ArrayTraits {
  using element = T;
  static constexpr std::size_t length = 0;
};
template <class E, std::size_t K>
struct ArrayTraits<std::array<E, K>> {
  using element = E;
  static constexpr std::size_t length = K;
};

template <class>
inline constexpr bool kAlwaysFalse = false;

template <class T>
constexpr FieldType scalar_field_type() {
  if constexpr (std::is_enum_v<T>) {
    return scalar_field_type<std::underlying_type_t<T>>();
  } else if constexpr (std::is_same_v<T, char>) {
    return FieldType::ch;
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    return FieldType::u8;
  } else if constexpr (std::is_same_v<T, std::int8_t>) {
    return FieldType::i8;
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    return FieldType::u16;
  } else if constexpr (std::is_same_v<T, std::int16_t>) {
    return FieldType::i16;
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return FieldType::u32;
  } else if constexpr (std::is_same_v<T, std::int32_t>) {
    return FieldType::i32;
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return FieldType::u64;
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    return FieldType::i64;
  } else if constexpr (std::is_same_v<T, float>) {
    return FieldType::f32;
  } else if constexpr (std::is_same_v<T, double>) {
    return FieldType::f64;
  } else {
    static_assert(kAlwaysFalse<T>, "not a MAVLink field type");
    return FieldType::u8;
  }
}

}  // namespace detail

// One field of a message struct S: its MAVLink name and where it lives in S.
template <class S, class T>
struct Member {
  using struct_type = S;
  using value_type = T;
  std::string_view name;
  T S::*ptr;
  bool extension;
};

template <class S, class T>
constexpr Member<S, T> field(std::string_view name, T S::*ptr) noexcept {
  return {name, ptr, false};
}
template <class S, class T>
constexpr Member<S, T> extension_field(std::string_view name, T S::*ptr) noexcept {
  return {name, ptr, true};
}

template <class S, class T>
constexpr FieldDef describe(const Member<S, T>& m) noexcept {
  using Traits = detail::ArrayTraits<T>;
  return FieldDef{m.name, detail::scalar_field_type<typename Traits::element>(),
                  static_cast<std::uint8_t>(Traits::length), m.extension};
}

template <std::size_t N>
struct Layout {
  std::array<FieldDef, N> fields{};          // declaration order
  std::array<std::uint8_t, N> offset{};      // payload offset, indexed like `fields`
  std::array<std::uint8_t, N> wire_order{};  // declaration indices in the order they go on the wire
  std::uint8_t base_length = 0;              // without extensions: MAVLink 1 length
  std::uint8_t max_length = 0;               // with extensions
  std::uint8_t crc_extra = 0;
};

// The generator's rules: base fields stable-sorted by element size, largest first; extensions after them in
// declaration order; CRC_EXTRA over "NAME " and, per base field in wire order, "type name " plus the array
// length byte for arrays, folded to 8 bits.
template <std::size_t N>
constexpr Layout<N> derive_layout(std::string_view message_name, const std::array<FieldDef, N>& fields) {
  Layout<N> out{};
  out.fields = fields;
  std::size_t count = 0;
  bool seen_extension = false;
  for (std::size_t i = 0; i < N; ++i) {
    if (fields[i].extension) {
      seen_extension = true;
      continue;
    }
    if (seen_extension) {
      throw std::logic_error("MAVLink definition: a base field follows an extension field");
    }
    std::size_t pos = count++;
    while (pos > 0 && fields[out.wire_order[pos - 1]].element_size() < fields[i].element_size()) {
      out.wire_order[pos] = out.wire_order[pos - 1];
      --pos;
    }
    out.wire_order[pos] = static_cast<std::uint8_t>(i);
  }
  const std::size_t base_count = count;
  for (std::size_t i = 0; i < N; ++i) {
    if (fields[i].extension) {
      out.wire_order[count++] = static_cast<std::uint8_t>(i);
    }
  }
  std::size_t offset = 0;
  std::uint16_t crc = crc_x25(" ", crc_x25(message_name));
  for (std::size_t k = 0; k < N; ++k) {
    const FieldDef& f = fields[out.wire_order[k]];
    out.offset[out.wire_order[k]] = static_cast<std::uint8_t>(offset);
    offset += f.size();
    if (offset > 255) {
      throw std::logic_error("MAVLink definition: payload longer than 255 bytes");
    }
    if (k < base_count) {
      crc = crc_x25(" ", crc_x25(type_name(f.type), crc));
      crc = crc_x25(" ", crc_x25(f.name, crc));
      if (f.array_length != 0) {
        crc = crc_accumulate(f.array_length, crc);
      }
      out.base_length = static_cast<std::uint8_t>(offset);
    }
  }
  out.max_length = static_cast<std::uint8_t>(offset);
  out.crc_extra = static_cast<std::uint8_t>((crc & 0xFFU) ^ (crc >> 8U));
  return out;
}

// A message struct: kId, kName and a static fields() returning a tuple of Member descriptors.
template <class M>
concept Message = requires {
  { M::kId } -> std::convertible_to<std::uint32_t>;
  { M::kName } -> std::convertible_to<std::string_view>;
  M::fields();
};

template <Message M>
constexpr auto field_defs() {
  return std::apply([](const auto&... m) { return std::array<FieldDef, sizeof...(m)>{describe(m)...}; },
                    M::fields());
}

template <Message M>
inline constexpr auto kLayout = derive_layout(M::kName, field_defs<M>());

}  // namespace vdt::mavlink
