// Polls a condition until it holds or a timeout passes: how tests wait for something to cross the bus.
#pragma once

#include <chrono>
#include <thread>

namespace vdt::testing {

template <class Pred>
bool eventually(Pred p, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!p()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace vdt::testing
