#pragma once
// A pure transport delay: values go in with their time and come out once `delay` has passed, in order.
// Actuator delay (commands) and telemetry latency (frames) of the "real" aircraft.
#include <deque>
#include <optional>
#include <utility>

namespace vdt::px4sim {

template <class T>
class DelayLine {
 public:
  explicit DelayLine(double delay_s) : delay_s_(delay_s) {}

  void push(double now_s, T value) { queue_.emplace_back(now_s + delay_s_, std::move(value)); }

  // The oldest value whose release time has come, if any.
  std::optional<T> pop_due(double now_s) {
    if (queue_.empty() || queue_.front().first > now_s) return std::nullopt;
    T v = std::move(queue_.front().second);
    queue_.pop_front();
    return v;
  }

  // The newest value released by now_s (older released ones are dropped): a held actuator command.
  std::optional<T> latest_due(double now_s) {
    std::optional<T> out;
    while (auto v = pop_due(now_s)) out = std::move(v);
    return out;
  }

  [[nodiscard]] double delay_s() const { return delay_s_; }
  [[nodiscard]] std::size_t size() const { return queue_.size(); }

 private:
  double delay_s_;
  std::deque<std::pair<double, T>> queue_;
};

}  // namespace vdt::px4sim
