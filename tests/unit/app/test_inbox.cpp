// The inbox between a listener's thread and a service's own: everything posted is taken once, in order, and a
// waiting owner wakes on a post or on stop.

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "vdt/app/inbox.hpp"

namespace vdt::app {
namespace {

using namespace std::chrono_literals;

TEST(Inbox, EverythingPostedFromOtherThreadsIsTakenOnceInTheOrderOfEachPoster) {
  Inbox<std::pair<int, int>> inbox;
  constexpr int kPosters = 4, kEach = 5000;
  std::vector<std::jthread> posters;
  for (int p = 0; p < kPosters; ++p) {
    posters.emplace_back([&inbox, p] {
      for (int i = 0; i < kEach; ++i) inbox.post({p, i});
    });
  }
  std::vector<int> next(kPosters, 0);
  int taken = 0;
  const std::stop_source never;
  while (taken < kPosters * kEach) {
    inbox.wait_for(100ms, never.get_token());
    for (const auto& [p, i] : inbox.take_all()) {
      ASSERT_EQ(i, next[static_cast<std::size_t>(p)]) << "poster " << p;
      ++next[static_cast<std::size_t>(p)];
      ++taken;
    }
  }
  EXPECT_EQ(inbox.size(), 0U);
  EXPECT_TRUE(inbox.take_all().empty());
}

TEST(Inbox, AWaitingOwnerWakesOnAPostAndOnStopAndOtherwiseTimesOut) {
  Inbox<int> inbox;
  std::stop_source stop;
  EXPECT_FALSE(inbox.wait_for(20ms, stop.get_token()));  // nothing: times out
  std::jthread poster([&inbox] {
    std::this_thread::sleep_for(20ms);
    inbox.post(7);
  });
  EXPECT_TRUE(inbox.wait_for(10s, stop.get_token()));  // woken by the post, long before 10 s
  EXPECT_EQ(inbox.take_all(), std::vector<int>{7});
  std::jthread stopper([&stop] {
    std::this_thread::sleep_for(20ms);
    stop.request_stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(inbox.wait_for(10s, stop.get_token()));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);  // woken by stop, not by the timeout
}

}  // namespace
}  // namespace vdt::app
