// A fleet of twins on a real bus: flight-dynamics as a real process flies many twins over worker threads with
// every state on the 100 Hz grid, turns DEGRADED naming the twins that cannot keep up, its `workers:` key is
// validated, and an observer that asks for one vehicle
// receives one vehicle (services/bus FilteredReader, and `vdt echo --vehicle` as a real process) while a plain
// reader of the same topic receives the whole fleet.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "vdt/bus/filtered_reader.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::string vehicles_yaml(int n) {
  std::ostringstream out;
  for (int i = 1; i <= n; ++i) out << "    - {id: kp2-" << i << ", start_ned_m: [0, " << 20 * i << ", 0]}\n";
  return out.str();
}

fs::path write_config(const std::string& name, const std::string& extra, int vehicles) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("fleet-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << "flight_dynamics:\n  aerodb_file: "
                            << (fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json").string() << "\n  gains: "
                            << (fs::path(VDT_SOURCE_DIR) / "config" / "control" / "kp2_gains.yaml").string() << "\n"
                            << extra << "  vehicles:\n"
                            << vehicles_yaml(vehicles);
  return dir / name;
}

class FleetBus : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = vdt::testing::test_domain_id();
    vdt::testing::clean_shared_memory(domain_);
    bus::ParticipantOptions o;
    o.name = "test-observer";
    o.domain_id = domain_;
    participant_ = std::make_unique<bus::Participant>(o);
  }
  void TearDown() override {
    participant_.reset();
    vdt::testing::clean_shared_memory(domain_);
  }
  int domain_ = 0;
  std::unique_ptr<bus::Participant> participant_;
};

// What one reader saw: samples per vehicle and their stamps.
struct Seen {
  void add(const msg::VehicleState& s) {
    std::lock_guard lock(mutex);
    stamps[s.vehicle_id().c_str()].push_back(s.stamp_ns());
  }
  std::map<std::string, std::vector<std::int64_t>> snapshot() {
    std::lock_guard lock(mutex);
    return stamps;
  }
  std::mutex mutex;
  std::map<std::string, std::vector<std::int64_t>> stamps;
};

TEST_F(FleetBus, FlightDynamicsFliesTwelveTwinsOverTwoWorkersEveryStateOnTheGrid) {
  Seen seen;
  bus::Reader<msg::VehicleState> states(*participant_, bus::topics::twin_state,
                                        [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                          if (m.valid_data) seen.add(s);
                                        });
  std::mutex health_mutex;
  std::string health_state;
  bus::Reader<msg::ServiceHealth> health(*participant_, bus::topics::service_health,
                                         [&](const msg::ServiceHealth& h, const bus::SampleMeta& m) {
                                           if (!m.valid_data || std::string(h.service().c_str()) != "flight-dynamics") return;
                                           std::lock_guard lock(health_mutex);
                                           health_state = std::string(msg::reflect::enum_name(h.state()));
                                         });
  vdt::testing::ChildProcess fd(vdt::testing::program_path("flight-dynamics"),
                                {"--config", write_config("fd12.yaml", "  workers: 2\n", 12).string()});
  ASSERT_TRUE(fd.wait_for_output("twins.workers", 20s)) << fd.stderr_text();
  ASSERT_TRUE(vdt::testing::eventually([&] { return seen.snapshot().size() == 12; }, 20s)) << fd.stderr_text();
  std::this_thread::sleep_for(2s);
  const auto stamps = seen.snapshot();
  for (const auto& [id, s] : stamps) {
    ASSERT_GT(s.size(), 50u) << id;
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(s[i] % 10'000'000, 0) << id << " state " << i << " off the 10 ms grid";
      if (i > 0) {
        EXPECT_GT(s[i], s[i - 1]) << id;
      }
    }
  }
  {
    std::lock_guard lock(health_mutex);
    EXPECT_NE(health_state.find("RUNNING"), std::string::npos) << health_state;
  }
  fd.signal(SIGTERM);
  EXPECT_EQ(fd.wait(10s).value_or(-1), 0) << fd.stderr_text();
}

// A worker that cannot keep up (150 twins at 2000 Hz on one thread need about two cores): flight-dynamics says
// so as DEGRADED naming the twins, and each of them gets a twin.behind Event; the states stay on the grid.
TEST_F(FleetBus, TwinsThatCannotKeepUpMakeTheServiceDegradedNamingThem) {
  std::mutex mutex;
  std::string state, detail;
  std::set<std::string> behind;
  std::vector<std::int64_t> stamps;
  bus::Reader<msg::ServiceHealth> health(*participant_, bus::topics::service_health,
                                         [&](const msg::ServiceHealth& h, const bus::SampleMeta& m) {
                                           if (!m.valid_data || std::string(h.service().c_str()) != "flight-dynamics") return;
                                           std::lock_guard lock(mutex);
                                           state = std::string(msg::reflect::enum_name(h.state()));
                                           detail = h.detail().c_str();
                                         });
  bus::Reader<msg::Event> events(*participant_, bus::topics::event, [&](const msg::Event& e, const bus::SampleMeta& m) {
    if (!m.valid_data || std::string(e.code().c_str()) != "twin.behind") return;
    std::lock_guard lock(mutex);
    behind.insert(e.vehicle_id().c_str());
  });
  bus::FilteredReader<msg::VehicleState> one(*participant_, bus::topics::twin_state, {"kp2-150"},
                                             [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                               if (!m.valid_data) return;
                                               std::lock_guard lock(mutex);
                                               stamps.push_back(s.stamp_ns());
                                             });
  vdt::testing::ChildProcess fd(
      vdt::testing::program_path("flight-dynamics"),
      {"--config", write_config("fd-slow.yaml", "  workers: 1\n  control_rate_hz: 2000\n", 150).string()});
  ASSERT_TRUE(vdt::testing::eventually(
      [&] {
        std::lock_guard lock(mutex);
        return state.find("DEGRADED") != std::string::npos;
      },
      40s))
      << state << " " << detail << "\n" << fd.stderr_text();
  {
    std::lock_guard lock(mutex);
    EXPECT_NE(detail.find("behind"), std::string::npos) << detail;
    EXPECT_NE(detail.find("kp2-1,"), std::string::npos) << detail;
    EXPECT_NE(detail.find("150 twins behind"), std::string::npos) << detail;
    EXPECT_NE(detail.find("more"), std::string::npos) << detail;
    EXPECT_LE(detail.size(), 256u) << detail;
    EXPECT_TRUE(behind.count("kp2-77")) << behind.size() << " twins reported behind";
    ASSERT_FALSE(stamps.empty());
    for (auto t : stamps) EXPECT_EQ(t % 10'000'000, 0);
  }
  fd.signal(SIGTERM);
  EXPECT_EQ(fd.wait(20s).value_or(-1), 0) << fd.stderr_text();
}

