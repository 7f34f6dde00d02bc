#pragma once

// The pace of a periodic loop: tick k is due at origin + k * period on the monotonic clock, so a late wake never
// pushes the later ticks back. What a loop does once it is late is its stated policy, and what it cost is
// counted, the same way in every service (flight-dynamics' twin workers, the gateway's setpoint stream,
// vehicle-sim's physics):
//
//   catch_up  the late ticks run back to back until the loop is on time again; nothing is dropped, and a
//             model stepped per tick keeps its time (vehicle-sim's physics)
//   skip      ticks due more than `late_after` ago are dropped, in whole multiples of `skip_unit`, so the next
//             tick is due in the future and still on the grid (a setpoint or a state that would leave late is
//             never sent at all: the gateway's stream, the twins' state grid)
//
// An overrun is a tick that finished more than `late_after` after its deadline. The pacer never reads the clock
// itself except in sleep(): the loop passes `now`, so the rules are tested with instants made up by the test.

#include <chrono>
#include <cstdint>

namespace vdt::app {

enum class OverrunPolicy : std::uint8_t { catch_up, skip };

struct PacerConfig {
  std::chrono::nanoseconds period{};
  OverrunPolicy policy = OverrunPolicy::catch_up;
  std::chrono::nanoseconds late_after{};  // > 0; see above
  std::int64_t skip_unit = 1;             // skip: drop whole multiples of this many ticks
};

struct PacerCounts {
  std::uint64_t ticks = 0;     // ticks run (advanced past)
  std::uint64_t overruns = 0;  // ticks that finished more than late_after after their deadline
  std::uint64_t skipped = 0;   // ticks dropped by the skip policy
};

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;

  // Tick 0 is due at `origin`. Throws std::invalid_argument for a period or late_after that is not > 0, or a
  // skip_unit < 1.
  Pacer(Clock::time_point origin, PacerConfig config);

  [[nodiscard]] std::int64_t tick() const noexcept { return tick_; }  // the tick now due
  [[nodiscard]] Clock::time_point deadline() const noexcept { return deadline_of(tick_); }
  [[nodiscard]] Clock::time_point deadline_of(std::int64_t tick) const noexcept { return origin_ + tick * config_.period; }

  // The tick now due has run and finished at `now`: counts it, moves to the next one and applies the policy.
  // Returns the ticks skipped (0 under catch_up).
  std::int64_t advance(Clock::time_point now);

  // Sleeps until the deadline of the tick now due; returns at once if it has passed.
  void sleep() const;

  [[nodiscard]] const PacerCounts& counts() const noexcept { return counts_; }
  [[nodiscard]] const PacerConfig& config() const noexcept { return config_; }

 private:
  Clock::time_point origin_;
  PacerConfig config_;
  std::int64_t tick_ = 0;
  PacerCounts counts_;
};

// Sleeps until `deadline` on the monotonic clock (absolute: a late wake does not add up), and never returns
// before it, also under libfaketime, which shifts absolute sleeps by its offset.
void sleep_until(Pacer::Clock::time_point deadline);

}  // namespace vdt::app
