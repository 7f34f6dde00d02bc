// The bus wrappers on a real Fast DDS bus inside one process (own domain per test binary).
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <atomic>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
using namespace std::chrono_literals;
using vdt::testing::eventually;

namespace {

bus::ParticipantOptions options(const std::string& name) {
  bus::ParticipantOptions o;
  o.name = name;
  o.domain_id = vdt::testing::test_domain_id();
  return o;
}

// These tests put two participants in one process, which no service does. Fast DDS 2.9.1 can deadlock there
// when a writer is deleted while a participant's lease expires (eProsima/Fast-DDS#6193, #6502): the main thread
// delivers the writer's removal to the other participant in-process, holding the writer's mutex, and waits for
// the event thread, which waits for that mutex. It happened once here, in AThousandVehiclesOnAKeyedTopicAreAllKept
// on a machine loaded far beyond its cores. Without intraprocess delivery the removal goes over loopback, as it
// does between services, and the cycle cannot form.
class NoIntraprocessDelivery : public ::testing::Environment {
 public:
  void SetUp() override {
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  }
};
[[maybe_unused]] const auto* const kNoIntraprocess = ::testing::AddGlobalTestEnvironment(new NoIntraprocessDelivery);

class BusTest : public ::testing::Test {
 protected:
  void SetUp() override { vdt::testing::clean_shared_memory(vdt::testing::test_domain_id()); }
  void TearDown() override { vdt::testing::clean_shared_memory(vdt::testing::test_domain_id()); }
};

}  // namespace

TEST_F(BusTest, VehicleStateCrossesBetweenParticipants) {
  bus::Participant a(options("writer")), b(options("reader"));
  std::mutex m;
  std::vector<msg::VehicleState> got;
  bus::Reader<msg::VehicleState> reader(b, bus::topics::twin_state, [&](const msg::VehicleState& s, const bus::SampleMeta& meta) {
    if (!meta.valid_data) return;
    std::lock_guard lock(m);
    got.push_back(s);
  });
  bus::Writer<msg::VehicleState> writer(a, bus::topics::twin_state);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  msg::VehicleState s;
  s.vehicle_id("kp2-1");
  s.sequence_number(7);
  s.position_ned_m().x(1.5);
  s.attitude().w(1.0);
  s.flight_mode(msg::FLIGHT_MODE_OFFBOARD);
  s.actuators().rotor_throttle()[2] = 0.55;
  s.aerodb_version("kp2@1");
  ASSERT_TRUE(writer.write(s));
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(m); return !got.empty(); }, 5s));
  std::lock_guard lock(m);
  EXPECT_EQ(got[0], s);
  EXPECT_EQ(reader.stats().received, 1u);
}

TEST_F(BusTest, AThousandVehiclesOnAKeyedTopicAreAllKept) {
  // Fast DDS keeps 10 instances by default and drops the others silently; the catalog's QoS must not.
  bus::Participant a(options("fleet-writer")), b(options("fleet-reader"));
  std::mutex m;
  std::set<std::string> vehicles;
  bus::Reader<msg::VehicleState> reader(b, bus::topics::twin_state, [&](const msg::VehicleState& s, const bus::SampleMeta& meta) {
    if (!meta.valid_data) return;
    std::lock_guard lock(m);
    vehicles.insert(s.vehicle_id().c_str());
  });
  bus::Writer<msg::VehicleState> writer(a, bus::topics::twin_state);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  constexpr int kVehicles = 1200;
  for (int i = 0; i < kVehicles; ++i) {
    msg::VehicleState s;
    s.vehicle_id("kp2-" + std::to_string(i));
    ASSERT_TRUE(writer.write(s));
  }
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(m); return vehicles.size() == kVehicles; }, 20s))
      << "received " << vehicles.size();
  EXPECT_EQ(reader.stats().rejected, 0u);
}

TEST_F(BusTest, DisposeIsSeenAsACleanEnd) {
  bus::Participant a(options("health-writer")), b(options("health-reader"));
  std::atomic<bool> disposed{false};
  bus::Reader<msg::ServiceHealth> reader(b, bus::topics::service_health, [&](const msg::ServiceHealth&, const bus::SampleMeta& meta) {
    if (!meta.valid_data && meta.instance_state == bus::InstanceState::Disposed) disposed = true;
  });
  bus::Writer<msg::ServiceHealth> writer(a, bus::topics::service_health);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  msg::ServiceHealth h;
  h.instance_id("svc/host/1");
  writer.write(h);
  writer.dispose(h);
  EXPECT_TRUE(eventually([&] { return disposed.load(); }, 5s));
}

TEST_F(BusTest, TransientLocalStatusReachesALateJoiner) {
  bus::Participant a(options("status-writer"));
  bus::Writer<msg::LinkStatus> writer(a, bus::topics::link_status);
  msg::LinkStatus st;
  st.vehicle_id("kp2-1");
  st.setpoint_rate_hz(30.0);
  writer.write(st);
  bus::Participant b(options("late-reader"));
  std::atomic<double> rate{0};
  bus::Reader<msg::LinkStatus> reader(b, bus::topics::link_status, [&](const msg::LinkStatus& s, const bus::SampleMeta& meta) {
    if (meta.valid_data) rate = s.setpoint_rate_hz();
  });
  EXPECT_TRUE(eventually([&] { return rate.load() == 30.0; }, 5s));
}

