#pragma once

// Helpers shared by the vdt::mavlink tests and the fuzz corpus run: seeded random messages, frame collection.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <span>
#include <tuple>
#include <type_traits>
#include <vector>

#include "vdt/mavlink/mavlink.hpp"

namespace vdt::mavlink::test {

// Random wire values: about one in five is zero so that trailing-zero truncation is exercised on extension
// fields; floats are finite so that == compares (NaN != NaN); char arrays hold printable text of random
// length, NUL-padded, sometimes using all the characters (no terminator).
template <class T>
void randomize(T& value, std::mt19937_64& rng) {
  if constexpr (detail::ArrayTraits<T>::length > 0) {
    using E = typename detail::ArrayTraits<T>::element;
    if constexpr (std::is_same_v<E, char>) {
      value.fill('\0');
      const std::size_t n = std::uniform_int_distribution<std::size_t>(0, value.size())(rng);
      for (std::size_t i = 0; i < n; ++i) {
        value[i] = static_cast<char>(std::uniform_int_distribution<int>(32, 126)(rng));
      }
    } else {
      for (auto& e : value) {
        randomize(e, rng);
      }
    }
  } else if (std::uniform_int_distribution<int>(0, 4)(rng) == 0) {
    value = T{};
  } else if constexpr (std::is_floating_point_v<T>) {
    value = static_cast<T>(std::uniform_real_distribution<double>(-1.0e4, 1.0e4)(rng));
  } else if constexpr (std::is_enum_v<T>) {
    using U = std::underlying_type_t<T>;
    value = static_cast<T>(static_cast<U>(rng()));
  } else {
    value = static_cast<T>(rng());
  }
}

template <Message M>
M random_message(std::mt19937_64& rng) {
  M msg{};
  std::apply([&](const auto&... member) { (randomize(msg.*(member.ptr), rng), ...); }, M::fields());
  return msg;
}

// A sink that copies every delivered frame.
struct FrameCollector {
  std::vector<Frame>* frames;
  void operator()(const Frame& f) const { frames->push_back(f); }
};

inline std::vector<Frame> parse_all(StreamParser& parser, std::span<const std::uint8_t> bytes) {
  std::vector<Frame> out;
  parser.feed_datagram(bytes, FrameCollector{&out});
  return out;
}

inline void append(std::vector<std::uint8_t>& out, const Frame& f) {
  out.insert(out.end(), f.bytes().begin(), f.bytes().end());
}

// A fixed clock for signing tests: `now` is a unix time in microseconds that the test moves by hand.
struct ManualClock {
  std::shared_ptr<std::uint64_t> now =
      std::make_shared<std::uint64_t>(kSigningEpochUnixUs + 300'000'000'000ULL);
  [[nodiscard]] UnixClock clock() const {
    return [n = now] { return *n; };
  }
  [[nodiscard]] std::uint64_t ticks() const { return signing_timestamp_from_unix_us(*now); }
  void advance_us(std::uint64_t us) const { *now += us; }
};

}  // namespace vdt::mavlink::test
