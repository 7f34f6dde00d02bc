// Flattening of any message type into named scalar columns, derived from the IDL through reflect.hpp, for
// tables (CSV, SQLite) and plots. Names are dotted paths (position_ned_m.x), fixed arrays are indexed
// (actuators.rotor_throttle[0]), enums are their enumerator names, booleans 0/1 integers, strings text.
// Sequences (variable length) are one text column holding the JSON array, so that every row of a table has
// the same columns whatever the sequence lengths.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "vdt/msg/json.hpp"
#include "vdt/msg/reflect.hpp"

namespace vdt::msg::flat {

enum class ColumnType { Integer, Real, Text };

struct Column {
  std::string name;
  ColumnType type;
};

// One cell. uint64 values above INT64_MAX keep their exact value as uint64_t.
using Value = std::variant<int64_t, uint64_t, double, std::string>;

inline std::string_view type_name(ColumnType t) {
  switch (t) {
    case ColumnType::Integer:
      return "INTEGER";
    case ColumnType::Real:
      return "REAL";
    case ColumnType::Text:
      return "TEXT";
  }
  return "TEXT";
}

namespace detail {

inline std::string join(std::string_view prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : std::string(prefix) + "." + std::string(name);
}

// Calls leaf(name, type, cell) for every scalar of v, in IDL declaration order; cell is an int64_t, uint64_t,
// double or std::string (a plain value, not yet a Value, so that no variant temporaries are made per cell).
template <class T, class Leaf>
void walk(const std::string& name, const T& v, Leaf& leaf) {
  using reflect::IsFixedString;
  using reflect::IsStdArray;
  using reflect::IsVector;
  if constexpr (reflect::Struct<T>) {
    reflect::StructInfo<T>::visit(
        v, [&](std::string_view field, const auto& member) { walk(join(name, field), member, leaf); });
  } else if constexpr (reflect::Enum<T>) {
    leaf(name, ColumnType::Text, std::string(reflect::enum_name(v)));
  } else if constexpr (IsFixedString<T>::value) {
    leaf(name, ColumnType::Text, std::string(v.c_str()));
  } else if constexpr (std::is_same_v<T, std::string>) {
    leaf(name, ColumnType::Text, v);
  } else if constexpr (IsStdArray<T>::value) {
    for (size_t i = 0; i < v.size(); ++i) walk(name + "[" + std::to_string(i) + "]", v[i], leaf);
  } else if constexpr (IsVector<T>::value) {
    leaf(name, ColumnType::Text, to_json(v).dump());
  } else if constexpr (std::is_same_v<T, bool>) {
    leaf(name, ColumnType::Integer, int64_t{v ? 1 : 0});
  } else if constexpr (std::is_floating_point_v<T>) {
    leaf(name, ColumnType::Real, static_cast<double>(v));
  } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T> && sizeof(T) == 8) {
    if (v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      leaf(name, ColumnType::Integer, static_cast<uint64_t>(v));
    else
      leaf(name, ColumnType::Integer, static_cast<int64_t>(v));
  } else if constexpr (std::is_integral_v<T>) {
    leaf(name, ColumnType::Integer, static_cast<int64_t>(v));
  } else {
    static_assert(sizeof(T) == 0, "flatten: unsupported field type");
  }
}

}  // namespace detail

// The columns of T. Fixed arrays have their IDL length, so a default-constructed T names them all.
template <reflect::Struct T>
std::vector<Column> columns() {
  std::vector<Column> out;
  T sample{};
  auto leaf = [&out](const std::string& name, ColumnType type, const auto&) { out.push_back({name, type}); };
  detail::walk(std::string(), sample, leaf);
  return out;
}

// The cells of one sample, in the order of columns<T>().
template <reflect::Struct T>
std::vector<Value> values(const T& sample) {
  std::vector<Value> out;
  auto leaf = [&out](const std::string&, ColumnType, auto&& cell) {
    out.emplace_back(std::forward<decltype(cell)>(cell));
  };
  detail::walk(std::string(), sample, leaf);
  return out;
}

// Calls f(name, value) for every scalar of the sample; for code that wants a few fields by name.
template <reflect::Struct T, class F>
void for_each_value(const T& sample, F&& f) {
  auto leaf = [&f](const std::string& name, ColumnType, auto&& cell) {
    f(name, Value(std::forward<decltype(cell)>(cell)));
  };
  detail::walk(std::string(), sample, leaf);
}

}  // namespace vdt::msg::flat