namespace {
// Collects the locators other participants announce.
class LocatorCollector : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex);
    auto add = [&](const auto& list) {
      for (const auto& l : list) locators.push_back(l);
    };
    add(info.info.metatraffic_locators.unicast);
    add(info.info.metatraffic_locators.multicast);
    add(info.info.default_locators.unicast);
    add(info.info.default_locators.multicast);
    ++seen;
  }
  std::mutex mutex;
  std::vector<eprosima::fastrtps::rtps::Locator_t> locators;
  int seen = 0;
};
}  // namespace

// The locators a participant of `profile` announces, as another participant of that profile sees them.
std::vector<eprosima::fastrtps::rtps::Locator_t> announced(const std::string& profile) {
  LocatorCollector collector;
  auto o = options("observer");
  o.profile = profile;
  o.listener = &collector;
  bus::Participant observer(o);
  auto a = options("announcer");
  a.profile = profile;
  bus::Participant other(a);
  EXPECT_TRUE(eventually([&] { std::lock_guard lock(collector.mutex); return collector.seen > 0; }, 5s));
  observer.dds().set_listener(nullptr);
  std::lock_guard lock(collector.mutex);
  return collector.locators;
}

// UDP on 127.0.0.1 and nothing else: no other interface, no multicast, and no shared memory (a SIGKILLed
// process can leave Fast DDS 2.9's SHM ports deaf for the processes started after it; profiles.xml).
TEST_F(BusTest, DefaultProfileAnnouncesOnlyLoopbackUdp) {
  const auto locators = announced(std::string(bus::kDefaultProfile));
  ASSERT_FALSE(locators.empty());
  for (const auto& l : locators) {
    ASSERT_EQ(l.kind, LOCATOR_KIND_UDPv4) << "unexpected locator kind " << l.kind;
    EXPECT_EQ(l.address[12], 127) << "a locator off this host: " << l;
  }
}

TEST_F(BusTest, SharedMemoryProfileAddsSharedMemoryAndStaysOnThisHost) {
  bool has_shm = false;
  for (const auto& l : announced("vdt.localhost.shm")) {
    if (l.kind == LOCATOR_KIND_SHM) {
      has_shm = true;
      continue;
    }
    ASSERT_EQ(l.kind, LOCATOR_KIND_UDPv4) << "unexpected locator kind " << l.kind;
    EXPECT_EQ(l.address[12], 127) << "a locator off this host: " << l;
  }
  EXPECT_TRUE(has_shm) << "vdt.localhost.shm should announce shared memory";
}

TEST_F(BusTest, ManyParticipantsOnOneHostDiscoverEachOther) {
  // More than the 4 participant ids Fast DDS probes by default.
  std::vector<std::unique_ptr<bus::Participant>> ps;
  for (int i = 0; i < 12; ++i) ps.push_back(std::make_unique<bus::Participant>(options("p" + std::to_string(i))));
  std::atomic<int> got{0};
  bus::Reader<msg::Event> reader(*ps.back(), bus::topics::event, [&](const msg::Event&, const bus::SampleMeta& m) {
    if (m.valid_data) ++got;
  });
  std::vector<std::unique_ptr<bus::Writer<msg::Event>>> writers;
  for (int i = 0; i < 11; ++i) writers.push_back(std::make_unique<bus::Writer<msg::Event>>(*ps[i], bus::topics::event));
  for (auto& w : writers) ASSERT_TRUE(w->wait_for_readers(1, 15s));
  for (auto& w : writers) w->write(msg::Event{});
  EXPECT_TRUE(eventually([&] { return got.load() == 11; }, 10s));
}

TEST(BusConfig, DomainIdSourcesAndRange) {
  EXPECT_EQ(bus::resolve_domain_id(7, 3), 7);
  EXPECT_THROW(bus::resolve_domain_id(233, std::nullopt), bus::BusError);
  EXPECT_THROW(bus::resolve_domain_id(-1, std::nullopt), bus::BusError);
}

TEST(BusConfig, UnknownProfileAndMissingFileAreErrors) {
  auto o = options("x");
  o.profile = "no.such.profile";
  try {
    bus::Participant p(o);
    FAIL() << "expected BusError";
  } catch (const bus::BusError& e) {
    EXPECT_NE(std::string(e.what()).find("no.such.profile"), std::string::npos);
  }
  auto f = options("y");
  f.profiles_file = "/nonexistent/profiles.xml";
  EXPECT_THROW(bus::Participant p(f), bus::BusError);
}

TEST(Catalog, NamesAreUniqueAndDocumented) {
  std::ifstream in(std::string(VDT_SOURCE_DIR) + "/docs/ARCHITECTURE.md");
  ASSERT_TRUE(in) << "docs/ARCHITECTURE.md is missing";
  std::stringstream doc;
  doc << in.rdbuf();
  std::set<std::string> names;
  bus::for_each_topic([&](const auto& topic) {
    using T = typename std::remove_cvref_t<decltype(topic)>::Type;
    EXPECT_TRUE(names.insert(std::string(topic.name)).second) << "duplicate topic " << topic.name;
    // Each topic has a row in the architecture document naming its type and QoS profile.
    const std::string row = "| `" + std::string(topic.name) + "` | `" + std::string(vdt::msg::reflect::type_name<T>()) +
                            "` | " + std::string(topic.qos.name) + " |";
    EXPECT_NE(doc.str().find(row), std::string::npos) << "docs/ARCHITECTURE.md lacks the row: " << row;
  });
}
