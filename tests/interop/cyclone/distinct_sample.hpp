// A sample of any message type whose every field holds a value of its own, far from the default: integers
// near the ends of their range, doubles with a full binary fraction, enums off their first enumerator,
// strings full to their bound with quotes and backslashes, several sequence elements. Two seeds give two
// different samples (and different keys). A decoder that drops, swaps, truncates or narrows a field shows up
// as a difference.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "vdt/msg/reflect.hpp"

namespace vdt::interop {
namespace detail {

class DistinctFiller {
 public:
  explicit DistinctFiller(int seed) : seed_(seed) {}

  template <class T>
  void fill(std::string_view name, T& v) {
    namespace r = msg::reflect;
    ++leaf_;
    const int mix = seed_ * 31 + leaf_;
    if constexpr (r::Struct<T>) {
      r::StructInfo<T>::visit(v, [this](std::string_view n, auto& field) { fill(n, field); });
    } else if constexpr (r::Enum<T>) {
      constexpr int count = static_cast<int>(r::EnumInfo<T>::names.size());
      v = static_cast<T>(count > 1 ? 1 + mix % (count - 1) : 0);
    } else if constexpr (r::IsFixedString<T>::value) {
      v = text(name, r::IsFixedString<T>::capacity);
    } else if constexpr (r::IsStdArray<T>::value) {
      for (auto& e : v) fill(name, e);
    } else if constexpr (r::IsVector<T>::value) {
      v.resize(static_cast<size_t>(3 + seed_ % 3));
      for (auto& e : v) fill(name, e);
    } else if constexpr (std::is_same_v<T, bool>) {
      v = mix % 2 == 0;
    } else if constexpr (std::is_floating_point_v<T>) {
      v = (leaf_ % 2 ? -1.0 : 1.0) * (seed_ * 1000.0 + leaf_ + 1.0 / 7.0);
    } else if constexpr (std::is_unsigned_v<T>) {
      v = static_cast<T>(std::numeric_limits<T>::max() - static_cast<T>(mix % 100));
    } else if constexpr (std::is_signed_v<T>) {
      v = static_cast<T>(std::numeric_limits<T>::min() + static_cast<T>(mix % 100));
    } else {
      static_assert(sizeof(T) == 0, "distinct_sample: unsupported field type");
    }
  }

 private:
  std::string text(std::string_view field, size_t capacity) const {
    std::string s = std::string(field) + "#" + std::to_string(seed_) + " \"q\\ ";
    for (size_t i = 0; s.size() < capacity; ++i)
      s.push_back(static_cast<char>('a' + (i + static_cast<size_t>(leaf_)) % 26));
    s.resize(capacity);
    return s;
  }

  int seed_;
  int leaf_ = 0;
};

}  // namespace detail

template <class T>
T distinct_sample(int seed) {
  T sample;
  detail::DistinctFiller filler(seed);
  msg::reflect::StructInfo<T>::visit(sample,
                                     [&filler](std::string_view n, auto& field) { filler.fill(n, field); });
  return sample;
}

}  // namespace vdt::interop
