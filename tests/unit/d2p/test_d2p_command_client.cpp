// CommandClient: first attempt with confirmation 0, retries every interval with the confirmation counter,
// time-out after the last attempt, ACK matching (command, target), IN_PROGRESS, superseding.
#include <gtest/gtest.h>

#include "vdt/d2p/command_client.hpp"

namespace d2p = vdt::d2p;
namespace mav = vdt::mavlink;
using namespace std::chrono_literals;

namespace {
const d2p::SteadyClock::time_point t0{std::chrono::seconds(100)};

mav::CommandLong arm() {
  mav::CommandLong c;
  c.command = mav::MavCmd::component_arm_disarm;
  c.target_system = 1;
  c.target_component = 1;
  c.param1 = 1.0F;
  return c;
}
mav::CommandAck ack(mav::MavCmd cmd, mav::MavResult r, std::uint8_t target = 255) {
  mav::CommandAck a;
  a.command = cmd;
  a.result = r;
  a.target_system = target;
  a.target_component = target == 0 ? 0 : 190;
  return a;
}
}  // namespace

TEST(D2pCommandClient, RetriesWithTheConfirmationCounterThenTimesOut) {
  d2p::CommandClient c({500ms, 5}, 255, 190);
  c.submit(arm());
  std::vector<int> confirmations;
  std::vector<std::chrono::milliseconds> at;
  for (auto t = t0; t < t0 + 4s; t += 10ms) {
    if (auto m = c.due(t)) {
      confirmations.push_back(m->confirmation);
      at.push_back(std::chrono::duration_cast<std::chrono::milliseconds>(t - t0));
      EXPECT_EQ(m->command, mav::MavCmd::component_arm_disarm);
      EXPECT_EQ(m->param1, 1.0F);
    }
  }
  EXPECT_EQ(confirmations, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(at, (std::vector<std::chrono::milliseconds>{0ms, 500ms, 1000ms, 1500ms, 2000ms}));
  const auto o = c.take_outcome();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->result, d2p::CommandResult::timed_out);
  EXPECT_EQ(o->attempts, 5);
  EXPECT_FALSE(c.busy());
  EXPECT_FALSE(c.take_outcome()) << "an outcome is handed out once";
  EXPECT_EQ(c.sent(), 5u);
}

TEST(D2pCommandClient, AcceptedAfterARetry) {
  d2p::CommandClient c({500ms, 5}, 255, 190);
  c.submit(arm());
  ASSERT_TRUE(c.due(t0));
  EXPECT_FALSE(c.due(t0 + 499ms)) << "no resend before the interval";
  ASSERT_EQ(c.due(t0 + 500ms)->confirmation, 1);
  c.on_ack(ack(mav::MavCmd::component_arm_disarm, mav::MavResult::accepted), t0 + 520ms);
  const auto o = c.take_outcome();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->result, d2p::CommandResult::accepted);
  EXPECT_EQ(o->attempts, 2);
  EXPECT_FALSE(c.due(t0 + 2s));
}

TEST(D2pCommandClient, RejectionEndsTheCommandWithTheResult) {
  d2p::CommandClient c({500ms, 5}, 255, 190);
  c.submit(arm());
  ASSERT_TRUE(c.due(t0));
  c.on_ack(ack(mav::MavCmd::component_arm_disarm, mav::MavResult::temporarily_rejected, 0), t0 + 10ms);
  const auto o = c.take_outcome();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->result, d2p::CommandResult::rejected);
  EXPECT_EQ(o->ack_result, mav::MavResult::temporarily_rejected);
  EXPECT_FALSE(c.due(t0 + 600ms)) << "a rejected command is not resent";
}

TEST(D2pCommandClient, IgnoresAcksForOtherCommandsOrOtherSystems) {
  d2p::CommandClient c({500ms, 5}, 255, 190);
  c.submit(arm());
  ASSERT_TRUE(c.due(t0));
  c.on_ack(ack(mav::MavCmd::do_set_mode, mav::MavResult::accepted), t0 + 1ms);
  c.on_ack(ack(mav::MavCmd::component_arm_disarm, mav::MavResult::accepted, 42), t0 + 2ms);
  EXPECT_FALSE(c.take_outcome());
  EXPECT_TRUE(c.busy());
  EXPECT_EQ(c.due(t0 + 500ms)->confirmation, 1);
}

TEST(D2pCommandClient, InProgressStopsResendingAndWaitsForTheAnswer) {
  d2p::CommandClient c({500ms, 3}, 255, 190);
  c.submit(arm());
  ASSERT_TRUE(c.due(t0));
  c.on_ack(ack(mav::MavCmd::component_arm_disarm, mav::MavResult::in_progress), t0 + 100ms);
  for (auto t = t0 + 100ms; t < t0 + 1500ms; t += 10ms) EXPECT_FALSE(c.due(t));
  c.on_ack(ack(mav::MavCmd::component_arm_disarm, mav::MavResult::accepted), t0 + 1500ms);
  EXPECT_EQ(c.take_outcome()->result, d2p::CommandResult::accepted);
}

TEST(D2pCommandClient, ANewCommandSupersedesThePendingOne) {
  d2p::CommandClient c({500ms, 5}, 255, 190);
  c.submit(arm());
  ASSERT_TRUE(c.due(t0));
  mav::CommandLong mode;
  mode.command = mav::MavCmd::do_set_mode;
  c.submit(mode);
  const auto o = c.take_outcome();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->command, mav::MavCmd::component_arm_disarm);
  EXPECT_EQ(o->result, d2p::CommandResult::superseded);
  const auto next = c.due(t0 + 1ms);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->command, mav::MavCmd::do_set_mode);
  EXPECT_EQ(next->confirmation, 0);
}

TEST(D2pCommandClient, RejectsABadPolicy) {
  EXPECT_THROW(d2p::CommandClient({0ms, 5}, 255, 190), d2p::D2pError);
  EXPECT_THROW(d2p::CommandClient({500ms, 0}, 255, 190), d2p::D2pError);
}
