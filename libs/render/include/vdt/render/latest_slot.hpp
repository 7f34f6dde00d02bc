// One slot holding the newest item for one consumer: a producer never waits for a slow consumer, whose stale
// items are replaced (and counted) instead of queued. Each client of a frame stream has its own.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>

namespace vdt::render {

template <class T>
class LatestSlot {
 public:
  // Replaces what the consumer has not taken yet.
  void put(std::shared_ptr<const T> item) {
    std::lock_guard lock(mutex_);
    if (item_) ++dropped_;
    item_ = std::move(item);
    ++offered_;
  }
  // The newest item, or null when nothing new came since the last take.
  std::shared_ptr<const T> take() {
    std::lock_guard lock(mutex_);
    return std::move(item_);
  }
  bool empty() const {
    std::lock_guard lock(mutex_);
    return !item_;
  }
  std::uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }
  std::uint64_t offered() const {
    std::lock_guard lock(mutex_);
    return offered_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const T> item_;
  std::uint64_t dropped_ = 0;
  std::uint64_t offered_ = 0;
};

}  // namespace vdt::render
