#include "vdt/app/stop_signal.hpp"

#include <pthread.h>
#include <signal.h>

#include <system_error>

namespace vdt::app {
namespace {
sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);  // used internally to wake the waiter at destruction; ignored otherwise
  return set;
}
}  // namespace

StopSignal::StopSignal() {
  sigset_t set = stop_signals();
  if (int rc = pthread_sigmask(SIG_BLOCK, &set, nullptr); rc != 0)
    throw std::system_error(rc, std::generic_category(), "pthread_sigmask");
  waiter_ = std::jthread([this](std::stop_token) {
    sigset_t wait_set = stop_signals();
    for (;;) {
      int sig = 0;
      if (sigwait(&wait_set, &sig) != 0) continue;
      if (sig == SIGUSR1) {
        if (closing_.load()) return;
        continue;  // someone else's SIGUSR1: ignore it rather than lose Ctrl-C handling
      }
      {
        std::lock_guard lock(mutex_);
        signal_ = sig;
      }
      request_stop();
    }
  });
}

StopSignal::~StopSignal() {
  closing_.store(true);
  pthread_kill(waiter_.native_handle(), SIGUSR1);
  waiter_.join();
}

void StopSignal::request_stop() {
  {
    std::lock_guard lock(mutex_);
    source_.request_stop();
  }
  cv_.notify_all();
}

bool StopSignal::wait_for(std::chrono::nanoseconds d) {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, d, [this] { return source_.stop_requested(); });
}

}  // namespace vdt::app
