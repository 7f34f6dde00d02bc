// Sockets, endpoints and the whole in-process router on real UDP sockets on 127.0.0.1 (ports chosen by the
// kernel). "Did not arrive" is never decided by waiting: a broadcast marker is sent after the frame in
// question, and the peer's next frame must be the marker (one socket pair on loopback keeps order).

#include <gtest/gtest.h>

#include <array>
#include <thread>
#include <vector>

#include "router_test_util.hpp"
#include "vdt/mavlink_router/error.hpp"
#include "vdt/mavlink_router/peer_lock.hpp"
#include "vdt/mavlink_router/udp_router.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"

namespace vdt::mavlink_router {
namespace {

using namespace test;
using namespace std::chrono_literals;

constexpr std::chrono::milliseconds kWait =
    2000ms;  // an upper bound for a datagram on loopback, never a figure

// A fake MAVLink peer: a socket of its own and a parser for what it receives.
struct Peer {
  UdpSocket socket{loopback(0)};
  std::array<std::uint8_t, 65536> buf{};

  void send(std::span<const std::uint8_t> bytes, const Ipv4Address& to) {
    ASSERT_EQ(socket.send_to(bytes, to).status, IoStatus::done);
  }
  void send(const Frame& f, const Ipv4Address& to) { send(f.bytes(), to); }
  // The frames of the next datagram; empty if none arrives within kWait.
  std::vector<Frame> next() {
    if (!socket.wait_readable(kWait)) {
      return {};
    }
    const auto r = socket.receive(buf);
    EXPECT_EQ(r.status, IoStatus::done);
    return parse_all(std::span(buf.data(), r.size));
  }
  Ipv4Address address() const { return socket.local_address(); }
};

bool same_bytes(const Frame& a, const Frame& b) {
  return std::equal(a.bytes().begin(), a.bytes().end(), b.bytes().begin(), b.bytes().end());
}

// Polls until the router has taken `datagrams` datagrams off its sockets.
void pump(UdpRouter& router, std::size_t datagrams = 1) {
  std::size_t got = 0;
  for (int i = 0; i < 50 && got < datagrams; ++i) {
    got += router.poll(100ms);
  }
  ASSERT_EQ(got, datagrams);
}

TEST(MavlinkRouterSocket, BindsAnyFreePortAndExchangesDatagrams) {
  UdpSocket a(loopback(0));
  UdpSocket b(loopback(0));
  EXPECT_NE(a.local_address().port, 0);
  EXPECT_EQ(a.local_address().ip, loopback(0).ip);
  std::array<std::uint8_t, 16> buf{};
  EXPECT_EQ(b.receive(buf).status, IoStatus::would_block);  // non-blocking
  const std::array<std::uint8_t, 3> msg{1, 2, 3};
  ASSERT_EQ(a.send_to(msg, b.local_address()).status, IoStatus::done);
  ASSERT_TRUE(b.wait_readable(kWait));
  const auto r = b.receive(buf);
  ASSERT_EQ(r.status, IoStatus::done);
  EXPECT_EQ(r.size, 3U);
  EXPECT_EQ(r.from, a.local_address());

  UdpSocket moved(std::move(a));
  EXPECT_GE(moved.fd(), 0);
  EXPECT_EQ(a.fd(), -1);  // NOLINT(bugprone-use-after-move): the moved-from state is part of the contract
}

TEST(MavlinkRouterSocket, TooLongDatagramIsAnErrorNotACutFrame) {
  UdpSocket a(loopback(0));
  UdpSocket b(loopback(0));
  const std::vector<std::uint8_t> big(100, 0xFD);
  ASSERT_EQ(a.send_to(big, b.local_address()).status, IoStatus::done);
  ASSERT_TRUE(b.wait_readable(kWait));
  std::array<std::uint8_t, 16> small{};
  const auto r = b.receive(small);
  EXPECT_EQ(r.status, IoStatus::failed);
  EXPECT_EQ(r.size, 100U);
}

TEST(MavlinkRouterSocket, BindConflictNamesTheAddress) {
  UdpSocket a(loopback(0));
  try {
    UdpSocket b(a.local_address());
    FAIL() << "second bind succeeded";
  } catch (const SocketError& e) {
    EXPECT_NE(std::string(e.what()).find(to_string(a.local_address())), std::string::npos) << e.what();
    EXPECT_EQ(e.error_number(), EADDRINUSE);
  }
}

TEST(MavlinkRouterPeerLock, LocksOntoTheFirstSenderAndRelocksOnlyAfterTimeout) {
  PeerLock lock(std::chrono::seconds(5));
  const auto mavlink = [] { return true; };
  const PeerLock::Clock::time_point t0{};
  const auto first = loopback(1000);
  const auto other = loopback(2000);
  EXPECT_FALSE(lock.peer().has_value());
  EXPECT_EQ(lock.admit(first, t0, mavlink), PeerLock::Admit::locked);
  EXPECT_FALSE(lock.replaced());
  EXPECT_EQ(lock.admit(other, t0 + 1s, mavlink), PeerLock::Admit::refused);
  EXPECT_EQ(lock.admit(first, t0 + 4s, mavlink), PeerLock::Admit::peer);  // refreshes the lock
  EXPECT_EQ(lock.admit(other, t0 + 8s, mavlink), PeerLock::Admit::refused);
  EXPECT_EQ(*lock.peer(), first);  // replies still go to the quiet peer
  EXPECT_EQ(lock.admit(other, t0 + 9s, mavlink), PeerLock::Admit::locked);
  EXPECT_TRUE(lock.replaced());
  EXPECT_EQ(*lock.peer(), other);
  EXPECT_EQ(lock.admit(first, t0 + 10s, mavlink), PeerLock::Admit::refused);
  EXPECT_EQ(lock.admit(other, t0 + 20s, mavlink), PeerLock::Admit::peer);  // the same peer after a pause keeps it
  EXPECT_EQ(lock.locks(), 2U);
}

// A stray datagram (DDS discovery reaching an ephemeral port, say) must not take a free or expired lock.
TEST(MavlinkRouterPeerLock, OnlyASenderThatSpeaksMavlinkTakesTheLock) {
  PeerLock lock(std::chrono::seconds(5));
  const PeerLock::Clock::time_point t0{};
  const auto first = loopback(1000), stray = loopback(2000);
  const std::vector<std::uint8_t> rtps{'R', 'T', 'P', 'S', 2, 3, 1, 15, 0xFD, 9, 0, 0};
  const auto heartbeat = mavlink::Sender(255, 190).encode(mavlink::Heartbeat{});
  const auto judge = [](std::span<const std::uint8_t> d) { return [d] { return mavlink::holds_checked_frame(d); }; };
  EXPECT_EQ(lock.admit(stray, t0, judge(rtps)), PeerLock::Admit::refused);
  EXPECT_FALSE(lock.peer().has_value());
  EXPECT_EQ(lock.admit(first, t0 + 1s, judge(heartbeat.bytes())), PeerLock::Admit::locked);
  EXPECT_EQ(lock.admit(stray, t0 + 10s, judge(rtps)), PeerLock::Admit::refused) << "not even after a timeout";
  EXPECT_EQ(*lock.peer(), first);
  // The peer's own datagrams are not judged: it is the peer.
  EXPECT_EQ(lock.admit(first, t0 + 11s, judge(rtps)), PeerLock::Admit::peer);
  // A frame with a broken CRC does not count either.
  auto broken = std::vector<std::uint8_t>(heartbeat.bytes().begin(), heartbeat.bytes().end());
  broken.back() ^= 0xFF;
  EXPECT_FALSE(mavlink::holds_checked_frame(broken));
  EXPECT_TRUE(mavlink::holds_checked_frame(heartbeat.bytes()));
}

// gcs: server on a free port; v1, v2: client endpoints to two fake vehicles.
struct Rig {
  Peer gcs, v1, v2;
  RouterConfig config;
  std::optional<UdpRouter> router;
  Ipv4Address server;

