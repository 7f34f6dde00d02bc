// Byte-for-byte interop with node-mavlink (npm, pinned in package.json), both directions, signed frames
// included, for every message of our set. Requests and answers go through JSON files; the node side is
// interop.js in this folder.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mavlink_test_util.hpp"
#include "vdt/mavlink/mavlink.hpp"

namespace vdt::mavlink {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// ---- JSON form of a message: field name -> value; 64-bit integers as strings, char arrays as strings ----

template <class T>
json value_to_json(const T& v) {
  if constexpr (detail::ArrayTraits<T>::length > 0) {
    using E = typename detail::ArrayTraits<T>::element;
    if constexpr (std::is_same_v<E, char>) {
      const auto end = std::find(v.begin(), v.end(), '\0');
      return std::string(v.begin(), end);
    } else {
      json a = json::array();
      for (const auto& e : v) {
        a.push_back(value_to_json(e));
      }
      return a;
    }
  } else if constexpr (std::is_enum_v<T>) {
    return value_to_json(static_cast<std::underlying_type_t<T>>(v));
  } else if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::int64_t>) {
    return std::to_string(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    return static_cast<double>(v);
  } else {
    return static_cast<std::int64_t>(v);
  }
}

template <class T>
void value_from_json(const json& j, T& v) {
  if constexpr (detail::ArrayTraits<T>::length > 0) {
    using E = typename detail::ArrayTraits<T>::element;
    v = T{};
    if constexpr (std::is_same_v<E, char>) {
      const std::string s = j.get<std::string>();
      std::copy_n(s.begin(), std::min(s.size(), v.size()), v.begin());
    } else {
      for (std::size_t i = 0; i < v.size() && i < j.size(); ++i) {
        value_from_json(j[i], v[i]);
      }
    }
  } else if constexpr (std::is_enum_v<T>) {
    std::underlying_type_t<T> u{};
    value_from_json(j, u);
    v = static_cast<T>(u);
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    v = std::stoull(j.get<std::string>());
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    v = std::stoll(j.get<std::string>());
  } else if constexpr (std::is_floating_point_v<T>) {
    v = static_cast<T>(j.get<double>());
  } else {
    v = static_cast<T>(j.get<std::int64_t>());
  }
}

template <Message M>
json to_json(const M& m) {
  json j = json::object();
  std::apply(
      [&](const auto&... member) { ((j[std::string(member.name)] = value_to_json(m.*(member.ptr))), ...); },
      M::fields());
  return j;
}

template <Message M>
M from_json(const json& j) {
  M m{};
  std::apply(
      [&](const auto&... member) { (value_from_json(j.at(std::string(member.name)), m.*(member.ptr)), ...); },
      M::fields());
  return m;
}

std::string to_hex(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (const std::uint8_t b : bytes) {
    s += kDigits[b >> 4];
    s += kDigits[b & 0xF];
  }
  return s;
}

std::vector<std::uint8_t> from_hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(s.substr(i, 2), nullptr, 16)));
  }
  return out;
}

// ---- running the node side ----

fs::path work_dir() {
  const fs::path dir = fs::path(VDT_BINARY_DIR) / "tests" / "mavlink_interop";
  fs::create_directories(dir);
  return dir;
}

json run_node(const std::string& command, const json& request) {
  const fs::path dir = work_dir();
  const fs::path req = dir / (command + "_request.json");
  const fs::path ans = dir / (command + "_answer.json");
  std::ofstream(req) << request.dump();
  fs::remove(ans);
  const std::string cmd = std::string("\"") + VDT_NODE_EXECUTABLE + "\" \"" + VDT_INTEROP_DIR +
                          "/interop.js\" " + command + " \"" + req.string() + "\" \"" + ans.string() + "\"";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    ADD_FAILURE() << "node side failed (" << rc << "): " << cmd;
    return json{};
  }
  std::ifstream in(ans);
  return json::parse(in);
}

