#pragma once

// Frames for the router tests, built with vdt::mavlink's Sender and passed through a router-mode parser, so
// that crc_checked is what a real endpoint would deliver.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/endpoint.hpp"

namespace vdt::mavlink_router::test {

using namespace vdt::mavlink;

// Every frame a router-mode parser delivers from `bytes` taken as one datagram.
inline std::vector<Frame> parse_all(std::span<const std::uint8_t> bytes) {
  StreamParser p(router_parser_config());
  std::vector<Frame> out;
  p.feed_datagram(bytes, [&](const Frame& f) { out.push_back(f); });
  return out;
}

inline Frame parsed(const Frame& f) {
  auto frames = parse_all(f.bytes());
  EXPECT_EQ(frames.size(), 1U);
  return frames.empty() ? Frame{} : frames.front();
}

inline Frame heartbeat(std::uint8_t sys, std::uint8_t comp, std::uint32_t custom_mode = 0) {
  Sender s(sys, comp);
  Heartbeat hb;
  hb.type = MavType::gcs;
  hb.custom_mode = custom_mode;
  return parsed(s.encode(hb));
}

inline Frame command_long(std::uint8_t sys, std::uint8_t comp, std::uint8_t target_sys,
                          std::uint8_t target_comp) {
  Sender s(sys, comp);
  CommandLong c;
  c.target_system = target_sys;
  c.target_component = target_comp;
  c.command = MavCmd::component_arm_disarm;
  c.param1 = 1.0F;
  return parsed(s.encode(c));
}

inline Frame setpoint(std::uint8_t sys, std::uint8_t comp, std::uint8_t target_sys, std::uint8_t target_comp,
                      float vx = 1.0F) {
  Sender s(sys, comp);
  SetPositionTargetLocalNed sp;
  sp.target_system = target_sys;
  sp.target_component = target_comp;
  sp.coordinate_frame = MavFrame::local_ned;
  sp.type_mask = typemask::velocity_yaw;
  sp.vx = vx;
  return parsed(s.encode(sp));
}

// A frame of an id outside the common set: the parser cannot check its CRC and delivers it unchecked.
inline Frame unknown_id_frame(std::uint8_t sys, std::uint8_t comp, std::uint32_t msgid = 42000) {
  Sender s(sys, comp);
  const std::array<std::uint8_t, 4> payload{1, 2, 3, 4};
  Frame f;
  s.encode_raw(msgid, 77, payload, f);
  return parsed(f);
}

}  // namespace vdt::mavlink_router::test
