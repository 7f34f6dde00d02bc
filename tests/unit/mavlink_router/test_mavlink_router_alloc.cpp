// The forwarding path does not allocate: 2000 frames through the in-process router (receive, parse, route,
// send) with a global operator new that counts (alloc_counter.cpp, linked into this test binary only).

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_router.hpp"

namespace vdt::mavlink_router {
namespace {

using namespace std::chrono_literals;

TEST(MavlinkRouterAlloc, CounterSeesAllocations) {
  const std::size_t before = test::allocation_count();
  auto v = std::make_unique<std::vector<int>>(10);
  EXPECT_GT(test::allocation_count(), before);  // the counter is live, so a zero below means something
}

TEST(MavlinkRouterAlloc, ForwardingDoesNotAllocate) {
  UdpSocket gcs(loopback(0));
  UdpSocket vehicle(loopback(0));
  RouterConfig config;
  config.endpoints = {
      EndpointConfig{"gcs", EndpointMode::server, loopback(0), false, {}, std::chrono::seconds(5)},
      EndpointConfig{
          "vehicle", EndpointMode::client, vehicle.local_address(), false, MsgIdFilter::block({253}), {}}};
  UdpRouter router(config);
  const Ipv4Address to_router = router.endpoint("gcs").local_address();
  const Ipv4Address from_vehicle = router.endpoint("vehicle").local_address();

  mavlink::Sender gcs_tx(255, 190);
  mavlink::Sender vehicle_tx(1, 1);
  mavlink::SetPositionTargetLocalNed sp;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.type_mask = mavlink::typemask::velocity_yaw;
  mavlink::Heartbeat hb;
  mavlink::Frame frame;
  std::array<std::uint8_t, 512> buf{};
  std::size_t delivered = 0;
  std::size_t replies = 0;

  const auto round = [&](int i) {
    sp.vx = static_cast<float>(i);
    gcs_tx.encode(sp, frame);
    gcs.send_to(frame.bytes(), to_router);
    vehicle_tx.encode(hb, frame);
    vehicle.send_to(frame.bytes(), from_vehicle);
    std::size_t taken = 0;
    for (int k = 0; k < 100 && taken < 2; ++k) {
      taken += router.poll(50ms);
    }
    if (vehicle.wait_readable(2000ms) && vehicle.receive(buf).status == IoStatus::done) {
      ++delivered;
    }
    if (gcs.wait_readable(2000ms) && gcs.receive(buf).status == IoStatus::done) {
      ++replies;
    }
  };
  round(0);  // warm-up: the first frames learn the routes and lock the peer
  const std::size_t before = test::allocation_count();
  constexpr int kRounds = 2000;
  for (int i = 1; i <= kRounds; ++i) {
    round(i);
  }
  const std::size_t allocations = test::allocation_count() - before;
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(delivered, static_cast<std::size_t>(kRounds) + 1U);
  EXPECT_EQ(replies, static_cast<std::size_t>(kRounds) + 1U);
  // Every measured setpoint was targeted (the warm-up one may have been flooded, before the vehicle spoke).
  EXPECT_GE(router.router().stats().targeted, static_cast<std::uint64_t>(kRounds));
}

}  // namespace
}  // namespace vdt::mavlink_router