// node-mavlink truncates an all-zero payload to length 0 where we keep 1 byte (both are legal to send and
// both must be accepted). This is the v2 frame it sends for `msg`: our serializer given an empty payload.
template <Message M>
std::vector<std::uint8_t> as_node_would_send(const M& msg, const FrameHeader& header, Signer* signer) {
  std::array<std::uint8_t, kMaxPayloadLen> buf{};
  const std::size_t n = encode_payload(msg, buf);
  std::span<const std::uint8_t> payload(buf.data(), n);
  if (truncated_length(payload) == 1 && buf[0] == 0) {
    payload = payload.first(0);
  }
  Frame f;
  serialize_v2(header, M::kId, kLayout<M>.crc_extra, payload, signer, f);
  return {f.bytes().begin(), f.bytes().end()};
}

// A signer that signs exactly one frame with timestamp `ts`.
Signer one_shot_signer(const SigningKey& key, std::uint8_t link_id, std::uint64_t ts) {
  return Signer(
      key, link_id, [ts] { return unix_us_from_signing_timestamp(ts); }, ts - 1);
}

const SigningKey& interop_key() {
  static const SigningKey key = SigningKey::from_passphrase("vdt-interop-key");
  return key;
}

// ---- the message set as node-mavlink knows it ----

std::vector<std::uint32_t> our_ids() {
  std::vector<std::uint32_t> ids;
  for (const MessageInfo& m : kCommonMessageInfos) {
    ids.push_back(m.id);
  }
  return ids;
}

TEST(MavlinkInterop, NodeMavlinkKnowsEveryMessageWithTheSameLayout) {
  const json answer = run_node("describe", json{{"ids", our_ids()}});
  ASSERT_TRUE(answer.contains("messages"));
  std::vector<std::string> missing;
  for (const json& m : answer["messages"]) {
    const auto id = m["id"].get<std::uint32_t>();
    const MessageInfo* info = kCommonMessages.find(id);
    ASSERT_NE(info, nullptr);
    if (!m["found"].get<bool>()) {
      missing.emplace_back(info->name);
      continue;
    }
    SCOPED_TRACE(std::string(info->name));
    EXPECT_EQ(m["name"].get<std::string>(), info->name);
    EXPECT_EQ(m["crc_extra"].get<int>(), info->crc_extra);
    EXPECT_EQ(m["magic_table"].get<int>(), info->crc_extra);
    EXPECT_EQ(m["max_length"].get<int>(), info->max_length);
    for_each_message(CommonMessages{}, [&](auto tag) {
      using M = decltype(tag);
      if (M::kId != id) {
        return;
      }
      const auto& layout = kLayout<M>;
      ASSERT_EQ(m["fields"].size(), layout.fields.size());
      std::size_t k = 0;
      for (const json& f : m["fields"]) {  // node lists fields in wire order
        const std::size_t index = layout.wire_order[k++];
        const FieldDef& ours = layout.fields[index];
        EXPECT_EQ(f["name"].get<std::string>(), ours.name);
        EXPECT_EQ(f["offset"].get<int>(), layout.offset[index]) << ours.name;
        std::string type = f["type"].get<std::string>();
        if (type == "uint8_t_mavlink_version") {
          type = "uint8_t";
        }
        EXPECT_EQ(type, type_name(ours.type)) << ours.name;
        EXPECT_EQ(f["array_length"].get<int>(), ours.array_length) << ours.name;
        EXPECT_EQ(f["extension"].get<bool>(), ours.extension) << ours.name;
      }
    });
  }
  // All 22 are in node-mavlink's common/minimal set (mavlink-mappings 1.0.21-20250824-1).
  EXPECT_TRUE(missing.empty()) << "not in node-mavlink: " << ::testing::PrintToString(missing);
}