  explicit Rig(MsgIdFilter v2_filter = {}, std::chrono::nanoseconds peer_timeout = std::chrono::seconds(5)) {
    EndpointConfig s{"gcs", EndpointMode::server, loopback(0), false, {}, peer_timeout};
    EndpointConfig c1{"v1", EndpointMode::client, v1.address(), false, {}, {}};
    EndpointConfig c2{"v2", EndpointMode::client, v2.address(), false, std::move(v2_filter), {}};
    config.endpoints = {s, c1, c2};
    router.emplace(config);
    server = router->endpoint("gcs").local_address();
  }
  const Endpoint& ep(const char* name) const { return router->endpoint(name); }
};

TEST(MavlinkRouterUdp, ServerEndpointRepliesToTheLearnedPeer) {
  Rig rig;
  EXPECT_NE(rig.server.port, 0);
  EXPECT_FALSE(rig.ep("gcs").peer().has_value());
  // Before anyone talked to the server endpoint, frames for it have nowhere to go.
  rig.v1.send(heartbeat(1, 1), rig.ep("v1").local_address());
  pump(*rig.router);
  EXPECT_EQ(rig.ep("gcs").stats().drop_no_peer, 1U);
  ASSERT_EQ(rig.v2.next().size(), 1U);

  rig.gcs.send(heartbeat(255, 190), rig.server);
  pump(*rig.router);
  EXPECT_EQ(rig.ep("gcs").peer(), rig.gcs.address());
  EXPECT_EQ(rig.ep("gcs").stats().peer_locks, 1U);
  ASSERT_EQ(rig.v1.next().size(), 1U);
  ASSERT_EQ(rig.v2.next().size(), 1U);

  const Frame hb = heartbeat(1, 1, 0x00060000);
  rig.v1.send(hb, rig.ep("v1").local_address());
  pump(*rig.router);
  const auto at_gcs = rig.gcs.next();
  ASSERT_EQ(at_gcs.size(), 1U);
  EXPECT_TRUE(same_bytes(at_gcs[0], hb));  // forwarded verbatim, sequence number and all
}

TEST(MavlinkRouterUdp, TargetedFramesReachOnlyTheirSystem) {
  Rig rig;
  rig.gcs.send(heartbeat(255, 190), rig.server);
  rig.v1.send(heartbeat(1, 1), rig.ep("v1").local_address());
  rig.v2.send(heartbeat(2, 1), rig.ep("v2").local_address());
  pump(*rig.router, 3);
  // Drain the heartbeats each peer got (gcs: 2, v1: gcs + v2, v2: gcs + v1).
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(rig.gcs.next().size(), 1U);
    ASSERT_EQ(rig.v1.next().size(), 1U);
    ASSERT_EQ(rig.v2.next().size(), 1U);
  }
  rig.gcs.send(command_long(255, 190, 1, 1), rig.server);
  rig.gcs.send(setpoint(255, 190, 2, 1), rig.server);
  rig.gcs.send(heartbeat(255, 190, 77), rig.server);  // marker
  pump(*rig.router, 3);

