// The routing decision without sockets: learning, targeted vs broadcast, never back to the source, the loop
// guard, unknown ids, and the target fields read from the message definitions.

#include <gtest/gtest.h>

#include "router_test_util.hpp"
#include "vdt/mavlink_router/error.hpp"
#include "vdt/mavlink_router/router.hpp"
#include "vdt/mavlink_router/targets.hpp"

namespace vdt::mavlink_router {
namespace {

using namespace test;
constexpr EndpointMask A = endpoint_bit(0);
constexpr EndpointMask B = endpoint_bit(1);
constexpr EndpointMask C = endpoint_bit(2);

// Published payload offsets (reference table in shared/reference/mavlink.md), independent of the
// layout derivation the router uses.
TEST(MavlinkRouterTargets, OffsetsFromDefinitionsMatchThePublishedLayouts) {
  struct Expected {
    std::uint32_t id;
    int sys;
    int comp;
  };
  const Expected expected[] = {{4, 12, 13}, {11, 4, -1},  {75, 30, 31}, {76, 30, 31},
                               {77, 8, 9},  {84, 50, 51}, {111, 16, 17},
                               // parameter and mission protocols (common.xml; node-mavlink's offsets)
                               {20, 2, 3},  {21, 0, 1},   {23, 4, 5},   {41, 2, 3},   {43, 0, 1},
                               {44, 2, 3},  {45, 0, 1},   {47, 0, 1},   {51, 2, 3},   {73, 32, 33},
                               // SETUP_SIGNING: uint64 initial_timestamp first, then the targets
                               {256, 8, 9}};
  ASSERT_EQ(kTargetedMessages.size(), std::size(expected));
  for (const auto& e : expected) {
    const TargetFields* t = find_target_fields(e.id);
    ASSERT_NE(t, nullptr) << e.id;
    EXPECT_EQ(t->system_offset, e.sys) << e.id;
    EXPECT_EQ(t->component_offset, e.comp) << e.id;
  }
  EXPECT_EQ(find_target_fields(0), nullptr);   // HEARTBEAT has no target
  EXPECT_EQ(find_target_fields(85), nullptr);  // POSITION_TARGET_LOCAL_NED neither
}

TEST(MavlinkRouterTargets, ReadsTargetsOfEachKindOfMessage) {
  EXPECT_EQ(frame_target(command_long(255, 190, 7, 9)), (Target{7, 9}));
  EXPECT_EQ(frame_target(setpoint(255, 190, 3, 1)), (Target{3, 1}));
  EXPECT_FALSE(frame_target(heartbeat(1, 1)).has_value());
  EXPECT_FALSE(frame_target(unknown_id_frame(1, 1)).has_value());

  Sender s(1, 1);
  SetMode m;
  m.target_system = 5;
  m.custom_mode = 0x00060000;
  EXPECT_EQ(frame_target(parsed(s.encode(m))), (Target{5, 0}));
  Ping p;
  p.target_system = 8;
  p.target_component = 2;
  p.seq = 1;
  EXPECT_EQ(frame_target(parsed(s.encode(p))), (Target{8, 2}));
  CommandAck ack;
  ack.command = MavCmd::component_arm_disarm;
  ack.target_system = 255;
  ack.target_component = 190;
  EXPECT_EQ(frame_target(parsed(s.encode(ack))), (Target{255, 190}));
  Timesync ts;
  ts.ts1 = 1234;
  ts.target_system = 4;
  ts.target_component = 1;
  EXPECT_EQ(frame_target(parsed(s.encode(ts))), (Target{4, 1}));
}

TEST(MavlinkRouterTargets, MissingExtensionTargetsReadAsBroadcast) {
  CommandAck ack;  // target in extension fields, absent from MAVLink 1 and truncated away when zero
  ack.command = MavCmd::component_arm_disarm;
  ack.target_system = 255;
  ack.target_component = 190;
  const Frame v1 = parsed(encode_frame_v1(ack, FrameHeader{0, 1, 1, 0}));
  ASSERT_TRUE(v1.is_v1());
  EXPECT_EQ(frame_target(v1), (Target{0, 0}));

  ack.target_system = 0;
  ack.target_component = 0;
  ack.progress = 0;
  ack.result_param2 = 0;
  Sender s(1, 1);
  const Frame truncated = parsed(s.encode(ack));
  EXPECT_LT(truncated.payload_length(), 8U);
  EXPECT_EQ(frame_target(truncated), (Target{0, 0}));
}

TEST(MavlinkRouterRouting, BroadcastGoesEverywhereButTheSource) {
  Router r(3);
  EXPECT_EQ(r.route(0, heartbeat(255, 190)), B | C);
  EXPECT_EQ(r.route(1, heartbeat(1, 1)), A | C);
  EXPECT_EQ(r.route(2, command_long(2, 1, 0, 0)), A | B);  // target_system 0 is a broadcast
  EXPECT_EQ(r.stats().broadcast, 3U);
  EXPECT_EQ(r.stats().frames, 3U);
}

TEST(MavlinkRouterRouting, LearnsWhichSystemLivesBehindWhichEndpoint) {
  Router r(4);
  EXPECT_EQ(r.table().system(1), 0U);
  r.route(1, heartbeat(1, 1));
  r.route(2, heartbeat(2, 1));
  r.route(2, heartbeat(2, 191));
  EXPECT_EQ(r.table().system(1), B);
  EXPECT_EQ(r.table().system(2), C);
  EXPECT_EQ(r.table().component(2, 191), C);
  EXPECT_EQ(r.table().component(1, 191), 0U);
  EXPECT_EQ(r.table().known_components(), 3U);
}

TEST(MavlinkRouterRouting, TargetedFramesGoOnlyWhereTheTargetWasSeen) {
  Router r(4);
  r.route(1, heartbeat(1, 1));
  r.route(2, heartbeat(2, 1));
  EXPECT_EQ(r.route(0, command_long(255, 190, 1, 1)), B);
  EXPECT_EQ(r.route(0, setpoint(255, 190, 2, 1)), C);
  EXPECT_EQ(r.route(0, setpoint(255, 190, 2, 0)), C);   // any component of system 2
  EXPECT_EQ(r.route(0, setpoint(255, 190, 2, 77)), C);  // unseen component: where its system lives
  EXPECT_EQ(r.stats().targeted, 4U);
  EXPECT_EQ(r.stats().flooded, 0U);
}

TEST(MavlinkRouterRouting, ComponentTargetPrefersTheEndpointOfThatComponent) {
  Router r(4);
  r.route(1, heartbeat(1, 1));    // autopilot behind B
  r.route(2, heartbeat(1, 100));  // camera of the same system behind C
  EXPECT_EQ(r.route(0, command_long(255, 190, 1, 100)), C);
  EXPECT_EQ(r.route(0, command_long(255, 190, 1, 1)), B);
  EXPECT_EQ(r.route(0, command_long(255, 190, 1, 0)), B | C);
}

TEST(MavlinkRouterRouting, UnknownTargetIsFloodedUntilLearned) {
  Router r(3);
  EXPECT_EQ(r.route(0, command_long(255, 190, 9, 1)), B | C);
  EXPECT_EQ(r.stats().flooded, 1U);
  r.route(2, heartbeat(9, 1));
  EXPECT_EQ(r.route(0, command_long(255, 190, 9, 1)), C);
}

TEST(MavlinkRouterRouting, NeverBackToTheSource) {
  Router r(3);
  r.route(0, heartbeat(255, 190));
  r.route(1, heartbeat(1, 1));
  // System 1 asks for something addressed to itself via its own endpoint: nothing else may get it.
  EXPECT_EQ(r.route(1, command_long(1, 1, 1, 1)), 0U);
  EXPECT_EQ(r.stats().unroutable, 1U);
  for (std::size_t src = 0; src < 3; ++src) {
    EXPECT_EQ(r.route(src, heartbeat(50, 1)) & endpoint_bit(src), 0U);
    EXPECT_EQ(r.route(src, unknown_id_frame(60, 1)) & endpoint_bit(src), 0U);
  }
}

TEST(MavlinkRouterRouting, LoopGuardSkipsOtherEndpointsOfTheSameSource) {
  Router r(3);
  r.route(0, heartbeat(1, 1));
  // The same vehicle heard again through B (two links to one vehicle, or a loop): A must not get an echo.
  EXPECT_EQ(r.route(1, heartbeat(1, 1)), C);
  EXPECT_EQ(r.stats().loop_blocked, 1U);
}

TEST(MavlinkRouterRouting, UnknownIdsAreForwardedUncheckedAndTeachNothing) {
  Router r(3);
  const Frame f = unknown_id_frame(42, 1);
  ASSERT_FALSE(f.crc_checked);
  EXPECT_EQ(r.route(0, f), B | C);
  EXPECT_EQ(r.stats().unchecked, 1U);
  EXPECT_EQ(r.table().system(42), 0U);  // an unchecked frame may be garbage: it must not steer routing
  EXPECT_EQ(r.table().known_components(), 0U);
}

TEST(MavlinkRouterRouting, ForgettingAnEndpointFloodsAgain) {
  Router r(3);
  r.route(1, heartbeat(1, 1));
  r.route(2, heartbeat(2, 1));
  r.forget_endpoint(1);
  EXPECT_EQ(r.table().system(1), 0U);
  EXPECT_EQ(r.table().system(2), C);
  EXPECT_EQ(r.table().known_components(), 1U);
  EXPECT_EQ(r.route(0, command_long(255, 190, 1, 1)), B | C);
}

TEST(MavlinkRouterRouting, OutOfRangeSourceIsUnroutable) {
  Router r(2);
  EXPECT_EQ(r.route(5, heartbeat(1, 1)), 0U);
  EXPECT_EQ(r.table().system(1), 0U);
}

TEST(MavlinkRouterRouting, SixtyFourEndpoints) {
  Router r(64);
  EXPECT_EQ(r.route(63, heartbeat(1, 1)), ~endpoint_bit(63));
  EXPECT_EQ(r.route(0, command_long(255, 190, 1, 1)), endpoint_bit(63));
}

TEST(MavlinkRouterRouting, RejectsImpossibleEndpointCounts) {
  EXPECT_THROW(Router(0), RouterError);
  EXPECT_THROW(Router(65), RouterError);
}

}  // namespace
}  // namespace vdt::mavlink_router
