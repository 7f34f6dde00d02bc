// aerodb-service as a real process: a valid database is announced with its content checksum, a corrupted one
// is never announced but reported (Event, DEGRADED health naming the file), and a database whose file turns
// bad on disk is withdrawn.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mutex>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using vdt::testing::eventually;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Changes one digit of the first table value, so the file still parses but no longer matches its checksum.
void corrupt(const fs::path& p) {
  std::string text = read_text(p);
  const auto at = text.find("\"data\"");
  ASSERT_NE(at, std::string::npos);
  const auto digit = text.find_first_of("123456789", at);
  text[digit] = text[digit] == '9' ? '1' : static_cast<char>(text[digit] + 1);
  std::ofstream(p, std::ios::trunc) << text;
}

}  // namespace

TEST(AerodbService, AnnouncesValidDatabasesAndReportsBadOnes) {
  const int domain = vdt::testing::test_domain_id();
  vdt::testing::clean_shared_memory(domain);
  const fs::path dir = fs::path(::testing::TempDir()) / ("aerodb-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path generated = fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json";
  ASSERT_TRUE(fs::exists(generated)) << "the build makes " << generated;
  fs::copy_file(generated, dir / "good.json", fs::copy_options::overwrite_existing);
  fs::copy_file(generated, dir / "bad.json", fs::copy_options::overwrite_existing);
  corrupt(dir / "bad.json");
  std::ofstream(dir / "aerodb.yaml") << "aerodb:\n  databases:\n    - path: good.json\n      active: true\n"
                                        "    - path: bad.json\n  rescan_period_s: 0.2\n";
  const std::string expected_checksum = "sha256:" + vdt::aero::content_checksum(vdt::aero::read_aerodb(dir / "good.json"));

  bus::ParticipantOptions o;
  o.name = "test-observer";
  o.domain_id = domain;
  bus::Participant observer(o);
  std::mutex m;
  std::vector<msg::AeroDbAnnouncement> announcements;
  bool withdrawn = false;
  std::vector<msg::Event> events;
  std::optional<msg::ServiceHealth> health;
  bus::Reader<msg::AeroDbAnnouncement> ann(observer, bus::topics::aerodb, [&](const auto& a, const bus::SampleMeta& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data)
      announcements.push_back(a);
    else if (meta.instance_state == bus::InstanceState::Disposed)
      withdrawn = true;
  });
  bus::Reader<msg::Event> ev(observer, bus::topics::event, [&](const auto& e, const bus::SampleMeta& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) events.push_back(e);
  });
  bus::Reader<msg::ServiceHealth> hr(observer, bus::topics::service_health, [&](const auto& h, const bus::SampleMeta& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data && std::string(h.service().c_str()) == "aerodb-service") health = h;
  });

  vdt::testing::ChildProcess service(vdt::testing::program_path("aerodb-service"), {"--config", (dir / "aerodb.yaml").string()});
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(m); return !announcements.empty(); }, 15s)) << service.stderr_text();
  {
    std::lock_guard lock(m);
    ASSERT_EQ(announcements.size(), 1u) << "only the valid database is announced";
    const auto& a = announcements[0];
    EXPECT_EQ(std::string(a.db_id().c_str()), "kp2");
    EXPECT_EQ(std::string(a.checksum().c_str()), expected_checksum);
    EXPECT_TRUE(a.active());
    EXPECT_EQ(std::string(a.uri().c_str()), "file://" + fs::absolute(dir / "good.json").lexically_normal().string());
    EXPECT_EQ(a.size_bytes(), fs::file_size(dir / "good.json"));
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(m);
    return health && health->state() == msg::SERVICE_STATE_DEGRADED;
  }, 10s));
  {
    std::lock_guard lock(m);
    EXPECT_NE(std::string(health->detail().c_str()).find("bad.json"), std::string::npos) << health->detail();
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(std::string(events[0].code().c_str()), "aerodb.invalid");
    EXPECT_NE(std::string(events[0].text().c_str()).find("checksum"), std::string::npos) << events[0].text();
  }

  corrupt(dir / "good.json");
  EXPECT_TRUE(eventually([&] { std::lock_guard lock(m); return withdrawn; }, 10s))
      << "a database whose file turned bad must be withdrawn";

  service.signal(SIGTERM);
  EXPECT_EQ(service.wait(10s).value_or(-1), 0) << service.stderr_text();
  fs::remove_all(dir);
  vdt::testing::clean_shared_memory(domain);
}

TEST(AerodbService, ConfigWithoutDatabasesIsRejected) {
  const fs::path cfg = fs::path(::testing::TempDir()) / "aerodb-empty.yaml";
  std::ofstream(cfg) << "aerodb:\n  databases: []\n";
  auto r = vdt::testing::run_program(vdt::testing::program_path("aerodb-service"), {"--config", cfg.string()});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("aerodb.databases"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at least one"), std::string::npos) << r.err;
}
