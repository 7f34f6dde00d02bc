// Our own reading of a sample as the JSON cyclone_observer prints: IDL field names, nested structs as
// objects, enums as their wire values (vdt::msg::to_json writes enumerator names, which the C side does not
// know).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <type_traits>

#include "vdt/msg/reflect.hpp"

namespace vdt::interop {

template <class T>
nlohmann::json to_wire_json(const T& value) {
  namespace r = msg::reflect;
  if constexpr (r::Struct<T>) {
    nlohmann::json j = nlohmann::json::object();
    r::StructInfo<T>::visit(value, [&j](std::string_view name, const auto& field) {
      j[std::string(name)] = to_wire_json(field);
    });
    return j;
  } else if constexpr (r::Enum<T>) {
    return static_cast<int64_t>(value);
  } else if constexpr (r::IsFixedString<T>::value) {
    return std::string(value.c_str());
  } else if constexpr (r::IsStdArray<T>::value || r::IsVector<T>::value) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : value) j.push_back(to_wire_json(e));
    return j;
  } else {
    return nlohmann::json(value);
  }
}

}  // namespace vdt::interop