#define VDT_ENUM_CASE(group, type, value) \
  { group, #value, static_cast<std::int64_t>(type::value) }
#define VDT_CONST_CASE(group, ns, value) \
  { group, #value, static_cast<std::int64_t>(ns::value) }

struct EnumCase {
  std::string group;
  std::string name;
  std::int64_t value;
};

TEST(MavlinkInterop, EnumerationsMatchNodeMavlink) {
  const std::vector<EnumCase> cases{
      VDT_ENUM_CASE("MavFrame", MavFrame, global),
      VDT_ENUM_CASE("MavFrame", MavFrame, local_ned),
      VDT_ENUM_CASE("MavFrame", MavFrame, mission),
      VDT_ENUM_CASE("MavFrame", MavFrame, global_relative_alt),
      VDT_ENUM_CASE("MavFrame", MavFrame, local_enu),
      VDT_ENUM_CASE("MavFrame", MavFrame, global_int),
      VDT_ENUM_CASE("MavFrame", MavFrame, global_relative_alt_int),
      VDT_ENUM_CASE("MavFrame", MavFrame, local_offset_ned),
      VDT_ENUM_CASE("MavFrame", MavFrame, body_ned),
      VDT_ENUM_CASE("MavFrame", MavFrame, body_offset_ned),
      VDT_ENUM_CASE("MavFrame", MavFrame, global_terrain_alt),
      VDT_ENUM_CASE("MavFrame", MavFrame, global_terrain_alt_int),
      VDT_ENUM_CASE("MavFrame", MavFrame, body_frd),
      VDT_ENUM_CASE("MavFrame", MavFrame, local_frd),
      VDT_ENUM_CASE("MavFrame", MavFrame, local_flu),
      VDT_CONST_CASE("MavModeFlag", mode_flag, custom_mode_enabled),
      VDT_CONST_CASE("MavModeFlag", mode_flag, test_enabled),
      VDT_CONST_CASE("MavModeFlag", mode_flag, auto_enabled),
      VDT_CONST_CASE("MavModeFlag", mode_flag, guided_enabled),
      VDT_CONST_CASE("MavModeFlag", mode_flag, stabilize_enabled),
      VDT_CONST_CASE("MavModeFlag", mode_flag, hil_enabled),
      VDT_CONST_CASE("MavModeFlag", mode_flag, manual_input_enabled),
      VDT_CONST_CASE("MavModeFlag", mode_flag, safety_armed),
      VDT_ENUM_CASE("MavCmd", MavCmd, nav_waypoint),
      VDT_ENUM_CASE("MavCmd", MavCmd, nav_return_to_launch),
      VDT_ENUM_CASE("MavCmd", MavCmd, nav_land),
      VDT_ENUM_CASE("MavCmd", MavCmd, nav_takeoff),
      VDT_ENUM_CASE("MavCmd", MavCmd, nav_vtol_takeoff),
      VDT_ENUM_CASE("MavCmd", MavCmd, nav_vtol_land),
      VDT_ENUM_CASE("MavCmd", MavCmd, do_set_mode),
      VDT_ENUM_CASE("MavCmd", MavCmd, do_change_speed),
      VDT_ENUM_CASE("MavCmd", MavCmd, do_reposition),
      VDT_ENUM_CASE("MavCmd", MavCmd, mission_start),
      VDT_ENUM_CASE("MavCmd", MavCmd, component_arm_disarm),
      VDT_ENUM_CASE("MavCmd", MavCmd, set_message_interval),
      VDT_ENUM_CASE("MavCmd", MavCmd, request_message),
      VDT_ENUM_CASE("MavCmd", MavCmd, request_autopilot_capabilities),
      VDT_ENUM_CASE("MavCmd", MavCmd, do_vtol_transition),
      VDT_ENUM_CASE("MavResult", MavResult, accepted),
      VDT_ENUM_CASE("MavResult", MavResult, temporarily_rejected),
      VDT_ENUM_CASE("MavResult", MavResult, denied),
      VDT_ENUM_CASE("MavResult", MavResult, unsupported),
      VDT_ENUM_CASE("MavResult", MavResult, failed),
      VDT_ENUM_CASE("MavResult", MavResult, in_progress),
      VDT_ENUM_CASE("MavResult", MavResult, cancelled),
      VDT_ENUM_CASE("MavType", MavType, generic),
      VDT_ENUM_CASE("MavType", MavType, fixed_wing),
      VDT_ENUM_CASE("MavType", MavType, quadrotor),
      VDT_ENUM_CASE("MavType", MavType, gcs),
      VDT_ENUM_CASE("MavType", MavType, onboard_controller),
      VDT_ENUM_CASE("MavType", MavType, vtol_tailsitter_duorotor),
      VDT_ENUM_CASE("MavType", MavType, vtol_tailsitter_quadrotor),
      VDT_ENUM_CASE("MavType", MavType, vtol_tiltrotor),
      VDT_ENUM_CASE("MavType", MavType, vtol_fixedrotor),
      VDT_ENUM_CASE("MavType", MavType, vtol_tailsitter),
      VDT_ENUM_CASE("MavAutopilot", MavAutopilot, generic),
      VDT_ENUM_CASE("MavAutopilot", MavAutopilot, invalid),
      VDT_ENUM_CASE("MavAutopilot", MavAutopilot, px4),
      VDT_ENUM_CASE("MavState", MavState, uninit),
      VDT_ENUM_CASE("MavState", MavState, boot),
      VDT_ENUM_CASE("MavState", MavState, calibrating),
      VDT_ENUM_CASE("MavState", MavState, standby),
      VDT_ENUM_CASE("MavState", MavState, active),
      VDT_ENUM_CASE("MavState", MavState, critical),
      VDT_ENUM_CASE("MavState", MavState, emergency),
      VDT_ENUM_CASE("MavState", MavState, poweroff),
      VDT_ENUM_CASE("MavState", MavState, flight_termination),
      VDT_ENUM_CASE("MavLandedState", MavLandedState, undefined),
      VDT_ENUM_CASE("MavLandedState", MavLandedState, on_ground),
      VDT_ENUM_CASE("MavLandedState", MavLandedState, in_air),
      VDT_ENUM_CASE("MavLandedState", MavLandedState, takeoff),
      VDT_ENUM_CASE("MavLandedState", MavLandedState, landing),
      VDT_ENUM_CASE("MavVtolState", MavVtolState, undefined),
      VDT_ENUM_CASE("MavVtolState", MavVtolState, transition_to_fw),
      VDT_ENUM_CASE("MavVtolState", MavVtolState, transition_to_mc),
      VDT_ENUM_CASE("MavVtolState", MavVtolState, mc),
      VDT_ENUM_CASE("MavVtolState", MavVtolState, fw),
      VDT_ENUM_CASE("MavComponent", MavComponent, all),
      VDT_ENUM_CASE("MavComponent", MavComponent, autopilot1),
      VDT_ENUM_CASE("MavComponent", MavComponent, missionplanner),
      VDT_ENUM_CASE("MavComponent", MavComponent, onboard_computer),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, x_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, y_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, z_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, vx_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, vy_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, vz_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, ax_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, ay_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, az_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, force_set),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, yaw_ignore),
      VDT_CONST_CASE("PositionTargetTypemask", typemask, yaw_rate_ignore),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, emergency),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, alert),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, critical),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, error),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, warning),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, notice),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, info),
      VDT_ENUM_CASE("MavSeverity", MavSeverity, debug),
  };
  const json answer = run_node("describe", json{{"ids", json::array()}});
  const json& enums = answer.at("enums");
  for (const EnumCase& c : cases) {
    std::string key = c.name;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char ch) { return std::toupper(ch); });
    ASSERT_TRUE(enums.contains(c.group)) << c.group;
    ASSERT_TRUE(enums[c.group].contains(key)) << c.group << "." << key;
    EXPECT_EQ(enums[c.group][key].get<std::int64_t>(), c.value) << c.group << "." << key;
  }
}

