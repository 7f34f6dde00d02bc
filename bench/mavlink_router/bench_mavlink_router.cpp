// Forwarding cost of vdt::mavlink_router on 127.0.0.1: one-way latency (p50/p99) of a 65-byte
// SET_POSITION_TARGET_LOCAL_NED sent at 1 kHz through the router (server endpoint in, client endpoint out,
// router loop on its own thread), beside a direct socket-to-socket send of the same bytes measured in the
// same run (interleaved sample by sample, so both see the same machine load); then the most frames per
// second each path carries with a bounded number in flight. Prints each figure with the baseline and the
// ratio.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <stop_token>
#include <thread>
#include <vector>

#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_router.hpp"

namespace {

using namespace vdt::mavlink;
using namespace vdt::mavlink_router;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kLatencySamples = 4000;  // per path, at 1 kHz overall
constexpr std::size_t kThroughputFrames = 200000;
constexpr std::size_t kWindow = 32;  // frames in flight: below the socket buffers, so none is dropped

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  return v[i];
}

struct Path {
  const char* name;
  Ipv4Address to;
};

// Sends `frame` to path.to from `tx` and waits until `rx` has it; the one-way time in microseconds, or a
// negative number if it was lost.
double one_way(UdpSocket& tx, UdpSocket& rx, const Frame& frame, const Ipv4Address& to,
               std::array<std::uint8_t, 2048>& buf) {
  const auto t0 = Clock::now();
  if (tx.send_to(frame.bytes(), to).status != IoStatus::done) {
    return -1.0;
  }
  if (!rx.wait_readable(1000ms) || rx.receive(buf).status != IoStatus::done) {
    return -1.0;
  }
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// Frames per second through `to` into `rx` with at most kWindow in flight; lost frames are counted.
double throughput(UdpSocket& tx, UdpSocket& rx, const Frame& frame, const Ipv4Address& to, std::size_t& lost,
                  std::array<std::uint8_t, 2048>& buf) {
  std::size_t sent = 0;
  std::size_t received = 0;
  lost = 0;
  const auto t0 = Clock::now();
  while (received + lost < kThroughputFrames) {
    while (sent < kThroughputFrames && sent - received - lost < kWindow) {
      if (tx.send_to(frame.bytes(), to).status == IoStatus::done) {
        ++sent;
      }
    }
    if (!rx.wait_readable(200ms)) {
      lost = sent - received;  // nothing more is coming
      if (sent == kThroughputFrames) {
        break;
      }
      continue;
    }
    while (rx.receive(buf).status == IoStatus::done) {
      ++received;
    }
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  return static_cast<double>(received) / s;
}

}  // namespace

int main() {
  UdpSocket gcs(loopback(0));      // the sender: a ground bridge streaming setpoints
  UdpSocket vehicle(loopback(0));  // the receiver
  RouterConfig config;
  config.endpoints = {
      EndpointConfig{"in", EndpointMode::server, loopback(0), false, {}, std::chrono::seconds(60)},
      EndpointConfig{"out", EndpointMode::client, vehicle.local_address(), false, {}, {}}};
  UdpRouter router(config);
  const Ipv4Address router_in = router.endpoint("in").local_address();
  const Ipv4Address router_out = router.endpoint("out").local_address();

  std::jthread loop([&router](const std::stop_token& stop) {
    while (!stop.stop_requested()) {
      router.poll(20ms);
    }
  });

  std::array<std::uint8_t, 2048> buf{};
  // The vehicle announces itself (so the setpoints are routed by target) and the sender locks the server
  // endpoint onto itself.
  Sender vehicle_tx(1, 1);
  const Frame hb = vehicle_tx.encode(Heartbeat{});
  vehicle.send_to(hb.bytes(), router_out);
  Sender gcs_tx(255, 190);
  SetPositionTargetLocalNed sp;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = MavFrame::local_ned;
  sp.type_mask = typemask::velocity_yaw;
  sp.vx = 1.0F;
  sp.yaw = 0.5F;
  Frame frame = gcs_tx.encode(sp);
  for (int i = 0; i < 200; ++i) {  // warm-up of both paths
    one_way(gcs, vehicle, frame, router_in, buf);
    one_way(gcs, vehicle, frame, vehicle.local_address(), buf);
  }

  const Path paths[2] = {{"direct UDP (baseline)", vehicle.local_address()},
                         {"through mavlink-router", router_in}};
  std::vector<double> lat[2];
  int lost[2] = {0, 0};
  const auto start = Clock::now();
  for (int i = 0; i < 2 * kLatencySamples; ++i) {
    std::this_thread::sleep_until(start + std::chrono::microseconds(500) * i);  // 1 kHz per path
    const int p = i % 2;
    gcs_tx.encode(sp, frame);
    const double us = one_way(gcs, vehicle, frame, paths[p].to, buf);
    if (us < 0) {
      ++lost[p];
    } else {
      lat[p].push_back(us);
    }
  }

  std::printf("mavlink-router forwarding of SET_POSITION_TARGET_LOCAL_NED (%u bytes) on 127.0.0.1\n",
              static_cast<unsigned>(frame.size));
  std::printf("latency, %d samples per path at 1 kHz, interleaved:\n", kLatencySamples);
  std::printf("  %-24s %9s %9s %9s %6s\n", "path", "p50 us", "p99 us", "max us", "lost");
  for (int p = 0; p < 2; ++p) {
    std::printf("  %-24s %9.1f %9.1f %9.1f %6d\n", paths[p].name, percentile(lat[p], 0.5),
                percentile(lat[p], 0.99), percentile(lat[p], 1.0), lost[p]);
  }
  std::printf("  %-24s %9.2f %9.2f\n", "ratio router/direct",
              percentile(lat[1], 0.5) / percentile(lat[0], 0.5),
              percentile(lat[1], 0.99) / percentile(lat[0], 0.99));

  std::size_t lost_direct = 0;
  std::size_t lost_router = 0;
  const double direct = throughput(gcs, vehicle, frame, vehicle.local_address(), lost_direct, buf);
  const double routed = throughput(gcs, vehicle, frame, router_in, lost_router, buf);
  std::printf("throughput, %zu frames, at most %zu in flight:\n", kThroughputFrames, kWindow);
  std::printf("  %-24s %12.0f frames/s  lost %zu\n", paths[0].name, direct, lost_direct);
  std::printf("  %-24s %12.0f frames/s  lost %zu\n", paths[1].name, routed, lost_router);
  std::printf("  %-24s %12.2f\n", "ratio router/direct", routed / direct);
  loop.request_stop();
  loop.join();
  const auto& st = router.endpoint("out").stats();
  std::printf("router: %s\n", to_string(router.router().stats()).c_str());
  std::printf("out endpoint: %s\n", to_string(st).c_str());
  return 0;
}
