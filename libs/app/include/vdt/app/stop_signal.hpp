// Clean shutdown on SIGINT and SIGTERM. The signals are blocked in every thread (so that no DDS or worker
// thread dies of them) and a dedicated thread waits for them and requests a stop; the program's loops poll
// or wait on the stop token and unwind through their destructors, which dispose writers and flush files.
#pragma once

#include <chrono>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stop_token>
#include <thread>

namespace vdt::app {

class StopSignal {
 public:
  // Must be constructed before any other thread is started, so that those threads inherit the signal mask.
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  bool stop_requested() const { return source_.stop_requested(); }
  std::stop_token token() const { return source_.get_token(); }
  // Requests a stop from inside the program (an error, or the end of a scenario).
  void request_stop();
  // Sleeps up to d; returns true if a stop was requested meanwhile.
  bool wait_for(std::chrono::nanoseconds d);
  int signal_number() const { return signal_; }

 private:
  std::stop_source source_;
  std::mutex mutex_;
  std::condition_variable cv_;
  int signal_ = 0;
  std::atomic<bool> closing_{false};  // SIGUSR1 ends the waiter only when we send it ourselves
  std::jthread waiter_;
};

}  // namespace vdt::app