TEST_F(FleetBus, AnObserverThatAsksForOneVehicleReceivesOnlyThatVehicle) {
  Seen all, one, two;
  bus::Reader<msg::VehicleState> every(*participant_, bus::topics::twin_state,
                                       [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                         if (m.valid_data) all.add(s);
                                       });
  bus::FilteredReader<msg::VehicleState> only3(*participant_, bus::topics::twin_state, {"kp2-3"},
                                               [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                                 if (m.valid_data) one.add(s);
                                               });
  bus::FilteredReader<msg::VehicleState> only1and4(*participant_, bus::topics::twin_state, {"kp2-1", "kp2-4"},
                                                   [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                                     if (m.valid_data) two.add(s);
                                                   });
  vdt::testing::ChildProcess fd(vdt::testing::program_path("flight-dynamics"),
                                {"--config", write_config("fd4.yaml", "", 4).string()});
  ASSERT_TRUE(vdt::testing::eventually([&] { return all.snapshot().size() == 4; }, 20s)) << fd.stderr_text();
  // A second observer process: vdt echo with --vehicle prints only that vehicle's samples.
  auto echo = vdt::testing::run_program(vdt::testing::program_path("vdt"),
                                        {"echo", "vdt/twin/vehicle_state", "--vehicle", "kp2-2", "-n", "30", "-t", "20"});
  std::this_thread::sleep_for(500ms);
  fd.signal(SIGTERM);
  EXPECT_EQ(fd.wait(10s).value_or(-1), 0) << fd.stderr_text();

  const auto a = all.snapshot(), o = one.snapshot(), t = two.snapshot();
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o.begin()->first, "kp2-3");
  EXPECT_GT(o.begin()->second.size(), 20u);
  EXPECT_EQ(std::set<std::string>({"kp2-1", "kp2-4"}), [&] {
    std::set<std::string> ids;
    for (const auto& [id, s] : t) ids.insert(id);
    return ids;
  }());
  EXPECT_GT(a.at("kp2-3").size(), 20u);
  EXPECT_EQ(only3.stats().received, o.begin()->second.size());

  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  std::istringstream lines(echo.out);
  int n = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    ++n;
    EXPECT_EQ(nlohmann::json::parse(line).at("vehicle_id"), "kp2-2") << line;
  }
  EXPECT_EQ(n, 30);
}

TEST(FleetConfig, TheWorkersKeyIsValidated) {
  auto r = vdt::testing::run_program(vdt::testing::program_path("flight-dynamics"),
                                     {"--config", write_config("bad-workers.yaml", "  workers: 0\n", 2).string()});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("flight_dynamics.workers"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("auto"), std::string::npos) << r.err;
  r = vdt::testing::run_program(vdt::testing::program_path("flight-dynamics"),
                                {"--config", write_config("bad-workers2.yaml", "  workers: many\n", 2).string()});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("flight_dynamics.workers"), std::string::npos) << r.err;
  r = vdt::testing::run_program(vdt::testing::program_path("flight-dynamics"),
                                {"--config", write_config("bad-rate.yaml", "  control_rate_hz: 250\n", 2).string()});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("flight_dynamics.control_rate_hz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("whole multiple"), std::string::npos) << r.err;
}

TEST(FleetFilter, AFilteredReaderNamesWhatIsWrongWithItsVehicles) {
  bus::ParticipantOptions o;
  o.name = "test-filter";
  o.domain_id = vdt::testing::test_domain_id();
  bus::Participant p(o);
  auto ignore = [](const msg::VehicleState&, const bus::SampleMeta&) {};
  EXPECT_THROW(bus::FilteredReader<msg::VehicleState>(p, bus::topics::twin_state, {}, ignore), bus::BusError);
  try {
    bus::FilteredReader<msg::VehicleState> r(p, bus::topics::twin_state, {std::string(40, 'x')}, ignore);
    ADD_FAILURE() << "a 40-character vehicle id was accepted";
  } catch (const bus::BusError& e) {
    EXPECT_NE(std::string(e.what()).find("vdt/twin/vehicle_state"), std::string::npos) << e.what();
  }
}

}  // namespace
