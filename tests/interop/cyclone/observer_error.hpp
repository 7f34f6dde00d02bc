// What the Cyclone observer throws for bad arguments, bad input documents and refused DDS calls.
#pragma once

#include <stdexcept>

namespace vdt::cyclone {

class ObserverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vdt::cyclone
