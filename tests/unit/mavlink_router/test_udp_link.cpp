// UdpLink, the link below the router's endpoints, the gateway's aircraft channels and vehicle-sim's links:
// who may send to it, where replies go, the bounded burst and what each refusal counts. Real sockets on
// 127.0.0.0/8, ports chosen by the kernel.

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "router_test_util.hpp"
#include "vdt/mavlink_router/udp_link.hpp"

namespace vdt::mavlink_router {
namespace {

using namespace test;
using namespace std::chrono_literals;
using Status = LinkReceive::Status;

// Waits (at most 2 s, an upper bound on loopback, never a figure) for the link to have something to read.
void wait_readable(const UdpLink& link) { ASSERT_TRUE(link.wait_readable(2s)) << "no datagram reached " << link.name(); }

EndpointConfig server_config(std::chrono::nanoseconds peer_timeout = 5s) {
  EndpointConfig c;
  c.name = "server";
  c.mode = EndpointMode::server;
  c.address = loopback(0);
  c.peer_timeout = peer_timeout;
  return c;
}

LinkReceive receive_one(UdpLink& link, std::array<std::uint8_t, 2048>& buffer,
                        UdpLink::Clock::time_point now = UdpLink::Clock::now()) {
  wait_readable(link);
  return link.receive(buffer, now);
}

TEST(UdpLink, ServerLocksOntoTheFirstMavlinkSpeakerAndRefusesOthersUntilItTimesOut) {
  UdpLink link(server_config(1s));
  std::array<std::uint8_t, 2048> buffer{};
  EXPECT_EQ(link.send(heartbeat(1, 1)), SendOutcome::no_peer);
  EXPECT_EQ(link.stats().drop_no_peer, 1U);

  UdpSocket stray(loopback(0)), gcs(loopback(0)), other(loopback(0));
  const std::array<std::uint8_t, 4> noise{'R', 'T', 'P', 'S'};
  ASSERT_EQ(stray.send_to(noise, link.local_address()).status, IoStatus::done);
  EXPECT_EQ(receive_one(link, buffer).status, Status::refused);  // not MAVLink: cannot take the lock
  EXPECT_FALSE(link.peer());

  const auto t0 = UdpLink::Clock::now();
  ASSERT_EQ(gcs.send_to(heartbeat(255, 190).bytes(), link.local_address()).status, IoStatus::done);
  const LinkReceive locked = receive_one(link, buffer, t0);
  ASSERT_EQ(locked.status, Status::admitted);
  EXPECT_TRUE(locked.datagram.peer_locked);
  EXPECT_FALSE(locked.datagram.peer_replaced);
  EXPECT_EQ(locked.datagram.from, gcs.local_address());
  EXPECT_EQ(locked.datagram.bytes.size(), heartbeat(255, 190).size);
  EXPECT_EQ(link.peer(), gcs.local_address());

  ASSERT_EQ(other.send_to(heartbeat(254, 190).bytes(), link.local_address()).status, IoStatus::done);
  EXPECT_EQ(receive_one(link, buffer, t0 + 500ms).status, Status::refused);  // the peer is alive

  ASSERT_EQ(other.send_to(heartbeat(254, 190).bytes(), link.local_address()).status, IoStatus::done);
  const LinkReceive replaced = receive_one(link, buffer, t0 + 2s);  // silent for longer than 1 s
  ASSERT_EQ(replaced.status, Status::admitted);
  EXPECT_TRUE(replaced.datagram.peer_locked);
  EXPECT_TRUE(replaced.datagram.peer_replaced);
  EXPECT_EQ(link.peer(), other.local_address());

  EXPECT_EQ(link.send(heartbeat(1, 1)), SendOutcome::sent);
  ASSERT_TRUE(other.wait_readable(2s));
  EXPECT_EQ(link.stats().rx_foreign, 2U);
  EXPECT_EQ(link.stats().rx_datagrams, 2U);
  EXPECT_EQ(link.stats().peer_locks, 2U);
  EXPECT_EQ(link.stats().tx_frames, 1U);
}

TEST(UdpLink, ClientHearsOnlyItsPeerUnlessAnyHostOnThePeersPortIsAllowed) {
  UdpSocket aircraft(loopback(0));
  const Ipv4Address other_host{(127U << 24) | 2U, aircraft.local_address().port};  // 127.0.0.2, same port
  UdpSocket aircraft_other_address(other_host);
  std::array<std::uint8_t, 2048> buffer{};
  for (const bool port_only : {false, true}) {
    EndpointConfig c;
    c.name = port_only ? "client, port only" : "client";
    c.mode = EndpointMode::client;
    c.address = aircraft.local_address();
    c.client_match_port_only = port_only;
    UdpLink link(c);
    EXPECT_EQ(link.peer(), aircraft.local_address());
    ASSERT_EQ(link.send(heartbeat(255, 190)), SendOutcome::sent);  // a client has its peer from the start
    ASSERT_TRUE(aircraft.wait_readable(2s));
    ASSERT_EQ(aircraft_other_address.send_to(heartbeat(1, 1).bytes(), link.local_address()).status, IoStatus::done);
    EXPECT_EQ(receive_one(link, buffer).status, port_only ? Status::admitted : Status::refused) << c.name;
    ASSERT_EQ(aircraft.send_to(heartbeat(1, 1).bytes(), link.local_address()).status, IoStatus::done);
    EXPECT_EQ(receive_one(link, buffer).status, Status::admitted) << c.name;
  }
}

TEST(UdpLink, DrainTakesAtMostItsBurstAndLeavesTheRestWaiting) {
  UdpLink link(server_config());
  UdpSocket gcs(loopback(0));
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(gcs.send_to(heartbeat(255, 190).bytes(), link.local_address()).status, IoStatus::done);
  }
  wait_readable(link);
  std::array<std::uint8_t, 2048> buffer{};
  std::size_t seen = 0;
  const auto count = [&](const LinkDatagram&) { ++seen; };
  // Ten datagrams on loopback are all queued once the first is readable, in order, on one socket pair.
  EXPECT_EQ(link.drain(buffer, UdpLink::Clock::now(), count, 4), 4U);
  EXPECT_EQ(seen, 4U);
  EXPECT_EQ(link.drain(buffer, UdpLink::Clock::now(), count), 6U);
  EXPECT_EQ(seen, 10U);
  EXPECT_EQ(link.drain(buffer, UdpLink::Clock::now(), count), 0U);
}

TEST(UdpLink, ADatagramLargerThanTheBufferIsAnErrorNeverACutDatagram) {
  UdpLink link(server_config());
  UdpSocket gcs(loopback(0));
  const Frame hb = heartbeat(255, 190);
  ASSERT_EQ(gcs.send_to(hb.bytes(), link.local_address()).status, IoStatus::done);
  std::array<std::uint8_t, 8> small{};
  wait_readable(link);
  const LinkReceive r = link.receive(small, UdpLink::Clock::now());
  EXPECT_EQ(r.status, Status::failed);
  EXPECT_TRUE(r.taken);  // consumed: the caller goes on draining
  EXPECT_EQ(link.stats().rx_errors, 1U);
  EXPECT_FALSE(link.peer());
}

TEST(UdpLink, TheFilterRefusesWhatThisLinkMustNotBeSent) {
  EndpointConfig c;
  c.name = "client";
  c.mode = EndpointMode::client;
  UdpSocket peer(loopback(0));
  c.address = peer.local_address();
  c.filter = MsgIdFilter::block({heartbeat(1, 1).msgid()});
  UdpLink link(c);
  EXPECT_EQ(link.send(heartbeat(1, 1)), SendOutcome::filtered);
  EXPECT_EQ(link.send(command_long(1, 1, 2, 1)), SendOutcome::sent);
  EXPECT_EQ(link.stats().drop_filtered, 1U);
  EXPECT_EQ(link.stats().tx_frames, 1U);
}

}  // namespace
}  // namespace vdt::mavlink_router
