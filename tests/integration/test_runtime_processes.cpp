// Real processes on a real bus: a service started by the test answers across the bus, publishes its health,
// is seen dead within 2 s of kill -9 and stopped after SIGTERM; the vdt observer lists and echoes it.
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>

#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/msg/json.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
using namespace std::chrono_literals;
using vdt::testing::eventually;
using vdt::testing::ChildProcess;
using vdt::testing::program_path;

namespace {

// The test process as an observer of ServiceHealth.
class HealthWatch {
 public:
  explicit HealthWatch(bus::Participant& p)
      : reader_(p, bus::topics::service_health,
                [this](const msg::ServiceHealth& h, const bus::SampleMeta& m) { on_sample(h, m); },
                [this](uint64_t publisher) { on_lost(publisher); }) {}

  struct Entry {
    msg::ServiceHealth last;
    uint64_t publisher = 0;
    bool lost = false;
    bool disposed = false;
    std::chrono::steady_clock::time_point lost_at;
  };

  std::optional<Entry> find_pid(int pid) {
    std::lock_guard lock(mutex_);
    for (const auto& [id, e] : entries_)
      if (e.last.pid() == pid) return e;
    return std::nullopt;
  }

 private:
  void on_sample(const msg::ServiceHealth& h, const bus::SampleMeta& m) {
    std::lock_guard lock(mutex_);
    auto& e = entries_[h.instance_id().c_str()];
    if (m.valid_data) {
      e.last = h;
      e.publisher = m.publisher_id;
    } else if (m.instance_state == bus::InstanceState::Disposed) {
      e.disposed = true;
    }
  }
  void on_lost(uint64_t publisher) {
    std::lock_guard lock(mutex_);
    for (auto& [id, e] : entries_)
      if (e.publisher == publisher && !e.lost) {
        e.lost = true;
        e.lost_at = std::chrono::steady_clock::now();
      }
  }

  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  bus::Reader<msg::ServiceHealth> reader_;
};

class RuntimeProcesses : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = vdt::testing::test_domain_id();
    vdt::testing::clean_shared_memory(domain_);
    bus::ParticipantOptions o;
    o.name = "test-observer";
    o.domain_id = domain_;
    observer_ = std::make_unique<bus::Participant>(o);
  }
  void TearDown() override {
    observer_.reset();
    vdt::testing::clean_shared_memory(domain_);
  }
  std::unique_ptr<ChildProcess> start_probe(std::vector<std::string> args = {}) {
    return std::make_unique<ChildProcess>(program_path("../tests/runtime_probe"), std::move(args));
  }

  int domain_ = 0;
  std::unique_ptr<bus::Participant> observer_;
};

}  // namespace

TEST_F(RuntimeProcesses, CommandCrossesToAServiceAndItsAnswerComesBack) {
  auto probe = start_probe();
  std::mutex m;
  std::vector<msg::Event> events;
  bus::Reader<msg::Event> reader(*observer_, bus::topics::event, [&](const msg::Event& e, const bus::SampleMeta& meta) {
    if (!meta.valid_data) return;
    std::lock_guard lock(m);
    events.push_back(e);
  });
  bus::Writer<msg::OperatorCommand> writer(*observer_, bus::topics::operator_command);
  ASSERT_TRUE(writer.wait_for_readers(1, 15s)) << probe->stderr_text();
  msg::OperatorCommand c;
  c.vehicle_id("kp2-1");
  c.sequence_number(41);
  c.kind(msg::COMMAND_KIND_HOLD);
  ASSERT_TRUE(writer.write(c));
  ASSERT_TRUE(eventually([&] { std::lock_guard lock(m); return !events.empty(); }, 10s));
  std::lock_guard lock(m);
  EXPECT_EQ(std::string(events[0].code().c_str()), "probe.command");
  EXPECT_EQ(events[0].related_sequence(), 41u);
  EXPECT_EQ(std::string(events[0].source().c_str()), "runtime-probe");
  EXPECT_EQ(std::string(events[0].vehicle_id().c_str()), "kp2-1");
}

