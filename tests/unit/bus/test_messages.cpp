// Reflection over the generated types: JSON both ways with strict input, and stand-alone IDL schemas.
#include <gtest/gtest.h>

#include "vdt/msg/json.hpp"

namespace msg = vdt::msg;

TEST(Json, VehicleStateRoundTrip) {
  msg::VehicleState s;
  s.vehicle_id("kp2-7");
  s.source(msg::STATE_SOURCE_PHYSICAL);
  s.velocity_ned_mps().z(-1.25);
  s.actuators().rotor_throttle() = {0.1, 0.2, 0.3, 0.4};
  s.vtol_phase(msg::VTOL_PHASE_FIXED_WING);
  s.armed(true);
  auto j = msg::to_json(s);
  EXPECT_EQ(j["vtol_phase"], "VTOL_PHASE_FIXED_WING");
  EXPECT_EQ(j["actuators"]["rotor_throttle"][3], 0.4);
  EXPECT_EQ(j.begin().key(), "vehicle_id") << "keys keep IDL order";
  msg::VehicleState back;
  msg::from_json(j, back);
  EXPECT_EQ(back, s);
}

TEST(Json, OperatorCommandWithWaypoints) {
  auto j = msg::Json::parse(R"({"vehicle_id":"a","kind":"COMMAND_KIND_WAYPOINTS",
      "waypoints_ned_m":[{"x":1,"y":2,"z":-3},{"x":4,"y":5,"z":-6}]})");
  msg::OperatorCommand c;
  msg::from_json(j, c);
  ASSERT_EQ(c.waypoints_ned_m().size(), 2u);
  EXPECT_EQ(c.waypoints_ned_m()[1].y(), 5.0);
  EXPECT_EQ(c.kind(), msg::COMMAND_KIND_WAYPOINTS);
}

TEST(Json, StrictInputNamesTheField) {
  msg::OperatorCommand c;
  auto expect_error = [&](const char* text, const std::string& path, const std::string& reason) {
    try {
      msg::from_json(msg::Json::parse(text), c);
      ADD_FAILURE() << "accepted " << text;
    } catch (const msg::JsonFieldError& e) {
      EXPECT_EQ(e.path(), path) << text;
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"vehicle":"x"})", "vehicle", "unknown field");
  expect_error(R"({"kind":"COMMAND_KIND_FLY"})", "kind", "unknown enumerator");
  expect_error(R"({"velocity_ned_mps":{"x":"fast"}})", "velocity_ned_mps.x", "expected a number");
  expect_error(R"({"vehicle_id":"0123456789012345678901234567890123"})", "vehicle_id", "longer than 32");
  expect_error(R"({"sequence_number":-1})", "sequence_number", "out of range");
  expect_error(R"({"waypoints_ned_m":[{"q":1}]})", "waypoints_ned_m[0].q", "unknown field");
  msg::VehicleState s;
  EXPECT_THROW(msg::from_json(msg::Json::parse(R"({"actuators":{"rotor_throttle":[1,2]}})"), s), msg::JsonFieldError);
}

TEST(Json, NonFiniteNumbersBecomeNull) {
  msg::LinkStatus st;
  st.round_trip_time_s(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(msg::to_json(st)["round_trip_time_s"].is_null());
}

TEST(Schemas, StandAloneIdlWithDependencies) {
  const auto schema = msg::reflect::StructInfo<msg::VehicleState>::idl_schema();
  EXPECT_NE(schema.find("struct VehicleState"), std::string_view::npos);
  EXPECT_NE(schema.find("struct Vector3"), std::string_view::npos) << "common.idl definitions are inlined";
  EXPECT_EQ(schema.find("#include"), std::string_view::npos);
  EXPECT_LT(schema.find("struct Vector3"), schema.find("struct VehicleState"));
  EXPECT_EQ(msg::reflect::StructInfo<msg::VehicleState>::type_name, "vdt::msg::VehicleState");
  EXPECT_EQ(msg::reflect::StructInfo<msg::VehicleState>::key_field, "vehicle_id");
  EXPECT_EQ(msg::reflect::StructInfo<msg::Event>::key_field, "");
}
