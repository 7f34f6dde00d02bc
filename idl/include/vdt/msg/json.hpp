// JSON for every message type, derived from the IDL through reflect.hpp. Output uses the IDL field names;
// enums are written as their enumerator names. Input is strict: an unknown field, a wrong type, a too-long
// string, a wrong array length or an unknown enumerator is a JsonFieldError naming the field path. Fields
// missing from the input keep the value already in the message, so a partial document is a patch.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "vdt/msg/reflect.hpp"

namespace vdt::msg {

// Keys in IDL declaration order, so that a sample reads like its definition.
using Json = nlohmann::ordered_json;

class JsonFieldError : public std::runtime_error {
 public:
  JsonFieldError(const std::string& path, const std::string& reason)
      : std::runtime_error("field '" + (path.empty() ? std::string("<root>") : path) + "': " + reason),
        path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

template <class T>
Json to_json(const T& value) {
  using reflect::IsFixedString;
  using reflect::IsStdArray;
  using reflect::IsVector;
  if constexpr (reflect::Struct<T>) {
    Json j = Json::object();
    reflect::StructInfo<T>::visit(value, [&j](std::string_view name, const auto& field) {
      j[std::string(name)] = to_json(field);
    });
    return j;
  } else if constexpr (reflect::Enum<T>) {
    return std::string(reflect::enum_name(value));
  } else if constexpr (IsFixedString<T>::value) {
    return std::string(value.c_str());
  } else if constexpr (IsStdArray<T>::value || IsVector<T>::value) {
    Json j = Json::array();
    for (const auto& e : value) j.push_back(to_json(e));
    return j;
  } else if constexpr (std::is_floating_point_v<T>) {
    // JSON has no NaN or infinity; null says "not a number" without breaking a JSON-lines consumer.
    return std::isfinite(value) ? Json(value) : Json(nullptr);
  } else {
    return Json(value);
  }
}

template <class T>
void from_json(const Json& j, T& out, const std::string& path = {}) {
  using reflect::IsFixedString;
  using reflect::IsStdArray;
  using reflect::IsVector;
  if constexpr (reflect::Struct<T>) {
    if (!j.is_object()) throw JsonFieldError(path, "expected an object");
    std::set<std::string> known;
    reflect::StructInfo<T>::visit(out, [&](std::string_view name, auto& field) {
      std::string key(name);
      known.insert(key);
      if (auto it = j.find(key); it != j.end()) from_json(*it, field, path.empty() ? key : path + "." + key);
    });
    for (const auto& [key, unused] : j.items())
      if (!known.count(key)) throw JsonFieldError(path.empty() ? key : path + "." + key, "unknown field");
  } else if constexpr (reflect::Enum<T>) {
    if (!j.is_string()) throw JsonFieldError(path, "expected an enumerator name (string)");
    auto v = reflect::enum_from_name<T>(j.get<std::string>());
    if (!v) throw JsonFieldError(path, "unknown enumerator '" + j.get<std::string>() + "'");
    out = *v;
  } else if constexpr (IsFixedString<T>::value) {
    if (!j.is_string()) throw JsonFieldError(path, "expected a string");
    const auto& s = j.get_ref<const std::string&>();
    if (s.size() > IsFixedString<T>::capacity)
      throw JsonFieldError(path, "string longer than " + std::to_string(IsFixedString<T>::capacity) + " bytes");
    out = s;
  } else if constexpr (IsStdArray<T>::value) {
    if (!j.is_array() || j.size() != out.size())
      throw JsonFieldError(path, "expected an array of " + std::to_string(out.size()) + " elements");
    for (size_t i = 0; i < out.size(); ++i) from_json(j[i], out[i], path + "[" + std::to_string(i) + "]");
  } else if constexpr (IsVector<T>::value) {
    if (!j.is_array()) throw JsonFieldError(path, "expected an array");
    out.resize(j.size());
    for (size_t i = 0; i < out.size(); ++i) from_json(j[i], out[i], path + "[" + std::to_string(i) + "]");
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) throw JsonFieldError(path, "expected true or false");
    out = j.get<bool>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) throw JsonFieldError(path, "expected a number");
    out = j.get<T>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!j.is_number_integer()) throw JsonFieldError(path, "expected an integer");
    if (j.is_number_unsigned()) {
      auto v = j.get<uint64_t>();
      if (v > static_cast<uint64_t>(std::numeric_limits<T>::max())) throw JsonFieldError(path, "integer out of range");
      out = static_cast<T>(v);
    } else {
      auto v = j.get<int64_t>();
      if (v < static_cast<int64_t>(std::numeric_limits<T>::min()) ||
          (v > 0 && static_cast<uint64_t>(v) > static_cast<uint64_t>(std::numeric_limits<T>::max())))
        throw JsonFieldError(path, "integer out of range");
      out = static_cast<T>(v);
    }
  } else {
    static_assert(sizeof(T) == 0, "from_json: unsupported field type");
  }
}

}  // namespace vdt::msg
