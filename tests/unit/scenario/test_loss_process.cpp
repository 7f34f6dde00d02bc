// The link relay's loss model: the share lost and the run lengths are the ones asked for, the default is
// independent losses, and an impossible pair of numbers is refused. A fixed seed and 10^6 datagrams: the
// tolerances are well outside the sampling noise (sigma of the share ~0.001), so a failure is the model.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "loss_process.hpp"

namespace {
using vdt::scenario::LossProcess;

struct Observed {
  double share_lost;
  double mean_run;         // of consecutive losses
  double lost_after_lost;  // P(lost | the last one was lost)
  int longest_run;
};

Observed observe(LossProcess loss, int n = 1'000'000) {
  std::mt19937 random(42);
  int lost = 0, runs = 0, run = 0, longest = 0, after_lost = 0, lost_after_lost = 0;
  bool last = false;
  for (int i = 0; i < n; ++i) {
    const bool now = loss.lose(random);
    if (last) {
      ++after_lost;
      lost_after_lost += now;
    }
    if (now) {
      ++lost;
      runs += !last;
      longest = std::max(longest, ++run);
    } else {
      run = 0;
    }
    last = now;
  }
  return {static_cast<double>(lost) / n, runs ? static_cast<double>(lost) / runs : 0.0,
          after_lost ? static_cast<double>(lost_after_lost) / after_lost : 0.0, longest};
}

TEST(LossProcess, LosesNothingByDefaultOrAtZero) {
  EXPECT_EQ(observe(LossProcess{}, 10'000).share_lost, 0.0);
  EXPECT_EQ(observe(LossProcess(0.0, std::nullopt), 10'000).share_lost, 0.0);
  EXPECT_EQ(observe(LossProcess(0.0, 50.0), 10'000).share_lost, 0.0);
}

TEST(LossProcess, WithoutABurstLengthEachDatagramIsLostOnItsOwn) {
  const auto o = observe(LossProcess(0.2, std::nullopt));
  EXPECT_NEAR(o.share_lost, 0.2, 0.005);
  EXPECT_NEAR(o.lost_after_lost, 0.2, 0.005) << "no memory: a loss does not make the next more likely";
  EXPECT_NEAR(o.mean_run, LossProcess::independent_burst_length(0.2), 0.02);
}

TEST(LossProcess, BurstsKeepTheMeanShareAndHaveTheAskedLength) {
  for (const double length : {3.0, 10.0, 30.0}) {
    const auto o = observe(LossProcess(0.2, length));
    EXPECT_NEAR(o.share_lost, 0.2, 0.2 * 0.05) << "burst length " << length;
    EXPECT_NEAR(o.mean_run, length, length * 0.05) << "burst length " << length;
    EXPECT_NEAR(o.lost_after_lost, 1.0 - 1.0 / length, 0.01) << "burst length " << length;
  }
  // What a burst does to a 30 Hz stream: runs of a second and more, which independent losses practically
  // never give (0.2^30).
  EXPECT_GE(observe(LossProcess(0.2, 30.0)).longest_run, 30);
  EXPECT_LT(observe(LossProcess(0.2, std::nullopt)).longest_run, 15);
}

TEST(LossProcess, AnImpossibleModelIsRefusedNamingTheParameter) {
  // 50 % lost independently already gives runs of 2 on average: a shorter mean run cannot be had.
  try {
    LossProcess(0.5, 1.5);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("burst_length"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LossProcess(1.0, std::nullopt), std::invalid_argument);
  EXPECT_THROW(LossProcess(-0.1, std::nullopt), std::invalid_argument);
  EXPECT_NO_THROW(LossProcess(0.5, 2.0));  // exactly the independent length
}
}  // namespace