TEST_F(RuntimeProcesses, HealthAppearsAndAKilledProcessIsReportedDeadWithinTwoSeconds) {
  HealthWatch watch(*observer_);
  auto probe = start_probe();
  ASSERT_TRUE(eventually([&] {
    auto e = watch.find_pid(probe->pid());
    return e && e->last.state() == msg::SERVICE_STATE_RUNNING;
  }, 15s)) << probe->stderr_text();
  EXPECT_EQ(std::string(watch.find_pid(probe->pid())->last.service().c_str()), "runtime-probe");
  const auto killed_at = std::chrono::steady_clock::now();
  probe->signal(SIGKILL);
  ASSERT_TRUE(eventually([&] { return watch.find_pid(probe->pid())->lost; }, 5s)) << "death never reported";
  const auto delay = watch.find_pid(probe->pid())->lost_at - killed_at;
  std::cout << "kill -9 reported dead after " << std::chrono::duration<double>(delay).count() << " s\n";
  EXPECT_LE(delay, 2s) << "death reported after " << std::chrono::duration<double>(delay).count() << " s";
  EXPECT_FALSE(watch.find_pid(probe->pid())->disposed);
}

TEST_F(RuntimeProcesses, SigtermStopsCleanlyAndDisposesHealth) {
  HealthWatch watch(*observer_);
  auto probe = start_probe();
  ASSERT_TRUE(eventually([&] { return watch.find_pid(probe->pid()).has_value(); }, 15s));
  // A stray SIGUSR1 (the runtime uses it internally) must neither kill the service nor disable SIGTERM.
  probe->signal(SIGUSR1);
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(probe->running());
  probe->signal(SIGTERM);
  auto rc = probe->wait(10s);
  ASSERT_TRUE(rc.has_value()) << "the service did not stop on SIGTERM";
  EXPECT_EQ(*rc, 0) << probe->stderr_text();
  EXPECT_TRUE(eventually([&] { return watch.find_pid(probe->pid())->disposed; }, 5s));
  EXPECT_NE(probe->stderr_text().find("service.stop"), std::string::npos);
}

TEST_F(RuntimeProcesses, BadConfigurationNamesFileKeyAndReason) {
  const std::string path = ::testing::TempDir() + "/probe_bad.yaml";
  {
    std::ofstream f(path);
    f << "probe:\n  reply_code: ok\n  reply_cod: typo\ndds:\n  domain_id: 999\n";
  }
  auto r = vdt::testing::run_program(program_path("../tests/runtime_probe"), {"--config", path});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("probe.reply_cod (line 3)"), std::string::npos) << r.err;

  std::ofstream(path) << "probe:\n  reply_code: [1, 2]\n";
  r = vdt::testing::run_program(program_path("../tests/runtime_probe"), {"--config", path});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find(path + ":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("probe.reply_code"), std::string::npos) << r.err;

  std::ofstream(path) << "probe:\n  reply_code: fine\n";
  r = vdt::testing::run_program(program_path("../tests/runtime_probe"), {"--config", path, "--check-config"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(RuntimeProcesses, VdtListsTheServiceAndEchoesItsTopic) {
  auto probe = start_probe();
  HealthWatch watch(*observer_);
  ASSERT_TRUE(eventually([&] { return watch.find_pid(probe->pid()).has_value(); }, 15s));
  auto list = vdt::testing::run_program(program_path("vdt"), {"list", "--wait", "2"});
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("runtime-probe"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("vdt/system/health"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("vdt::msg::ServiceHealth"), std::string::npos) << list.out;

  auto echo = vdt::testing::run_program(program_path("vdt"), {"echo", "vdt/system/health", "--count", "1", "--timeout", "10"});
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  auto j = msg::Json::parse(echo.out.substr(0, echo.out.find('\n')));
  EXPECT_EQ(j["service"], "runtime-probe");
  EXPECT_EQ(j["pid"], probe->pid());

  auto health = vdt::testing::run_program(program_path("vdt"), {"health", "--json", "--wait", "2"});
  ASSERT_EQ(health.exit_code, 0) << health.err;
  EXPECT_NE(health.out.find("\"status\":\"ALIVE\""), std::string::npos) << health.out;

  auto bad = vdt::testing::run_program(program_path("vdt"), {"echo", "vdt/no/such/topic", "--count", "1"});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("unknown topic 'vdt/no/such/topic'"), std::string::npos) << bad.err;
}

TEST(Programs, EveryBinaryAnswersHelpAndVersion) {
  for (const auto& name : {"vdt", "../tests/runtime_probe"}) {
    auto help = vdt::testing::run_program(program_path(name), {"--help"});
    EXPECT_EQ(help.exit_code, 0) << name;
    EXPECT_NE(help.out.find("Usage"), std::string::npos) << name << ": " << help.out;
    auto version = vdt::testing::run_program(program_path(name), {"--version"});
    EXPECT_EQ(version.exit_code, 0) << name;
    EXPECT_NE(version.out.find("0."), std::string::npos) << name;
  }
}