  auto f = rig.v1.next();
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].msgid(), CommandLong::kId);
  f = rig.v1.next();
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].msgid(), Heartbeat::kId) << "v1 got a frame targeted at system 2";

  f = rig.v2.next();
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].msgid(), SetPositionTargetLocalNed::kId) << "v2 got a frame targeted at system 1";
  EXPECT_EQ(decode<SetPositionTargetLocalNed>(f[0])->target_system, 2);
  f = rig.v2.next();
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].msgid(), Heartbeat::kId);
  EXPECT_EQ(rig.router->router().stats().targeted, 2U);
}

TEST(MavlinkRouterUdp, GarbageIsCountedAndTheStreamSurvives) {
  Rig rig;
  rig.gcs.send(heartbeat(255, 190), rig.server);
  pump(*rig.router);
  rig.v1.next();
  rig.v2.next();

  const Frame a = setpoint(255, 190, 0, 0, 1.0F);
  const Frame b = setpoint(255, 190, 0, 0, 2.0F);
  // A false start byte whose "length" runs into the next frame, and plain noise.
  const std::vector<std::uint8_t> junk1{0x00, 0x11, 0xFD, 0x09, 0x00, 0x00, 0x05};
  const std::vector<std::uint8_t> junk2{0xAA, 0xBB, 0xCC};
  std::vector<std::uint8_t> dgram(junk1);
  dgram.insert(dgram.end(), a.bytes().begin(), a.bytes().end());
  dgram.insert(dgram.end(), junk2.begin(), junk2.end());
  dgram.insert(dgram.end(), b.bytes().begin(), b.bytes().end());
  dgram.push_back(0xFD);  // a frame start cut off by the end of the datagram
  rig.gcs.send(dgram, rig.server);
  pump(*rig.router);

  for (const Frame* expected : {&a, &b}) {
    const auto f = rig.v1.next();  // each frame is forwarded as a datagram of its own
    ASSERT_EQ(f.size(), 1U);
    EXPECT_TRUE(same_bytes(f[0], *expected));
  }
  const auto& ps = rig.ep("gcs").parser_stats();
  EXPECT_EQ(ps.frames, 3U);  // the first heartbeat, a, b
  EXPECT_EQ(ps.bytes_discarded, junk1.size() + junk2.size() + 1);
  EXPECT_GE(ps.errors(), 1U);  // the cut-off start byte is at least "truncated"
  EXPECT_EQ(ps.truncated, 1U);
  EXPECT_EQ(rig.ep("gcs").stats().rx_bytes, heartbeat(255, 190).size + dgram.size());
}

