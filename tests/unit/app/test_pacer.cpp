// The pacer's rules on instants made up by the test (no sleeping except in the one test of sleep_until): the
// grid, the two overrun policies and their counts.

#include <gtest/gtest.h>

#include <stdexcept>

#include "vdt/app/pacer.hpp"

namespace vdt::app {
namespace {

using namespace std::chrono_literals;
using Clock = Pacer::Clock;

const Clock::time_point t0 = Clock::time_point(100s);

PacerConfig config(OverrunPolicy policy, std::chrono::nanoseconds late_after, std::int64_t skip_unit = 1) {
  PacerConfig c;
  c.period = 10ms;
  c.policy = policy;
  c.late_after = late_after;
  c.skip_unit = skip_unit;
  return c;
}

TEST(Pacer, DeadlinesStayOnTheGridWhateverTheTicksCost) {
  Pacer p(t0, config(OverrunPolicy::catch_up, 50ms));
  EXPECT_EQ(p.deadline(), t0);
  EXPECT_EQ(p.advance(t0 + 3ms), 0);  // a tick that took 3 ms does not move the next deadline
  EXPECT_EQ(p.deadline(), t0 + 10ms);
  EXPECT_EQ(p.advance(t0 + 19ms), 0);
  EXPECT_EQ(p.deadline(), t0 + 20ms);
  EXPECT_EQ(p.tick(), 2);
  EXPECT_EQ(p.counts().ticks, 2U);
  EXPECT_EQ(p.counts().overruns, 0U);
}

TEST(Pacer, CatchUpRunsEveryLateTickAndCountsThoseBeyondLateAfter) {
  Pacer p(t0, config(OverrunPolicy::catch_up, 50ms));
  // The machine stalls for 200 ms during tick 0: every tick after it is still run, back to back.
  std::int64_t now_ms = 200;
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(p.advance(t0 + std::chrono::milliseconds(now_ms)), 0);
    now_ms += 1;  // each late tick costs 1 ms
  }
  EXPECT_EQ(p.tick(), 30);  // nothing dropped
  EXPECT_EQ(p.counts().skipped, 0U);
  // Tick k finished at 200 + k ms against a deadline of 10 k ms: more than 50 ms late while k < 150/9 = 16.7.
  EXPECT_EQ(p.counts().overruns, 17U);
  EXPECT_EQ(p.deadline(), t0 + 300ms);
}

TEST(Pacer, SkipDropsWhatIsDueTooLongAgoAndResumesInTheFutureOnTheGrid) {
  Pacer p(t0, config(OverrunPolicy::skip, 10ms));
  EXPECT_EQ(p.advance(t0 + 15ms), 0);  // the next tick (10 ms) is due 5 ms ago: run it now, late
  EXPECT_EQ(p.tick(), 1);
  EXPECT_EQ(p.advance(t0 + 95ms), 8);  // next due at 20 ms, 75 ms ago: 20..90 dropped, resume at 100
  EXPECT_EQ(p.deadline(), t0 + 100ms);
  EXPECT_GT(p.deadline(), t0 + 95ms);
  EXPECT_EQ(p.counts().skipped, 8U);
  EXPECT_EQ(p.counts().overruns, 2U);  // tick 0 finished 15 ms after its deadline, tick 1 (due at 10 ms) 85 ms
  EXPECT_EQ(p.counts().ticks, 2U);
}

TEST(Pacer, SkipDropsWholeUnitsSoTheLoopStaysOnItsCoarserGrid) {
  // Ten control steps per state period: a stall drops whole state periods.
  Pacer p(t0, config(OverrunPolicy::skip, 50ms, 10));
  const std::int64_t skipped = p.advance(t0 + 333ms);
  EXPECT_EQ(skipped % 10, 0);
  EXPECT_EQ(p.tick() % 10, 1);  // tick 1 plus whole units
  EXPECT_GT(p.deadline(), t0 + 333ms);
  EXPECT_EQ(p.deadline(), t0 + 410ms);  // next after 1 is 10 ms, 323 ms behind: 4 units of 100 ms
}

TEST(Pacer, RefusesAPeriodOrToleranceThatIsNotPositive) {
  EXPECT_THROW(Pacer(t0, config(OverrunPolicy::skip, 0ms)), std::invalid_argument);
  PacerConfig c = config(OverrunPolicy::skip, 10ms);
  c.period = 0ns;
  EXPECT_THROW(Pacer(t0, c), std::invalid_argument);
  EXPECT_THROW(Pacer(t0, config(OverrunPolicy::skip, 10ms, 0)), std::invalid_argument);
}

TEST(Pacer, SleepUntilNeverReturnsBeforeTheDeadline) {
  for (int i = 0; i < 20; ++i) {
    const auto deadline = Clock::now() + 2ms;
    sleep_until(deadline);
    EXPECT_GE(Clock::now(), deadline);
  }
  const auto past = Clock::now() - 1s;
  sleep_until(past);  // returns at once
  EXPECT_LT(Clock::now() - past, 2s);
}

}  // namespace
}  // namespace vdt::app
