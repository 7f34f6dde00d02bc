// Compile-time reflection over the generated message types: every struct of idl/ has a
// reflect::StructInfo<T> with its type name, key field, IDL schema and a field visitor, and every enum an
// reflect::EnumInfo<T> with its enumerator names. Generic code (JSON, CSV, MCAP schemas) builds on this.
#pragma once

#include <fastrtps/utils/fixed_size_string.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <type_traits>
#include <vector>

#include "aerodb_reflect.hpp"
#include "common_reflect.hpp"
#include "control_setpoint_reflect.hpp"
#include "engagement_command_reflect.hpp"
#include "event_reflect.hpp"
#include "link_status_reflect.hpp"
#include "operator_command_reflect.hpp"
#include "service_health_reflect.hpp"
#include "training_progress_reflect.hpp"
#include "vehicle_state_reflect.hpp"

namespace vdt::msg::reflect {

template <class T>
concept Struct = requires { StructInfo<T>::type_name; };

template <class T>
concept Enum = std::is_enum_v<T> && requires { EnumInfo<T>::names; };

template <class T>
struct IsFixedString : std::false_type {};
template <size_t N>
struct IsFixedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {
  static constexpr size_t capacity = N;
};
template <class T>
concept FixedString = IsFixedString<T>::value;

template <class T>
struct IsStdArray : std::false_type {};
template <class E, size_t N>
struct IsStdArray<std::array<E, N>> : std::true_type {};

template <class T>
struct IsVector : std::false_type {};
template <class E, class A>
struct IsVector<std::vector<E, A>> : std::true_type {};

template <Enum E>
constexpr std::string_view enum_name(E value) {
  const auto& names = EnumInfo<E>::names;
  auto i = static_cast<size_t>(value);
  return i < names.size() ? names[i] : std::string_view{};
}

template <Enum E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  const auto& names = EnumInfo<E>::names;
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

template <Struct T>
constexpr std::string_view type_name() {
  return StructInfo<T>::type_name;
}

}  // namespace vdt::msg::reflect