// ---- frames in both directions ----

struct Sample {
  Frame frame;  // what we sent
  json fields;  // the values the receiver must decode
  std::uint32_t id;
  std::vector<std::uint8_t> node_bytes;  // what node-mavlink sends for the same message (v2)
};

constexpr int kPerMessage = 12;

// Seeded random messages of every type; every third frame signed, v1 for some ids <= 255.
std::vector<Sample> our_frames(std::uint64_t seed, std::uint64_t base_ts) {
  std::mt19937_64 rng(seed);
  std::vector<Sample> out;
  std::uint64_t ts = base_ts;
  int n = 0;
  for_each_message(CommonMessages{}, [&](auto tag) {
    using M = decltype(tag);
    for (int i = 0; i < kPerMessage; ++i, ++n) {
      M msg = test::random_message<M>(rng);
      if (i == 0) {
        msg = M{};  // defaults, often all-zero payloads: the truncation corner
        if constexpr (std::is_same_v<M, Heartbeat>) {
          msg.mavlink_version = 0;
        }
      }
      const FrameHeader header{static_cast<std::uint8_t>(n), static_cast<std::uint8_t>(1 + n % 250),
                               static_cast<std::uint8_t>(1 + (n * 7) % 250), 0};
      Sample s{Frame{}, json{}, M::kId, {}};
      if (i % 4 == 3 && M::kId <= 255) {
        s.frame = encode_frame_v1(msg, header);
        std::array<std::uint8_t, kMaxPayloadLen> buf{};
        encode_payload(msg, buf);
        s.fields = to_json(decode_payload<M>(std::span(buf.data(), kLayout<M>.base_length)));
      } else if (i % 3 == 1) {
        ++ts;
        Signer signer = one_shot_signer(interop_key(), static_cast<std::uint8_t>(i), ts);
        s.frame = encode_frame(msg, header, &signer);
        Signer again = one_shot_signer(interop_key(), static_cast<std::uint8_t>(i), ts);
        s.node_bytes = as_node_would_send(msg, header, &again);
        s.fields = to_json(msg);
      } else {
        s.frame = encode_frame(msg, header);
        s.node_bytes = as_node_would_send(msg, header, nullptr);
        s.fields = to_json(msg);
      }
      out.push_back(std::move(s));
    }
  });
  return out;
}

