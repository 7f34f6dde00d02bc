// The rules of libs/twin's Fleet as units: no twin before its database is known, the duplicate rule, the
// AeroDB offers, updates and swaps (on the ground at once; in flight refused unless forced, updates deferred
// until landing), each swap an Event and VehicleState naming the database flown.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/twin/fleet.hpp"

namespace vdt::twin {
namespace {

struct Recorded {
  msg::Severity severity;
  std::string code, text, vehicle;
};

class Recorder : public FleetOutput {
 public:
  void state(const msg::VehicleState& s) override { states.push_back(s); }
  void event(msg::Severity severity, const std::string& code, const std::string& text, const std::string& vehicle,
             std::uint32_t) override {
    events.push_back({severity, code, text, vehicle});
  }
  bool saw(const std::string& code, const std::string& text_part = "") const {
    for (const auto& e : events)
      if (e.code == code && e.text.find(text_part) != std::string::npos) return true;
    return false;
  }
  std::vector<msg::VehicleState> states;
  std::vector<Recorded> events;
};

VerifiedAeroDb load_handbook() {
  auto db = std::make_shared<const aero::AeroDb>(aero::read_aerodb(std::string(VDT_BINARY_DIR) + "/data/kp2_aerodb.json"));
  return {db, "sha256:" + aero::content_checksum(*db)};
}

// The handbook under another id and version: a second database to swap to.
VerifiedAeroDb renamed(const VerifiedAeroDb& base, const std::string& id, const std::string& version) {
  std::vector<aero::Table> tables(base.db->tables().begin(), base.db->tables().end());
  auto db = std::make_shared<const aero::AeroDb>(aero::DatabaseInfo{id, version, "test copy"}, base.db->reference(),
                                                 std::move(tables));
  return {db, "sha256:" + aero::content_checksum(*db)};
}

FleetConfig one_vehicle() {
  FleetConfig c;
  c.vehicles.push_back(TwinConfig{});
  c.vehicles.back().id = "kp2-1";
  return c;
}

msg::OperatorCommand takeoff(std::uint32_t sequence, double altitude) {
  msg::OperatorCommand c;
  c.vehicle_id("kp2-1");
  c.operator_id("test");
  c.sequence_number(sequence);
  c.stamp_ns(1000 + sequence);
  c.kind(msg::COMMAND_KIND_TAKEOFF);
  c.takeoff_altitude_m(altitude);
  return c;
}

msg::AeroDbSelection select(const std::string& db, bool force, const std::string& vehicle = "kp2-1") {
  msg::AeroDbSelection s;
  s.vehicle_id(vehicle);
  s.operator_id("test");
  s.sequence_number(7);
  s.db_id(db);
  s.force(force);
  return s;
}

void run(Fleet& f, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 500); ++i) f.step(0);
}

TEST(Fleet, StartsOnlyOnceTheDatabaseItShouldFlyOnIsKnown) {
  Recorder out;
  Fleet f(one_vehicle(), out);
  const auto hb = load_handbook();
  f.step(0);
  EXPECT_FALSE(f.started());
  f.command(takeoff(1, 5));
  EXPECT_TRUE(out.saw("command.rejected", "waiting for the active database"));
  f.offer(hb);
  EXPECT_FALSE(f.started()) << "offered but not announced active";
  f.set_active("kp2");
  ASSERT_TRUE(f.started());
  EXPECT_TRUE(out.saw("twin.started", "kp2@"));
  run(f, 0.02);
  ASSERT_FALSE(out.states.empty());
  EXPECT_EQ(std::string(out.states.back().aerodb_version().c_str()), hb.label());
}

TEST(Fleet, AConfiguredDatabaseIdWinsOverTheActiveOne) {
  Recorder out;
  auto config = one_vehicle();
  config.aerodb_id = "kp2-alt";
  Fleet f(config, out);
  const auto hb = load_handbook();
  f.offer(hb);
  f.set_active("kp2");
  EXPECT_FALSE(f.started());
  EXPECT_EQ(f.waiting_for(), "kp2-alt");
  f.offer(renamed(hb, "kp2-alt", "2.0"));
  ASSERT_TRUE(f.started());
  EXPECT_EQ(f.twin("kp2-1")->aerodb_version(), "kp2-alt@2.0");
}

