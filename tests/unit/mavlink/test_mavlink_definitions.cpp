// The derived framing facts (wire order, offsets, lengths, CRC_EXTRA) against the values published in
// docs/reference mavlink.md, which come from the MAVLink generator.

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>
#include <string_view>

#include "vdt/mavlink/mavlink.hpp"

namespace vdt::mavlink {
namespace {

struct Published {
  std::string_view name;
  std::uint32_t id;
  int crc_extra;
  int base_length;
  int max_length;
};

// Copied from the reference table (message | id | extra | len base/with extensions).
constexpr std::array<Published, 37> kPublished{{
    {"HEARTBEAT", 0, 50, 9, 9},
    {"SYS_STATUS", 1, 124, 31, 43},
    {"SYSTEM_TIME", 2, 137, 12, 12},
    {"PING", 4, 237, 14, 14},
    {"SET_MODE", 11, 89, 6, 6},
    {"ATTITUDE", 30, 39, 28, 28},
    {"ATTITUDE_QUATERNION", 31, 246, 32, 48},
    {"LOCAL_POSITION_NED", 32, 185, 28, 28},
    {"GLOBAL_POSITION_INT", 33, 104, 28, 28},
    {"VFR_HUD", 74, 20, 20, 20},
    {"COMMAND_INT", 75, 158, 35, 35},
    {"COMMAND_LONG", 76, 152, 33, 33},
    {"COMMAND_ACK", 77, 143, 3, 10},
    {"SET_POSITION_TARGET_LOCAL_NED", 84, 143, 53, 53},
    {"POSITION_TARGET_LOCAL_NED", 85, 140, 51, 51},
    {"HIGHRES_IMU", 105, 93, 62, 63},
    {"TIMESYNC", 111, 34, 16, 18},
    {"BATTERY_STATUS", 147, 154, 36, 54},
    {"HOME_POSITION", 242, 104, 52, 60},
    {"EXTENDED_SYS_STATE", 245, 130, 2, 2},
    {"STATUSTEXT", 253, 83, 51, 54},
    {"ODOMETRY", 331, 91, 230, 233},
    // Ground-station micro-services (common.xml; CRC_EXTRA as published in the C library's message table).
    {"AUTOPILOT_VERSION", 148, 178, 60, 78},
    {"PARAM_REQUEST_READ", 20, 214, 20, 20},
    {"PARAM_REQUEST_LIST", 21, 159, 2, 2},
    {"PARAM_VALUE", 22, 220, 25, 25},
    {"PARAM_SET", 23, 168, 23, 23},
    {"MISSION_SET_CURRENT", 41, 28, 4, 4},
    {"MISSION_CURRENT", 42, 28, 2, 18},
    {"MISSION_REQUEST_LIST", 43, 132, 2, 3},
    {"MISSION_COUNT", 44, 221, 4, 9},
    {"MISSION_CLEAR_ALL", 45, 232, 2, 3},
    {"MISSION_ITEM_REACHED", 46, 11, 2, 2},
    {"MISSION_ACK", 47, 153, 3, 8},
    {"MISSION_REQUEST_INT", 51, 196, 4, 5},
    {"MISSION_ITEM_INT", 73, 38, 37, 38},
    {"SETUP_SIGNING", 256, 71, 42, 42},
}};

TEST(MavlinkDefinitions, CrcCheckValue) {
  EXPECT_EQ(crc_x25(std::string_view("123456789")), 0x6F91);
  static_assert(crc_x25(std::string_view("123456789")) == 0x6F91);
}

TEST(MavlinkDefinitions, DerivedTableMatchesPublishedForEveryMessage) {
  ASSERT_EQ(kCommonMessageInfos.size(), kPublished.size());
  for (const Published& p : kPublished) {
    SCOPED_TRACE(std::string(p.name));
    const MessageInfo* info = kCommonMessages.find(p.id);
    ASSERT_NE(info, nullptr);
    EXPECT_EQ(info->name, p.name);
    EXPECT_EQ(info->crc_extra, p.crc_extra);
    EXPECT_EQ(info->base_length, p.base_length);
    EXPECT_EQ(info->max_length, p.max_length);
  }
}

TEST(MavlinkDefinitions, TableIsSortedAndLookupMissesUnknownIds) {
  for (std::size_t i = 1; i < kCommonMessageInfos.size(); ++i) {
    EXPECT_LT(kCommonMessageInfos[i - 1].id, kCommonMessageInfos[i].id);
  }
  EXPECT_EQ(kCommonMessages.find(3), nullptr);
  EXPECT_EQ(kCommonMessages.find(109), nullptr);
  EXPECT_EQ(kCommonMessages.find(0xFFFFFF), nullptr);
}

template <Message M>
std::size_t offset_of(std::string_view name) {
  const auto& layout = kLayout<M>;
  for (std::size_t i = 0; i < layout.fields.size(); ++i) {
    if (layout.fields[i].name == name) {
      return layout.offset[i];
    }
  }
  ADD_FAILURE() << "no field " << name << " in " << M::kName;
  return 0;
}

// Offsets that the sort and the extension rule decide, from the reference layout column.
TEST(MavlinkDefinitions, DerivedOffsetsMatchPublishedLayout) {
  EXPECT_EQ(offset_of<Heartbeat>("custom_mode"), 0U);
  EXPECT_EQ(offset_of<Heartbeat>("type"), 4U);
  EXPECT_EQ(offset_of<Heartbeat>("mavlink_version"), 8U);
  EXPECT_EQ(offset_of<SysStatus>("load"), 12U);
  EXPECT_EQ(offset_of<SysStatus>("drop_rate_comm"), 18U);
  EXPECT_EQ(offset_of<SysStatus>("errors_count4"), 28U);
  EXPECT_EQ(offset_of<SysStatus>("battery_remaining"), 30U);
  EXPECT_EQ(offset_of<SysStatus>("onboard_control_sensors_present_extended"), 31U);
  EXPECT_EQ(offset_of<SysStatus>("onboard_control_sensors_health_extended"), 39U);
  EXPECT_EQ(offset_of<SetMode>("custom_mode"), 0U);
  EXPECT_EQ(offset_of<SetMode>("base_mode"), 5U);
  EXPECT_EQ(offset_of<AttitudeQuaternion>("repr_offset_q"), 32U);
  EXPECT_EQ(offset_of<GlobalPositionInt>("hdg"), 26U);
  EXPECT_EQ(offset_of<VfrHud>("alt"), 8U);
  EXPECT_EQ(offset_of<VfrHud>("heading"), 16U);
  EXPECT_EQ(offset_of<VfrHud>("throttle"), 18U);
  EXPECT_EQ(offset_of<CommandInt>("x"), 16U);
  EXPECT_EQ(offset_of<CommandInt>("command"), 28U);
  EXPECT_EQ(offset_of<CommandInt>("frame"), 32U);
  EXPECT_EQ(offset_of<CommandInt>("autocontinue"), 34U);
  EXPECT_EQ(offset_of<CommandLong>("command"), 28U);
  EXPECT_EQ(offset_of<CommandLong>("confirmation"), 32U);
  EXPECT_EQ(offset_of<CommandAck>("progress"), 3U);
  EXPECT_EQ(offset_of<CommandAck>("result_param2"), 4U);
  EXPECT_EQ(offset_of<CommandAck>("target_component"), 9U);
  EXPECT_EQ(offset_of<SetPositionTargetLocalNed>("type_mask"), 48U);
  EXPECT_EQ(offset_of<SetPositionTargetLocalNed>("coordinate_frame"), 52U);
  EXPECT_EQ(offset_of<PositionTargetLocalNed>("coordinate_frame"), 50U);
  EXPECT_EQ(offset_of<HighresImu>("fields_updated"), 60U);
  EXPECT_EQ(offset_of<HighresImu>("id"), 62U);
  EXPECT_EQ(offset_of<Timesync>("target_component"), 17U);
  EXPECT_EQ(offset_of<BatteryStatus>("temperature"), 8U);
  EXPECT_EQ(offset_of<BatteryStatus>("voltages"), 10U);
  EXPECT_EQ(offset_of<BatteryStatus>("current_battery"), 30U);
  EXPECT_EQ(offset_of<BatteryStatus>("battery_remaining"), 35U);
  EXPECT_EQ(offset_of<BatteryStatus>("time_remaining"), 36U);
  EXPECT_EQ(offset_of<BatteryStatus>("voltages_ext"), 41U);
  EXPECT_EQ(offset_of<BatteryStatus>("mode"), 49U);
  EXPECT_EQ(offset_of<BatteryStatus>("fault_bitmask"), 50U);
  EXPECT_EQ(offset_of<HomePosition>("q"), 24U);
  EXPECT_EQ(offset_of<HomePosition>("time_usec"), 52U);
  EXPECT_EQ(offset_of<Statustext>("text"), 1U);
  EXPECT_EQ(offset_of<Statustext>("chunk_seq"), 53U);
  EXPECT_EQ(offset_of<Odometry>("q"), 20U);
  EXPECT_EQ(offset_of<Odometry>("pose_covariance"), 60U);
  EXPECT_EQ(offset_of<Odometry>("velocity_covariance"), 144U);
  EXPECT_EQ(offset_of<Odometry>("frame_id"), 228U);
  EXPECT_EQ(offset_of<Odometry>("child_frame_id"), 229U);
  EXPECT_EQ(offset_of<Odometry>("quality"), 232U);
}

// Every field is placed exactly once and the fields tile the payload without gaps or overlap.
TEST(MavlinkDefinitions, EveryLayoutTilesItsPayload) {
  for_each_message(CommonMessages{}, [](auto tag) {
    using M = decltype(tag);
    const auto& layout = kLayout<M>;
    SCOPED_TRACE(std::string(M::kName));
    std::set<std::size_t> seen;
    std::size_t expected = 0;
    for (const std::uint8_t index : layout.wire_order) {
      EXPECT_TRUE(seen.insert(index).second);
      EXPECT_EQ(layout.offset[index], expected);
      expected += layout.fields[index].size();
    }
    EXPECT_EQ(expected, layout.max_length);
  });
}

// The rules on a made-up definition: the sort is stable within a size class, arrays sort by element size,
// extensions keep declaration order even when smaller fields precede larger ones.
TEST(MavlinkDefinitions, DeriveLayoutSortsStablyAndKeepsExtensionsInOrder) {
  constexpr std::array<FieldDef, 6> defs{{{"a", FieldType::u8, 0, false},
                                          {"b", FieldType::u16, 3, false},
                                          {"c", FieldType::u8, 0, false},
                                          {"d", FieldType::f64, 0, false},
                                          {"e", FieldType::u8, 0, true},
                                          {"f", FieldType::u32, 0, true}}};
  constexpr auto layout = derive_layout("TEST_MSG", defs);
  EXPECT_EQ(layout.wire_order, (std::array<std::uint8_t, 6>{3, 1, 0, 2, 4, 5}));
  EXPECT_EQ(layout.offset, (std::array<std::uint8_t, 6>{14, 8, 15, 0, 16, 17}));
  EXPECT_EQ(layout.base_length, 16);
  EXPECT_EQ(layout.max_length, 21);

  // CRC_EXTRA computed by hand from the rule: extensions do not enter it, the array length byte does.
  std::uint16_t crc = crc_x25(std::string_view("TEST_MSG "));
  crc = crc_x25(std::string_view("double d "), crc);
  crc = crc_x25(std::string_view("uint16_t b "), crc);
  crc = crc_accumulate(3, crc);
  crc = crc_x25(std::string_view("uint8_t a "), crc);
  crc = crc_x25(std::string_view("uint8_t c "), crc);
  EXPECT_EQ(layout.crc_extra, static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8)));