TEST(MavlinkInterop, OurEncoderTheirDecoder) {
  const auto samples = our_frames(99, 400'000'000'000ULL);
  json request{{"key", to_hex(interop_key().bytes())}, {"frames", json::array()}};
  for (const Sample& s : samples) {
    request["frames"].push_back(to_hex(s.frame.bytes()));
  }
  const json answer = run_node("decode", request);
  ASSERT_TRUE(answer.contains("packets"));
  EXPECT_EQ(answer["valid"].get<std::size_t>(), samples.size());
  EXPECT_EQ(answer["invalid"].get<int>(), 0);
  EXPECT_EQ(answer["unknown"].get<int>(), 0);
  ASSERT_EQ(answer["packets"].size(), samples.size());
  std::size_t signed_count = 0;
  std::size_t v1_count = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const json& p = answer["packets"][i];
    SCOPED_TRACE(std::string(kCommonMessages.find(s.id)->name) + " #" + std::to_string(i));
    EXPECT_EQ(p["msgid"].get<std::uint32_t>(), s.id);
    EXPECT_EQ(p["seq"].get<int>(), s.frame.seq());
    EXPECT_EQ(p["sysid"].get<int>(), s.frame.sysid());
    EXPECT_EQ(p["compid"].get<int>(), s.frame.compid());
    EXPECT_EQ(p["signed"].get<bool>(), s.frame.is_signed());
    if (s.frame.is_signed()) {
      ++signed_count;
      EXPECT_TRUE(p["signature_ok"].get<bool>());
      EXPECT_EQ(p["link_id"].get<int>(), s.frame.link_id());
      EXPECT_EQ(p["timestamp"].get<std::uint64_t>(), s.frame.signing_timestamp());
    }
    EXPECT_EQ(p["fields"], s.fields);
    const MessageInfo* info = kCommonMessages.find(s.id);
    if (s.frame.is_v1()) {
      ++v1_count;
      // node-mavlink sends the full length in v1 as well; only messages without extensions compare bytes.
      if (info->base_length == info->max_length) {
        EXPECT_EQ(p["reencoded"].get<std::string>(), to_hex(s.frame.bytes()));
      }
    } else {
      EXPECT_EQ(from_hex(p["reencoded"].get<std::string>()), s.node_bytes);
      if (s.node_bytes.size() == s.frame.size) {  // all but the all-zero payloads: identical to ours
        EXPECT_TRUE(std::ranges::equal(s.node_bytes, s.frame.bytes()));
      }
    }
  }
  EXPECT_GT(signed_count, 40U);
  EXPECT_GT(v1_count, 10U);
}

