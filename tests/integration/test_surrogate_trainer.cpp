// surrogate-trainer as a real process: a training request over the bus runs the job, and an observer sees its
// progress (stages in order, the fraction rising to 1, an ETA) and the AeroDB it wrote; requests that escape the
// spec folder, name a bad spec or reuse a job id are refused with the reason. From the command line, a bad
// spec fails with file, line and key.
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <mutex>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/testing/eventually.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using vdt::testing::eventually;

namespace {

// A small real job: CL_0 and Cm_0 from the viscous lattice (HF) and the vortex lattice (LF), subsets of each.
std::string small_spec(const fs::path& out) {
  const fs::path data = fs::path(VDT_SOURCE_DIR) / "data" / "aero";
  return "training:\n"
         "  database: {id: kp2-small, version: 0.0.1}\n"
         "  base: " + (fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json").string() + "\n"
         "  output: " + (out / "kp2-small.json").string() + "\n"
         "  report_dir: " + (out / "report").string() + "\n"
         "  datasets:\n"
         "    - {name: viscous, file: " + (data / "viscous-lattice" / "kp2-viscous-lattice.csv").string() +
         ", exclude: [unconverged], max_samples: 25}\n"
         "    - {name: vlm, file: " + (data / "vlm" / "kp2-vlm.csv").string() + ", max_samples: 40}\n"
         "  groups:\n"
         "    - {term: \"0\", coefficients: [CL, Cm], high: viscous, low: [vlm]}\n"
         "  domain: {alpha_deg: [-20, 30], beta_max_deg: 20, blend_deg: 5}\n"
         "  kriging: {starts: 2, threads: 2}\n";
}

}  // namespace

TEST(SurrogateTrainer, RunsATrainingRequestFromTheBusWithItsProgressSeenByAnObserver) {
  const int domain = vdt::testing::test_domain_id();
  vdt::testing::clean_shared_memory(domain);
  const fs::path dir = fs::path(::testing::TempDir()) / ("trainer-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "specs");
  std::ofstream(dir / "specs" / "small.yaml") << small_spec(dir / "out");
  std::ofstream(dir / "specs" / "bad.yaml") << small_spec(dir / "out") << "  colour: blue\n";
  std::ofstream(dir / "trainer.yaml") << "surrogate_trainer:\n  spec_dir: specs\n";

  bus::ParticipantOptions o;
  o.name = "test-observer";
  o.domain_id = domain;
  bus::Participant observer(o);
  std::mutex m;
  std::map<std::string, std::vector<msg::TrainingProgress>> progress;
  bus::Reader<msg::TrainingProgress> reader(observer, bus::topics::training_progress,
                                            [&](const msg::TrainingProgress& p, const bus::SampleMeta& meta) {
                                              if (!meta.valid_data) return;
                                              std::lock_guard lock(m);
                                              progress[p.job_id().c_str()].push_back(p);
                                            });
  bus::Writer<msg::TrainingRequest> requests(observer, bus::topics::training_request);
  auto last_stage = [&](const std::string& job) {
    std::lock_guard lock(m);
    auto it = progress.find(job);
    return it == progress.end() || it->second.empty() ? msg::TRAINING_STAGE_QUEUED : it->second.back().stage();
  };
  auto request = [&](const std::string& job, const std::string& spec) {
    msg::TrainingRequest r;
    r.job_id(job);
    r.requester("test");
    r.spec_path(spec);
    requests.write(r);
  };

  vdt::testing::ChildProcess trainer(vdt::testing::program_path("surrogate-trainer"), {"--config", (dir / "trainer.yaml").string()});
  ASSERT_TRUE(requests.wait_for_readers(1, 15s)) << trainer.stderr_text();
  request("job-1", "small.yaml");
  ASSERT_TRUE(eventually([&] {
    const auto s = last_stage("job-1");
    return s == msg::TRAINING_STAGE_DONE || s == msg::TRAINING_STAGE_FAILED;
  }, 120s)) << trainer.stderr_text();
  {
    std::lock_guard lock(m);
    const auto& p = progress["job-1"];
    ASSERT_EQ(p.back().stage(), msg::TRAINING_STAGE_DONE) << p.back().detail();
    EXPECT_EQ(p.front().stage(), msg::TRAINING_STAGE_LOADING);
    bool fitted_low = false, fitted_high = false, eta = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      fitted_low = fitted_low || p[i].stage() == msg::TRAINING_STAGE_FITTING_LOW_FIDELITY;
      fitted_high = fitted_high || p[i].stage() == msg::TRAINING_STAGE_FITTING_HIGH_FIDELITY;
      eta = eta || (p[i].stage() == msg::TRAINING_STAGE_FITTING_HIGH_FIDELITY && p[i].eta_s() >= 0);
      if (i > 0) {
        EXPECT_GE(p[i].fraction_done(), p[i - 1].fraction_done()) << "progress never goes back";
      }
    }
    EXPECT_TRUE(fitted_low && fitted_high && eta);
    EXPECT_DOUBLE_EQ(p.back().fraction_done(), 1.0);
  }
  const auto db = vdt::aero::read_aerodb(dir / "out" / "kp2-small.json");
  EXPECT_EQ(db.info().id, "kp2-small");
  EXPECT_TRUE(db.find(*vdt::aero::parse_table_name("CL_0"))->has_variance());
  EXPECT_TRUE(fs::exists(dir / "out" / "report" / "report.md"));

  request("job-2", "../trainer.yaml");
  request("job-3", "bad.yaml");
  request("job-1", "small.yaml");
  ASSERT_TRUE(eventually([&] {
    return last_stage("job-2") == msg::TRAINING_STAGE_FAILED && last_stage("job-3") == msg::TRAINING_STAGE_FAILED;
  }, 60s)) << trainer.stderr_text();
  {
    std::lock_guard lock(m);
    EXPECT_NE(std::string(progress["job-2"].back().detail().c_str()).find("leaves the trainer's spec folder"), std::string::npos);
    const std::string bad = progress["job-3"].back().detail().c_str();
    EXPECT_NE(bad.find("bad.yaml"), std::string::npos) << bad;
    EXPECT_NE(bad.find("colour"), std::string::npos) << bad;
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(m);
    const auto& p = progress["job-1"];
    return p.back().stage() == msg::TRAINING_STAGE_FAILED &&
           std::string(p.back().detail().c_str()).find("was used before") != std::string::npos;
  }, 20s));

  trainer.signal(SIGTERM);
  EXPECT_EQ(trainer.wait(20s).value_or(-1), 0) << trainer.stderr_text();

  // The command line: a bad spec fails naming the file, the line and the key.
  auto r = vdt::testing::run_program(vdt::testing::program_path("surrogate-trainer"),
                                     {"--spec", (dir / "specs" / "bad.yaml").string(), "--domain", std::to_string(domain)}, 60s);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;
  fs::remove_all(dir);
  vdt::testing::clean_shared_memory(domain);
}

