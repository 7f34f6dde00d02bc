#pragma once

#include <stdexcept>
#include <string>

namespace vdt::mavlink {

// Thrown for misuse of the API or bad configuration (wrong key length, id 0 as a source, payload too long).
// Bad frames on the wire are never thrown: the parser counts them in ParserStats, because a hostile or noisy
// link must not be able to turn into exceptions on the hot path.
class MavlinkError : public std::runtime_error {
 public:
  explicit MavlinkError(const std::string& what) : std::runtime_error("vdt::mavlink: " + what) {}
};

}  // namespace vdt::mavlink