TEST(MavlinkInterop, TheirEncoderOurDecoder) {
  // Values chosen here, encoded by node-mavlink, parsed and decoded by us, and compared with our own
  // encoding.
  std::mt19937_64 rng(1234);
  const std::uint64_t base_ts = 500'000'000'000ULL;
  json request{{"key", to_hex(interop_key().bytes())}, {"messages", json::array()}};
  struct Expected {
    std::uint32_t id;
    json fields;
    FrameHeader header;
    int version;
    std::optional<std::uint64_t> ts;
    std::uint8_t link_id;
  };
  std::vector<Expected> expected;
  std::uint64_t ts = base_ts;
  int n = 0;
  for_each_message(CommonMessages{}, [&](auto tag) {
    using M = decltype(tag);
    for (int i = 0; i < kPerMessage; ++i, ++n) {
      const M msg = i == 0 ? M{} : test::random_message<M>(rng);
      Expected e{M::kId, to_json(msg),
                 // Few sources and links, so the signed streams fit the verifier's 16-entry table.
                 FrameHeader{static_cast<std::uint8_t>(n), static_cast<std::uint8_t>(1 + n % 3),
                             static_cast<std::uint8_t>(1 + n % 2), 0},
                 (i % 4 == 2 && M::kId <= 255) ? 1 : 2, std::nullopt, static_cast<std::uint8_t>(i % 2)};
      json m{{"msgid", M::kId},         {"fields", e.fields},        {"seq", e.header.seq},
             {"sysid", e.header.sysid}, {"compid", e.header.compid}, {"version", e.version},
             {"sign", nullptr}};
      if (e.version == 2 && i % 2 == 1) {
        e.ts = ++ts;
        m["sign"] = json{{"link_id", e.link_id}, {"timestamp", *e.ts}};
      }
      request["messages"].push_back(m);
      expected.push_back(std::move(e));
    }
  });
  const json answer = run_node("encode", request);
  ASSERT_TRUE(answer.contains("frames"));
  ASSERT_EQ(answer["frames"].size(), expected.size());

  // One byte stream, as a serial link would carry it; the verifier checks every signed frame.
  std::vector<std::uint8_t> stream;
  for (const json& h : answer["frames"]) {
    const auto bytes = from_hex(h.get<std::string>());
    stream.insert(stream.end(), bytes.begin(), bytes.end());
  }
  SigningPolicy policy;
  policy.require_signed = false;
  StreamParser parser(ParserConfig{}, SignatureVerifier(interop_key(), policy, [base_ts] {
                        return unix_us_from_signing_timestamp(base_ts);
                      }));
  const auto frames = test::parse_all(parser, stream);
  EXPECT_EQ(parser.stats().errors(), 0U) << to_string(parser.stats());
  ASSERT_EQ(frames.size(), expected.size());
  std::size_t zero_length = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const Expected& e = expected[i];
    SCOPED_TRACE(std::string(kCommonMessages.find(e.id)->name) + " #" + std::to_string(i));
    EXPECT_EQ(f.msgid(), e.id);
    EXPECT_EQ(f.seq(), e.header.seq);
    EXPECT_EQ(f.sysid(), e.header.sysid);
    EXPECT_EQ(f.compid(), e.header.compid);
    EXPECT_EQ(f.is_v1(), e.version == 1);
    EXPECT_EQ(f.is_signed(), e.ts.has_value());
    EXPECT_EQ(f.signature_checked, e.ts.has_value());
    EXPECT_TRUE(f.crc_checked);
    if (f.payload_length() == 0) {
      ++zero_length;
    }
    for_each_message(CommonMessages{}, [&](auto tag) {
      using M = decltype(tag);
      if (M::kId != e.id) {
        return;
      }
      const auto decoded = decode<M>(f);
      ASSERT_TRUE(decoded.has_value());
      EXPECT_EQ(to_json(*decoded), e.fields);
      const M original = from_json<M>(e.fields);
      EXPECT_EQ(*decoded, original);
      if (e.version == 2) {
        std::optional<Signer> signer;
        if (e.ts) {
          signer.emplace(one_shot_signer(interop_key(), e.link_id, *e.ts));
        }
        EXPECT_EQ(std::vector<std::uint8_t>(f.bytes().begin(), f.bytes().end()),
                  as_node_would_send(original, e.header, signer ? &*signer : nullptr));
      }
    });
  }
  // node-mavlink sends length 0 for all-zero payloads; we must have parsed some.
  EXPECT_GT(zero_length, 0U);
}

}  // namespace
}  // namespace vdt::mavlink