// The command line's overrides (the refinement loop's): another output and report folder, and CFD cases held out
// of training by site; a malformed site is a usage error naming it.
TEST(SurrogateTrainer, CommandLineOverridesOutputReportAndHoldout) {
  const int domain = vdt::testing::test_domain_id();
  vdt::testing::clean_shared_memory(domain);
  const fs::path dir = fs::path(::testing::TempDir()) / ("trainer-cli-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path data = fs::path(VDT_SOURCE_DIR) / "data" / "aero";
  std::ofstream(dir / "cfd.yaml")
      << "training:\n"
         "  database: {id: kp2-cli, version: 0.0.1}\n"
         "  base: " << (fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json").string() << "\n"
         "  output: " << (dir / "spec-output.json").string() << "\n"
         "  report_dir: " << (dir / "spec-report").string() << "\n"
         "  datasets:\n"
         "    - {name: cfd, file: " << (data / "cfd" / "kp2-cfd.csv").string() << "}\n"
         "    - {name: vlm, file: " << (data / "vlm" / "kp2-vlm.csv").string() << ", max_samples: 40}\n"
         "  groups:\n"
         "    - {term: \"0\", coefficients: [CL], high: cfd, low: [vlm]}\n"
         "  domain: {alpha_deg: [-20, 30], beta_max_deg: 20, blend_deg: 5}\n"
         "  kriging: {starts: 2, threads: 2}\n";
  const std::string program = vdt::testing::program_path("surrogate-trainer");
  auto bad = vdt::testing::run_program(program, {"--spec", (dir / "cfd.yaml").string(), "--holdout", "10deg",
                                                 "--domain", std::to_string(domain)}, 30s);
  EXPECT_EQ(bad.exit_code, 64) << bad.err;
  EXPECT_NE(bad.err.find("'10deg'"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("ALPHA_DEG:BETA_DEG"), std::string::npos) << bad.err;

  auto r = vdt::testing::run_program(program, {"--spec", (dir / "cfd.yaml").string(), "--output",
                                               (dir / "round" / "db.json").string(), "--report-dir",
                                               (dir / "round" / "report").string(), "--holdout", "10:0", "--holdout",
                                               "0:0", "--domain", std::to_string(domain)}, 120s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "spec-output.json"));
  EXPECT_EQ(vdt::aero::read_aerodb(dir / "round" / "db.json").info().id, "kp2-cli");
  std::ifstream in(dir / "round" / "report" / "report.json");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("\"holdout_samples\": 2"), std::string::npos) << report.substr(0, 2000);
  fs::remove_all(dir);
  vdt::testing::clean_shared_memory(domain);
}