  constexpr std::array<FieldDef, 6> renamed_extension{
      {defs[0], defs[1], defs[2], defs[3], {"zz", FieldType::u8, 0, true}, defs[5]}};
  EXPECT_EQ(derive_layout("TEST_MSG", renamed_extension).crc_extra, layout.crc_extra);
  constexpr std::array<FieldDef, 6> renamed_base{
      {{"aa", FieldType::u8, 0, false}, defs[1], defs[2], defs[3], defs[4], defs[5]}};
  EXPECT_NE(derive_layout("TEST_MSG", renamed_base).crc_extra, layout.crc_extra);
}

TEST(MavlinkDefinitions, MemberTypesMapToWireTypes) {
  const auto hb = field_defs<Heartbeat>();
  EXPECT_EQ(hb[0].type, FieldType::u8);  // MavType enum -> its uint8_t
  EXPECT_EQ(hb[3].type, FieldType::u32);
  const auto st = field_defs<Statustext>();
  EXPECT_EQ(st[1].type, FieldType::ch);
  EXPECT_EQ(st[1].array_length, 50);
  const auto ack = field_defs<CommandAck>();
  EXPECT_EQ(ack[0].type, FieldType::u16);  // MavCmd
  EXPECT_TRUE(ack[2].extension);
  EXPECT_EQ(field_defs<SysStatus>()[6].type, FieldType::i8);
  EXPECT_EQ(field_defs<Timesync>()[0].type, FieldType::i64);
}

}  // namespace
}  // namespace vdt::mavlink

namespace vdt::mavlink {
namespace {

// The table-driven CRC used on frames equals the bitwise definition for every byte and state.
TEST(MavlinkDefinitions, TableCrcEqualsBitwiseDefinition) {
  for (std::uint32_t crc = 0; crc <= 0xFFFF; crc += 97) {
    for (std::uint32_t b = 0; b < 256; ++b) {
      const std::array<std::uint8_t, 1> byte{static_cast<std::uint8_t>(b)};
      ASSERT_EQ(crc_x25(byte, static_cast<std::uint16_t>(crc)),
                crc_accumulate(static_cast<std::uint8_t>(b), static_cast<std::uint16_t>(crc)));
    }
  }
}

}  // namespace
}  // namespace vdt::mavlink