TEST(MavlinkRouterUdp, UnknownIdsAreForwardedByteForByte) {
  Rig rig;
  const Frame u = unknown_id_frame(255, 190, 60001);
  // Alone, it cannot lock the server endpoint: its CRC cannot be checked, so it proves nothing about the sender.
  rig.gcs.send(u, rig.server);
  pump(*rig.router);
  EXPECT_EQ(rig.ep("gcs").stats().rx_foreign, 1U);
  EXPECT_TRUE(rig.v1.next().empty());
  // After the GCS's HEARTBEAT it is the peer's, and forwarded as it is.
  rig.gcs.send(heartbeat(255, 190), rig.server);
  pump(*rig.router);
  rig.v1.next();
  rig.v2.next();
  rig.gcs.send(u, rig.server);
  pump(*rig.router);
  for (Peer* p : {&rig.v1, &rig.v2}) {
    const auto f = p->next();
    ASSERT_EQ(f.size(), 1U);
    EXPECT_TRUE(same_bytes(f[0], u));
    EXPECT_FALSE(f[0].crc_checked);
  }
  EXPECT_EQ(rig.ep("gcs").parser_stats().unknown_id, 1U);
}

TEST(MavlinkRouterUdp, FiltersAndForeignSendersAreCountedDrops) {
  Rig rig(MsgIdFilter::block({CommandLong::kId}));
  rig.gcs.send(heartbeat(255, 190), rig.server);
  pump(*rig.router);
  rig.v1.next();
  rig.v2.next();

  rig.gcs.send(command_long(255, 190, 0, 0), rig.server);
  Peer intruder;
  intruder.send(heartbeat(200, 1), rig.server);                    // server endpoint is locked onto gcs
  intruder.send(heartbeat(201, 1), rig.ep("v1").local_address());  // client endpoint talks to v1 only
  rig.gcs.send(heartbeat(255, 190, 5), rig.server);                // marker
  pump(*rig.router, 4);

  auto f = rig.v2.next();
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].msgid(), Heartbeat::kId) << "the blocked COMMAND_LONG reached v2";
  EXPECT_EQ(decode<Heartbeat>(f[0])->custom_mode, 5U) << "a foreign sender's frame was forwarded";
  f = rig.v1.next();
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].msgid(), CommandLong::kId);
  f = rig.v1.next();
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(decode<Heartbeat>(f[0])->custom_mode, 5U);

  EXPECT_EQ(rig.ep("v2").stats().drop_filtered, 1U);
  EXPECT_EQ(rig.ep("gcs").stats().rx_foreign, 1U);
  EXPECT_EQ(rig.ep("v1").stats().rx_foreign, 1U);
  EXPECT_EQ(rig.ep("gcs").peer(), rig.gcs.address());
  EXPECT_EQ(rig.router->router().table().system(200), 0U);  // nothing learned from refused datagrams
  EXPECT_EQ(rig.ep("v1").stats().tx_frames, 3U);
  EXPECT_EQ(rig.ep("v1").stats().tx_bytes, heartbeat(255, 190).size * 2U + command_long(255, 190, 0, 0).size);
}

TEST(MavlinkRouterUdp, ServerRelocksAfterPeerTimeoutAndForgetsTheOldRoutes) {
  constexpr auto timeout = std::chrono::milliseconds(20);
  Rig rig({}, timeout);
  rig.gcs.send(heartbeat(255, 190), rig.server);
  pump(*rig.router);
  EXPECT_EQ(rig.router->router().table().system(255), endpoint_bit(0));
  // Waiting is the point here, not a measurement: the peer must have been silent at least `timeout`.
  std::this_thread::sleep_for(timeout * 3);
  Peer gcs2;
  gcs2.send(heartbeat(254, 190), rig.server);
  pump(*rig.router);
  EXPECT_EQ(rig.ep("gcs").peer(), gcs2.address());
  EXPECT_EQ(rig.ep("gcs").stats().peer_locks, 2U);
  EXPECT_EQ(rig.router->router().table().system(255), 0U);
  EXPECT_EQ(rig.router->router().table().system(254), endpoint_bit(0));

  rig.v1.send(heartbeat(1, 1), rig.ep("v1").local_address());
  pump(*rig.router);
  ASSERT_EQ(gcs2.next().size(), 1U);  // replies now go to the new peer
}

TEST(MavlinkRouterUdp, RefusesBadRouterConfigurations) {
  RouterConfig empty;
  EXPECT_THROW(UdpRouter{empty}, RouterError);
  Peer p;
  RouterConfig clash;
  clash.endpoints = {
      EndpointConfig{"a", EndpointMode::server, p.address(), false, {}, std::chrono::seconds(1)},
      EndpointConfig{"b", EndpointMode::client, loopback(9), false, {}, {}}};
  try {
    UdpRouter r(clash);
    FAIL() << "bound a port already in use";
  } catch (const RouterError& e) {
    EXPECT_NE(std::string(e.what()).find("endpoint 'a'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vdt::mavlink_router
