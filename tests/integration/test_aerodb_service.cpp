// aerodb-service as a real process: a valid database is offered (announcement and content, the content
// verifying against the checksum); a corrupted or incomplete one is never offered but refused (Event, DEGRADED
// health naming the file); a file that turns bad on disk is refused while its last good version stays on offer;
// a valid new version replaces it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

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

// The same database under another version (a retrained file), written as the trainer writes it.
void write_new_version(const fs::path& from, const fs::path& to, const std::string& version) {
  const auto db = vdt::aero::read_aerodb(from);
  std::vector<vdt::aero::Table> tables(db.tables().begin(), db.tables().end());
  vdt::aero::write_aerodb(vdt::aero::AeroDb({db.info().id, version, db.info().provenance}, db.reference(), std::move(tables)), to);
}

// Removes one required table, keeping a correct checksum: a well-formed but incomplete database.
void write_incomplete(const fs::path& from, const fs::path& to) {
  auto j = nlohmann::json::parse(read_text(from));
  auto& t = j["tables"];
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i]["name"] == "Cm_q") {
      t.erase(i);
      break;
    }
  std::ofstream(to, std::ios::trunc) << j.dump(1);
}

TEST(AerodbService, OffersValidDatabasesWithContentAndKeepsTheGoodOneWhenAFileTurnsBad) {
  const int domain = vdt::testing::test_domain_id();
  vdt::testing::clean_shared_memory(domain);
  const fs::path dir = fs::path(::testing::TempDir()) / ("aerodb-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path generated = fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json";
  ASSERT_TRUE(fs::exists(generated)) << "the build makes " << generated;
  fs::copy_file(generated, dir / "good.json", fs::copy_options::overwrite_existing);
  fs::copy_file(generated, dir / "bad.json", fs::copy_options::overwrite_existing);
  corrupt(dir / "bad.json");
  write_incomplete(generated, dir / "incomplete.json");
  std::ofstream(dir / "aerodb.yaml") << "aerodb:\n  databases:\n    - path: good.json\n      active: true\n"
                                        "    - path: bad.json\n    - path: incomplete.json\n"
                                        "    - {path: not-built-yet.json, optional: true}\n  rescan_period_s: 0.2\n";
  const std::string good_bytes = read_text(dir / "good.json");
  const std::string expected_checksum = "sha256:" + vdt::aero::content_checksum(vdt::aero::read_aerodb(dir / "good.json"));

  bus::ParticipantOptions o;
  o.name = "test-observer";
  o.domain_id = domain;
  bus::Participant observer(o);
  std::mutex m;
  std::vector<msg::AeroDbAnnouncement> announcements;
  std::vector<msg::AeroDbContent> contents;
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
  bus::Reader<msg::AeroDbContent> con(observer, bus::topics::aerodb_content, [&](const auto& c, const bus::SampleMeta& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) contents.push_back(c);
  });
  bus::Reader<msg::Event> ev(observer, bus::topics::event, [&](const auto& e, const bus::SampleMeta& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data) events.push_back(e);
  });
  bus::Reader<msg::ServiceHealth> hr(observer, bus::topics::service_health, [&](const auto& h, const bus::SampleMeta& meta) {
    std::lock_guard lock(m);
    if (meta.valid_data && std::string(h.service().c_str()) == "aerodb-service") health = h;
  });
  auto refused_with = [&](const std::string& file, const std::string& reason) {
    std::lock_guard lock(m);
    for (const auto& e : events) {
      const std::string text = e.text().c_str();
      if (std::string(e.code().c_str()) == "aerodb.refused" && text.find(file) != std::string::npos &&
          text.find(reason) != std::string::npos)
        return true;
    }
    return false;
  };

  vdt::testing::ChildProcess service(vdt::testing::program_path("aerodb-service"), {"--config", (dir / "aerodb.yaml").string()});
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(m); return !announcements.empty() && !contents.empty(); }, 15s))
      << service.stderr_text();
  {
    std::lock_guard lock(m);
    ASSERT_EQ(announcements.size(), 1u) << "only the valid database is offered";
    const auto& a = announcements[0];
    EXPECT_EQ(std::string(a.db_id().c_str()), "kp2");
    EXPECT_EQ(std::string(a.checksum().c_str()), expected_checksum);
    EXPECT_TRUE(a.active());
    EXPECT_EQ(std::string(a.uri().c_str()), "file://" + fs::absolute(dir / "good.json").lexically_normal().string());
    EXPECT_EQ(a.size_bytes(), fs::file_size(dir / "good.json"));
    // The content is the file, byte for byte, and verifies against the announced checksum.
    ASSERT_EQ(contents.size(), 1u);
    const std::string bytes(contents[0].bytes().begin(), contents[0].bytes().end());
    EXPECT_EQ(bytes, good_bytes);
    EXPECT_EQ("sha256:" + vdt::aero::content_checksum(vdt::aero::parse_aerodb(bytes, "bus")), expected_checksum);
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(m);
    return health && health->state() == msg::SERVICE_STATE_DEGRADED;
  }, 10s));
  {
    std::lock_guard lock(m);
    const std::string detail = health->detail().c_str();
    EXPECT_NE(detail.find("bad.json"), std::string::npos) << detail;
    EXPECT_NE(detail.find("incomplete.json"), std::string::npos) << detail;
    EXPECT_EQ(detail.find("not-built-yet.json"), std::string::npos) << "an optional absent file is no fault: " << detail;
  }
  EXPECT_TRUE(refused_with("bad.json", "checksum"));
  EXPECT_TRUE(refused_with("incomplete.json", "Cm_q"));

  // The good file turns bad: refused, and the good version stays in service (never withdrawn).
  corrupt(dir / "good.json");
  ASSERT_TRUE(eventually([&] { return refused_with("good.json", "checksum"); }, 10s)) << service.stderr_text();
  std::this_thread::sleep_for(500ms);
  {
    std::lock_guard lock(m);
    EXPECT_FALSE(withdrawn) << "the last good version must stay on offer";
    EXPECT_EQ(announcements.size(), 1u);
    EXPECT_EQ(contents.size(), 1u);
    bool says_kept = false;
    for (const auto& e : events) says_kept = says_kept || std::string(e.text().c_str()).find("still offering kp2@") != std::string::npos;
    EXPECT_TRUE(says_kept);
  }

  // A valid new version replaces it: announced and delivered with its own checksum.
  write_new_version(generated, dir / "good.json.new", "9.9.9");
  fs::rename(dir / "good.json.new", dir / "good.json");
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(m); return announcements.size() == 2 && contents.size() == 2; }, 10s));
  {
    std::lock_guard lock(m);
    EXPECT_EQ(std::string(announcements[1].version().c_str()), "9.9.9");
    EXPECT_NE(std::string(announcements[1].checksum().c_str()), expected_checksum);
    const std::string bytes(contents[1].bytes().begin(), contents[1].bytes().end());
    EXPECT_EQ("sha256:" + vdt::aero::content_checksum(vdt::aero::parse_aerodb(bytes, "bus")),
              std::string(announcements[1].checksum().c_str()));
  }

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
