#pragma once

// What other threads hand to a service's own thread: bus listeners (Fast DDS calls them on its threads) post,
// the thread that owns the state takes everything posted so far, oldest first, and may wait for the next post.
// The one intake shape: a listener never touches the service's state, and no service writes its own mutex,
// container and condition variable for it.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <stop_token>
#include <utility>
#include <vector>

namespace vdt::app {

template <class T>
class Inbox {
 public:
  // From any thread.
  void post(T item) {
    {
      std::lock_guard lock(mutex_);
      items_.push_back(std::move(item));
    }
    changed_.notify_all();
  }

  // Everything posted so far, oldest first (empty if nothing); on the owner's thread.
  [[nodiscard]] std::vector<T> take_all() {
    std::vector<T> out;
    std::lock_guard lock(mutex_);
    out.swap(items_);
    return out;
  }

  // Waits until something is posted, `stop` is requested or `timeout` passes; true if something waits.
  bool wait_for(std::chrono::nanoseconds timeout, std::stop_token stop) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, stop, timeout, [this] { return !items_.empty(); });
  }

  [[nodiscard]] std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  std::vector<T> items_;
};

}  // namespace vdt::app
