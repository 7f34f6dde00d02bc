#include "vdt/app/pacer.hpp"

#include <time.h>

#include <cerrno>
#include <stdexcept>

namespace vdt::app {
namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

}  // namespace

Pacer::Pacer(Clock::time_point origin, PacerConfig config) : origin_(origin), config_(config) {
  if (config_.period <= std::chrono::nanoseconds::zero()) throw std::invalid_argument("pacer: period must be > 0");
  if (config_.late_after <= std::chrono::nanoseconds::zero())
    throw std::invalid_argument("pacer: late_after must be > 0");
  if (config_.skip_unit < 1) throw std::invalid_argument("pacer: skip_unit must be >= 1");
}

std::int64_t Pacer::advance(Clock::time_point now) {
  ++counts_.ticks;
  if (now - deadline() > config_.late_after) ++counts_.overruns;
  ++tick_;
  if (config_.policy == OverrunPolicy::catch_up) return 0;
  const auto behind = now - deadline();
  if (behind <= config_.late_after) return 0;
  // Whole units, enough that the next tick is due after `now`.
  const std::int64_t unit_ns = config_.skip_unit * config_.period.count();
  const std::int64_t units =
      std::chrono::duration_cast<std::chrono::nanoseconds>(behind).count() / unit_ns + 1;
  const std::int64_t skipped = units * config_.skip_unit;
  tick_ += skipped;
  counts_.skipped += static_cast<std::uint64_t>(skipped);
  return skipped;
}

void Pacer::sleep() const { sleep_until(deadline()); }

void sleep_until(Pacer::Clock::time_point deadline) {
  // steady_clock is CLOCK_MONOTONIC (libstdc++ on Linux).
  const std::int64_t deadline_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.time_since_epoch()).count();
  const timespec ts = to_timespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  // An absolute sleep can return early: libfaketime shifts TIMER_ABSTIME deadlines by its offset even with
  // FAKETIME_DONT_FAKE_MONOTONIC, and a twin host under a clock 10 s ahead then stepped at 56 times real time.
  // The rest is slept relative to the monotonic clock, which it does not fake.
  for (std::int64_t left = deadline_ns - monotonic_ns(); left > 0; left = deadline_ns - monotonic_ns()) {
    const timespec rel = to_timespec(left);
    nanosleep(&rel, nullptr);
  }
}

}  // namespace vdt::app