TEST(Fleet, RejectsADuplicateCommandButAcceptsANewOne) {
  Recorder out;
  Fleet f(one_vehicle(), out);
  f.offer(load_handbook());
  f.set_active("kp2");
  f.command(takeoff(1, 5));
  EXPECT_TRUE(out.saw("command.accepted"));
  f.command(takeoff(1, 5));
  EXPECT_TRUE(out.saw("command.rejected", "duplicate of command 1"));
  msg::OperatorCommand bad = takeoff(2, 5000);
  f.command(bad);
  EXPECT_TRUE(out.saw("command.rejected", "altitude"));
}

TEST(Fleet, SwapsOnTheGroundAndRefusesInFlightUnlessForced) {
  Recorder out;
  Fleet f(one_vehicle(), out);
  const auto hb = load_handbook();
  const auto alt = renamed(hb, "kp2-alt", "2.0");
  f.offer(hb);
  f.offer(alt);
  f.set_active("kp2");
  f.select(select("nope", false));
  EXPECT_TRUE(out.saw("aerodb.selection_rejected", "'nope' is not on offer"));
  f.select(select("kp2-alt", false, "kp2-9"));
  EXPECT_TRUE(out.saw("aerodb.selection_rejected", "no twin named 'kp2-9'"));

  f.select(select("kp2-alt", false));
  EXPECT_TRUE(out.saw("aerodb.swapped", "on the ground"));
  run(f, 0.02);
  EXPECT_EQ(std::string(out.states.back().aerodb_version().c_str()), "kp2-alt@2.0");

  f.command(takeoff(1, 8));
  run(f, 8.0);
  ASSERT_FALSE(f.twin("kp2-1")->on_ground());
  out.events.clear();
  f.select(select("kp2", false));
  EXPECT_TRUE(out.saw("aerodb.selection_rejected", "refused in flight"));
  EXPECT_EQ(f.twin("kp2-1")->aerodb_version(), "kp2-alt@2.0");
  const double altitude = -out.states.back().position_ned_m().z();
  f.select(select("kp2", true));
  EXPECT_TRUE(out.saw("aerodb.swapped", "in flight, forced"));
  EXPECT_EQ(f.twin("kp2-1")->aerodb_version(), hb.label());
  run(f, 2.0);
  // The same aerodynamics under another name: the swap itself must not upset the hover.
  EXPECT_NEAR(-out.states.back().position_ned_m().z(), altitude, 1.0);
}

TEST(Fleet, ANewVersionInFlightWaitsForTheLanding) {
  Recorder out;
  Fleet f(one_vehicle(), out);
  const auto hb = load_handbook();
  f.offer(hb);
  f.set_active("kp2");
  f.command(takeoff(1, 4));
  run(f, 6.0);
  ASSERT_FALSE(f.twin("kp2-1")->on_ground());
  const auto v2 = renamed(hb, "kp2", "9.0");
  f.offer(v2);
  EXPECT_TRUE(out.saw("aerodb.update_deferred", "kp2@9.0"));
  EXPECT_EQ(f.twin("kp2-1")->aerodb_version(), hb.label());
  msg::OperatorCommand land = takeoff(2, 0);
  land.kind(msg::COMMAND_KIND_LAND);
  f.command(land);
  for (int i = 0; i < 60 * 500 && !f.twin("kp2-1")->on_ground(); ++i) f.step(0);
  ASSERT_TRUE(f.twin("kp2-1")->on_ground()) << "the twin did not land and disarm within 60 s";
  f.step(0);
  EXPECT_EQ(f.twin("kp2-1")->aerodb_version(), "kp2@9.0");
  EXPECT_TRUE(out.saw("aerodb.swapped", "deferred until landing"));
}

}  // namespace
}  // namespace vdt::twin
