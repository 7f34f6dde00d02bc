// The recorder and the vdt recording tools as real processes on a real bus: a known stream recorded until
// SIGTERM and read back by our reader and by the independent npm MCAP reader + OMG IDL CDR decoder; kill -9
// and `vdt recover`; replay timing at speed 1 and 2 and seek; CSV and SQLite export; the report; bad config.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <sstream>

#include "vdt/bus/reader.hpp"
#include "vdt/mcap/error.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/writer.hpp"
#include "vdt/msg/flatten.hpp"
#include "vdt/msg/json.hpp"
#include "vdt/recorder/catalog.hpp"
#include "vdt/recorder/cdr.hpp"
#include "vdt/testing/child_process.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace rec = vdt::recorder;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using vdt::testing::ChildProcess;
using vdt::testing::program_path;
using vdt::testing::run_program;

namespace {

constexpr int kTwinCount = 500;
constexpr int kPhysicalCount = 250;
const std::string kTwinJson =
    R"({"vehicle_id":"kp2-1","source":"STATE_SOURCE_TWIN","velocity_ned_mps":{"x":12.5,"y":-3.25,"z":-1.5},)"
    R"("attitude":{"w":0.9238795325112867,"x":0,"y":0,"z":0.3826834323650898},"flight_mode":"FLIGHT_MODE_OFFBOARD",)"
    R"("actuators":{"rotor_throttle":[0.1,0.2,0.3,0.4],"front_tilt_cmd_rad":1.2,"aileron_rad":0,)"
    R"("ruddervator_left_rad":0,"ruddervator_right_rad":0},"armed":true,"aerodb_version":"kp2@1"})";
const std::string kPhysicalJson =
    R"({"vehicle_id":"kp2-1","source":"STATE_SOURCE_PHYSICAL","velocity_ned_mps":{"x":12.0,"y":-3.0,"z":-1.25},)"
    R"("attitude":{"w":0.9659258262890683,"x":0,"y":0,"z":0.25881904510252074},"flight_mode":"FLIGHT_MODE_OFFBOARD"})";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("vdt_test_recorder_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::unique_ptr<ChildProcess> start_recorder(const fs::path& dir, const std::string& name,
                                             std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"--output-dir", dir.string(), "--file-name", name};
  args.insert(args.end(), extra.begin(), extra.end());
  auto p = std::make_unique<ChildProcess>(program_path("recorder"), args);
  EXPECT_TRUE(p->wait_for_output("recording.start", 20s)) << p->stderr_text();
  return p;
}

std::vector<msg::VehicleState> states_of(const vdt::mcap::Reader& r, const std::string& topic,
                                         std::vector<vdt::mcap::Message>* raw = nullptr) {
  std::vector<msg::VehicleState> out;
  vdt::mcap::MessageFilter f;
  f.topics = {topic};
  for (auto& m : r.read_messages(f)) {
    out.push_back(rec::deserialize_cdr<msg::VehicleState>(m.data));
    if (raw) raw->push_back(std::move(m));
  }
  return out;
}

// One recording of a twin stream (500 at 100 Hz) and a physical stream (250 at 50 Hz), shared by the tests
// that read it back (interop, export, report): recorded once, stopped by SIGTERM.
class RecordedFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    vdt::testing::clean_shared_memory(vdt::testing::test_domain_id());
    dir_ = fresh_dir("flight");
    auto recorder = start_recorder(dir_, "flight");
    ChildProcess twin(program_path("vdt"), {"pub", "vdt/twin/vehicle_state", kTwinJson, "--rate", "100",
                                            "--count", std::to_string(kTwinCount), "--wait-readers", "20"});
    ChildProcess physical(program_path("vdt"),
                          {"pub", "vdt/physical/vehicle_state", kPhysicalJson, "--rate", "50", "--count",
                           std::to_string(kPhysicalCount), "--wait-readers", "20"});
    pub_rc_ = {twin.wait(60s).value_or(-1), physical.wait(60s).value_or(-1)};
    std::this_thread::sleep_for(500ms);  // reliable delivery of the last samples to the recorder
    recorder->signal(SIGTERM);
    recorder_rc_ = recorder->wait(20s).value_or(-1);
    recorder_log_ = recorder->stderr_text();
    file_ = dir_ / "flight.mcap";
  }
  static void TearDownTestSuite() { vdt::testing::clean_shared_memory(vdt::testing::test_domain_id()); }
  void SetUp() override {
    ASSERT_EQ(pub_rc_.first, 0);
    ASSERT_EQ(pub_rc_.second, 0);
    ASSERT_EQ(recorder_rc_, 0) << recorder_log_;
    ASSERT_TRUE(fs::exists(file_)) << recorder_log_;
  }

  static inline fs::path dir_, file_;
  static inline std::pair<int, int> pub_rc_;
  static inline int recorder_rc_ = -1;
  static inline std::string recorder_log_;
};

}  // namespace

TEST_F(RecordedFlight, EverySampleIsInTheFileWithReceptionAndSourceTimes) {
  vdt::mcap::Reader r(file_.string());
  r.verify();
  std::vector<vdt::mcap::Message> raw;
  const auto twin = states_of(r, "vdt/twin/vehicle_state", &raw);
  ASSERT_EQ(twin.size(), static_cast<size_t>(kTwinCount)) << recorder_log_;
  std::set<uint32_t> seqs;
  for (size_t i = 0; i < twin.size(); ++i) {
    seqs.insert(twin[i].sequence_number());
    EXPECT_EQ(std::string(twin[i].vehicle_id().c_str()), "kp2-1");
    EXPECT_EQ(twin[i].velocity_ned_mps().x(), 12.5);
    EXPECT_EQ(twin[i].actuators().rotor_throttle()[2], 0.3);
    EXPECT_EQ(twin[i].flight_mode(), msg::FLIGHT_MODE_OFFBOARD);
    // publish_time is the DDS source stamp (written just after stamp_ns was set), log_time the reception.
    const int64_t pub = static_cast<int64_t>(raw[i].publish_time),
                  log = static_cast<int64_t>(raw[i].log_time);
    EXPECT_LT(std::abs(pub - twin[i].stamp_ns()), 1'000'000'000);
    EXPECT_GE(log, pub - 10'000'000) << "received before it was sent (same host clock)";
    EXPECT_LT(log - pub, 5'000'000'000);
  }
  EXPECT_EQ(seqs.size(), static_cast<size_t>(kTwinCount));
  EXPECT_EQ(*seqs.rbegin(), static_cast<uint32_t>(kTwinCount - 1));
  EXPECT_EQ(states_of(r, "vdt/physical/vehicle_state").size(), static_cast<size_t>(kPhysicalCount));

  // Every catalog topic has a channel: omgidl schema named by type, cdr, QoS and key in the metadata.
  std::map<std::string, vdt::mcap::Channel> channels;
  for (const auto& [id, c] : r.channels()) channels[c.topic] = c;
  bus::for_each_topic([&](const auto& topic) {
    using T = typename std::remove_cvref_t<decltype(topic)>::Type;
    ASSERT_TRUE(channels.count(std::string(topic.name))) << topic.name;
    const auto& c = channels[std::string(topic.name)];
    EXPECT_EQ(c.message_encoding, "cdr");
    EXPECT_EQ(c.metadata.at("dds.qos.profile"), topic.qos.name);
    EXPECT_EQ(c.metadata.at("dds.key"), msg::reflect::StructInfo<T>::key_field);
    const auto& s = r.schemas().at(c.schema_id);
    EXPECT_EQ(s.encoding, "omgidl");
    EXPECT_EQ(s.name, msg::reflect::StructInfo<T>::type_name);
    EXPECT_EQ(std::string(s.data.begin(), s.data.end()), msg::reflect::StructInfo<T>::idl_schema());
  });

  std::map<std::string, vdt::mcap::KeyValueMap> meta;
  for (const auto& m : r.metadata()) meta[m.name] = m.metadata;
  ASSERT_TRUE(meta.count("vdt.recorder.run"));
  ASSERT_TRUE(meta.count("vdt.recorder.summary"));
  EXPECT_EQ(meta["vdt.recorder.run"]["domain_id"], std::to_string(vdt::testing::test_domain_id()));
  EXPECT_FALSE(meta["vdt.recorder.run"]["recorder_version"].empty());
  const auto& sum = meta["vdt.recorder.summary"];
  EXPECT_EQ(sum.at("topic.vdt/twin/vehicle_state.written"), std::to_string(kTwinCount));
  EXPECT_EQ(sum.at("topic.vdt/twin/vehicle_state.received"), std::to_string(kTwinCount));
  EXPECT_EQ(sum.at("topic.vdt/physical/vehicle_state.written"), std::to_string(kPhysicalCount));
  EXPECT_EQ(sum.at("total.overflow"), "0");
  EXPECT_EQ(sum.at("total.lost"), "0");
  EXPECT_EQ(sum.at("total.rejected"), "0");
  EXPECT_GT(std::stoll(sum.at("stop_time_ns")), std::stoll(meta["vdt.recorder.run"]["start_time_ns"]));
  EXPECT_EQ(sum.at("stop_signal"), std::to_string(SIGTERM));
  EXPECT_FALSE(sum.at("hosts").empty());
}

TEST_F(RecordedFlight, TheIndependentNpmReaderDecodesTheSameSamples) {
  if (!have("node") || !have("npm")) GTEST_SKIP() << "node and npm are not installed: interop not checked";
  const fs::path harness = fs::path(VDT_SOURCE_DIR) / "tests" / "interop" / "mcap";
  const auto work = fresh_dir("npm");
  if (!fs::exists(harness / "node_modules" / "@mcap" / "core")) {
    const std::string cmd = "cd '" + harness.string() + "' && npm install --no-audit --no-fund >'" +
                            (work / "npm.log").string() + "' 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(work / "npm.log");
  }
  const auto out = work / "dump.jsonl", err = work / "dump.err";
  const std::string cmd = "node '" + (harness / "dump_mcap.js").string() + "' '" + file_.string() + "' >'" +
                          out.string() + "' 2>'" + err.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(err);

  vdt::mcap::Reader r(file_.string());
  std::vector<vdt::mcap::Message> raw;
  const auto ours = states_of(r, "vdt/twin/vehicle_state", &raw);
  std::map<uint64_t, size_t> by_log_time;
  for (size_t i = 0; i < raw.size(); ++i) by_log_time[raw[i].log_time] = i;

  std::istringstream lines(slurp(out));
  std::string line;
  size_t matched = 0, total = 0;
  msg::Json summary;
  while (std::getline(lines, line)) {
    auto j = msg::Json::parse(line);
    if (j["kind"] == "summary") {
      summary = j;
      continue;
    }
    ++total;
    if (j["topic"] != "vdt/twin/vehicle_state") continue;
    EXPECT_EQ(j["schema"], "vdt::msg::VehicleState");
    const uint64_t log = std::stoull(j["log_time"].get<std::string>());
    ASSERT_TRUE(by_log_time.count(log)) << line;
    const auto& mine = ours[by_log_time[log]];
    const auto& f = j["fields"];
    EXPECT_EQ(std::stoull(j["publish_time"].get<std::string>()), raw[by_log_time[log]].publish_time);
    EXPECT_EQ(f["vehicle_id"], mine.vehicle_id().c_str());
    EXPECT_EQ(f["sequence_number"].get<uint32_t>(), mine.sequence_number());
    EXPECT_EQ(std::stoll(f["stamp_ns"].get<std::string>()), mine.stamp_ns());
    EXPECT_EQ(f["velocity_ned_mps"]["x"].get<double>(), mine.velocity_ned_mps().x());
    EXPECT_EQ(f["velocity_ned_mps"]["y"].get<double>(), mine.velocity_ned_mps().y());
    EXPECT_EQ(f["attitude"]["z"].get<double>(), mine.attitude().z());
    EXPECT_EQ(f["actuators"]["rotor_throttle"][2].get<double>(), mine.actuators().rotor_throttle()[2]);
    EXPECT_EQ(f["flight_mode"].get<int>(), static_cast<int>(mine.flight_mode()));
    EXPECT_EQ(f["armed"].get<bool>(), mine.armed());
    EXPECT_EQ(f["aerodb_version"], mine.aerodb_version().c_str());
    ++matched;
  }
  EXPECT_EQ(matched, static_cast<size_t>(kTwinCount));
  EXPECT_EQ(total, r.statistics().message_count);
  EXPECT_EQ(summary["statistics_message_count"], std::to_string(r.statistics().message_count));
  EXPECT_EQ(summary["data_crc_checked"], true);
}

TEST_F(RecordedFlight, ExportsCsvAndSqliteWithFlattenedTypedColumns) {
  const auto dir = fresh_dir("export");
  auto csv = run_program(program_path("vdt"), {"export", file_.string(), "--csv", (dir / "csv").string()});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  std::istringstream in(slurp(dir / "csv" / "vdt_twin_vehicle_state.csv"));
  std::string header, row;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::stringstream h(header); std::getline(h, row, ',');) names.push_back(row);
  auto col = [&](const std::string& n) {
    auto it = std::find(names.begin(), names.end(), n);
    EXPECT_NE(it, names.end()) << n << " not in " << header;
    return static_cast<size_t>(it - names.begin());
  };
  const size_t c_log = col("log_time"), c_vx = col("velocity_ned_mps.x"), c_mode = col("flight_mode"),
               c_thr = col("actuators.rotor_throttle[3]"), c_seq = col("sequence_number"),
               c_pub = col("publish_time");
  EXPECT_EQ(names.size(), msg::flat::columns<msg::VehicleState>().size() + 2);
  size_t rows = 0;
  std::set<std::string> seqs;
  uint64_t last_log = 0;
  while (std::getline(in, row)) {
    std::vector<std::string> cells;
    for (std::stringstream r(row); std::getline(r, header, ',');) cells.push_back(header);
    ASSERT_EQ(cells.size(), names.size()) << row;
    EXPECT_EQ(cells[c_vx], "12.5");
    EXPECT_EQ(cells[c_mode], "FLIGHT_MODE_OFFBOARD");
    EXPECT_EQ(cells[c_thr], "0.4");
    EXPECT_GE(std::stoull(cells[c_log]), last_log) << "rows in log-time order";
    EXPECT_GT(std::stoull(cells[c_pub]), 0u);
    last_log = std::stoull(cells[c_log]);
    seqs.insert(cells[c_seq]);
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<size_t>(kTwinCount));
  EXPECT_EQ(seqs.size(), static_cast<size_t>(kTwinCount));
  EXPECT_TRUE(fs::exists(dir / "csv" / "vdt_system_health.csv"));
  // Existing output is not overwritten without --force.
  EXPECT_NE(
      run_program(program_path("vdt"), {"export", file_.string(), "--csv", (dir / "csv").string()}).exit_code,
      0);

  const auto db_path = dir / "flight.db";
  auto sq = run_program(program_path("vdt"), {"export", file_.string(), "--sqlite", db_path.string()});
  ASSERT_EQ(sq.exit_code, 0) << sq.err;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto query = [&](const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    std::vector<std::string> out;
    if (st && sqlite3_step(st) == SQLITE_ROW)
      for (int i = 0; i < sqlite3_column_count(st); ++i)
        out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, i)));
    sqlite3_finalize(st);
    return out;
  };
  EXPECT_EQ(query("SELECT count(*), count(DISTINCT sequence_number) FROM vdt_twin_vehicle_state"),
            (std::vector<std::string>{std::to_string(kTwinCount), std::to_string(kTwinCount)}));
  EXPECT_EQ(
      query("SELECT typeof(log_time), typeof(\"velocity_ned_mps.y\"), typeof(flight_mode), typeof(armed), "
            "\"velocity_ned_mps.y\", flight_mode, armed FROM vdt_twin_vehicle_state LIMIT 1"),
      (std::vector<std::string>{"integer", "real", "text", "integer", "-3.25", "FLIGHT_MODE_OFFBOARD", "1"}));
  EXPECT_EQ(query("SELECT count(*), min(\"velocity_ned_mps.x\") FROM vdt_physical_vehicle_state"),
            (std::vector<std::string>{std::to_string(kPhysicalCount), "12.0"}));
  sqlite3_close(db);
}

TEST_F(RecordedFlight, ReportHasChartsAndASummaryWithCountsAndRates) {
  const auto dir = fresh_dir("report");
  auto r = run_program(program_path("vdt"), {"report", file_.string(), "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto* png :
       {"velocity_north.png", "velocity_east.png", "velocity_down.png", "heading.png", "vehicle_state.png"}) {
    const cv::Mat img = cv::imread((dir / png).string());
    ASSERT_FALSE(img.empty()) << png;
    EXPECT_GE(img.cols, 800) << png;
    // The twin (blue) and physical (orange) curves are drawn: pixels of both colours exist.
    size_t twin_px = 0, phys_px = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const auto p = img.at<cv::Vec3b>(y, x);  // BGR
        if (p[0] == 178 && p[1] == 114 && p[2] == 0) ++twin_px;
        if (p[0] == 0 && p[1] == 159 && p[2] == 230) ++phys_px;
      }
    EXPECT_GT(twin_px, 100u) << png;
    EXPECT_GT(phys_px, 100u) << png;
  }
  const auto j = msg::Json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(j["topics"]["vdt/twin/vehicle_state"]["messages"], kTwinCount);
  EXPECT_EQ(j["topics"]["vdt/physical/vehicle_state"]["messages"], kPhysicalCount);
  EXPECT_NEAR(j["topics"]["vdt/twin/vehicle_state"]["rate_hz"].get<double>(), 100.0, 25.0);
  EXPECT_NEAR(j["topics"]["vdt/physical/vehicle_state"]["rate_hz"].get<double>(), 50.0, 12.5);
  EXPECT_EQ(j["clean_stop"], true);
  EXPECT_EQ(j["vehicle_tracks"].size(), 2u);
  const auto md = slurp(dir / "summary.md");
  EXPECT_NE(md.find("| `vdt/twin/vehicle_state` | vdt::msg::VehicleState | 500 |"), std::string::npos) << md;
}

class RecorderProcess : public ::testing::Test {
 protected:
  void SetUp() override { vdt::testing::clean_shared_memory(vdt::testing::test_domain_id()); }
  void TearDown() override { vdt::testing::clean_shared_memory(vdt::testing::test_domain_id()); }
};

TEST_F(RecorderProcess, KillNineLosesAtMostTheOpenChunkAndRecoverMakesAValidFile) {
  const auto dir = fresh_dir("kill");
  auto recorder = start_recorder(dir, "cut", {"--include", "vdt/twin/*"});
  constexpr int n = 300;
  ChildProcess pub(program_path("vdt"), {"pub", "vdt/twin/vehicle_state", kTwinJson, "--rate", "100",
                                         "--count", std::to_string(n), "--wait-readers", "20"});
  ASSERT_EQ(pub.wait(60s).value_or(-1), 0);
  recorder->signal(SIGKILL);
  ASSERT_TRUE(recorder->wait(10s).has_value());
  const auto cut = dir / "cut.mcap", fixed = dir / "fixed.mcap";
  try {
    vdt::mcap::Reader r(cut.string());
    ADD_FAILURE() << "a file cut by kill -9 opened as complete";
  } catch (const vdt::mcap::McapError& e) {
    EXPECT_EQ(e.kind(), vdt::mcap::ErrorKind::kTruncated) << e.what();
  }
  auto r = run_program(program_path("vdt"), {"recover", cut.string(), fixed.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("cut (no footer)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kept:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lost:"), std::string::npos) << r.out;
  vdt::mcap::Reader fixed_reader(fixed.string());
  fixed_reader.verify();
  const auto kept = states_of(fixed_reader, "vdt/twin/vehicle_state");
  std::set<uint32_t> seqs;
  for (const auto& s : kept) seqs.insert(s.sequence_number());
  // At 100 Hz one second (the chunk's age limit) is 100 samples; the slack covers a loaded machine.
  const int lost = n - static_cast<int>(seqs.size());
  std::cout << "kill -9: kept " << seqs.size() << " of " << n << " samples\n" << r.out;
  EXPECT_LE(lost, 150);
  for (int i = 0; i < n - 150; ++i) EXPECT_TRUE(seqs.count(static_cast<uint32_t>(i))) << "lost sample " << i;
  EXPECT_NE(r.out.find("kept:   " + std::to_string(fixed_reader.statistics().message_count) + " messages"),
            std::string::npos)
      << r.out;
  std::set<std::string> names;
  for (const auto& m : fixed_reader.metadata()) names.insert(m.name);
  EXPECT_TRUE(names.count("vdt.recorder.run"));
  EXPECT_FALSE(names.count("vdt.recorder.summary")) << "no summary: the recorder never stopped cleanly";
  // OUT is never the input and is not overwritten without --force.
  EXPECT_NE(run_program(program_path("vdt"), {"recover", cut.string(), fixed.string()}).exit_code, 0);
}

namespace {

// A recording made here with known log times: intervals alternate 20 ms and 60 ms.
fs::path write_timed_recording(const fs::path& dir, int n, std::vector<uint64_t>& log_times) {
  const auto path = dir / "timed.mcap";
  vdt::mcap::Writer w(path.string(), {});
  const auto spec = rec::channel_spec(bus::topics::twin_state);
  const auto s = w.add_schema(spec.schema_name, "omgidl", std::string_view(spec.schema_text));
  const auto c = w.add_channel(s, spec.topic, "cdr", spec.metadata);
  uint64_t t = 1'800'000'000'000'000'000ull;
  for (int i = 0; i < n; ++i) {
    msg::VehicleState v;
    v.vehicle_id("kp2-replay");
    v.sequence_number(static_cast<uint32_t>(i));
    v.stamp_ns(static_cast<int64_t>(t));
    w.write(c, t, t - 1000, rec::serialize_cdr(v));
    log_times.push_back(t);
    t += (i % 2 ? 60'000'000ull : 20'000'000ull);
  }
  w.close();
  return path;
}

struct Arrival {
  uint32_t seq;
  int64_t stamp_ns;
  std::chrono::steady_clock::time_point at;
};

std::vector<Arrival> replay_and_watch(const fs::path& file, std::vector<std::string> extra, size_t expect) {
  bus::ParticipantOptions o;
  o.name = "test-replay-observer";
  o.domain_id = vdt::testing::test_domain_id();
  bus::Participant p(o);
  std::mutex m;
  std::vector<Arrival> got;
  bus::Reader<msg::VehicleState> reader(
      p, bus::topics::twin_state, [&](const msg::VehicleState& s, const bus::SampleMeta& meta) {
        if (!meta.valid_data) return;
        std::lock_guard lock(m);
        got.push_back({s.sequence_number(), s.stamp_ns(), std::chrono::steady_clock::now()});
      });
  std::vector<std::string> args{"replay", file.string(), "--wait-readers", "20", "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = run_program(program_path("vdt"), args, 60s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard lock(m);
      if (got.size() >= expect) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::lock_guard lock(m);
  return got;
}

// Median absolute error of the inter-arrival intervals against the recorded ones scaled by 1/speed.
double median_interval_error_ms(const std::vector<Arrival>& got, const std::vector<uint64_t>& log_times,
                                double speed) {
  std::vector<double> errors;
  for (size_t i = 1; i < got.size(); ++i) {
    const double want = static_cast<double>(log_times[got[i].seq] - log_times[got[i - 1].seq]) * 1e-6 / speed;
    const double have_ms = std::chrono::duration<double, std::milli>(got[i].at - got[i - 1].at).count();
    errors.push_back(std::abs(have_ms - want));
  }
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2), errors.end());
  return errors[errors.size() / 2];
}

}  // namespace

TEST_F(RecorderProcess, ReplayKeepsTheRecordedTimingAtSpeedOneAndTwo) {
  const auto dir = fresh_dir("replay");
  std::vector<uint64_t> log_times;
  constexpr int n = 41;  // 20 x (20 + 60 ms): 1.6 s of recording
  const auto file = write_timed_recording(dir, n, log_times);
  const double recorded_s = static_cast<double>(log_times.back() - log_times.front()) * 1e-9;
  for (double speed : {1.0, 2.0}) {
    const auto got = replay_and_watch(file, {"--speed", std::to_string(speed)}, n);
    ASSERT_EQ(got.size(), static_cast<size_t>(n)) << "speed " << speed;
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(got[i].seq, static_cast<uint32_t>(i)) << "in order";
      EXPECT_EQ(static_cast<uint64_t>(got[i].stamp_ns), log_times[i]) << "contents as recorded";
    }
    const double span = std::chrono::duration<double>(got.back().at - got.front().at).count();
    const double median_err = median_interval_error_ms(got, log_times, speed);
    std::cout << "replay speed " << speed << ": span " << span << " s (recorded " << recorded_s / speed
              << " s), median interval error " << median_err << " ms\n";
    // Generous: the machine is shared. A replay ignoring timing would span ~0 s; one ignoring speed 2x off.
    EXPECT_NEAR(span, recorded_s / speed, 0.15 * recorded_s / speed + 0.05) << "speed " << speed;
    EXPECT_LT(median_err, 12.0) << "speed " << speed;
  }
}

TEST_F(RecorderProcess, ReplaySeeksWithStartAndSelectsTopics) {
  const auto dir = fresh_dir("seek");
  std::vector<uint64_t> log_times;
  const auto file = write_timed_recording(dir, 41, log_times);
  // --start 0.8 s: the first sample at or after 0.8 s of recording (sample 20 at exactly 0.8 s).
  const auto got = replay_and_watch(file, {"--start", "0.8", "--speed", "4"}, 21);
  ASSERT_EQ(got.size(), 21u);
  EXPECT_EQ(got.front().seq, 20u);
  EXPECT_EQ(got.back().seq, 40u);
  // A topic pattern that matches nothing in the file: nothing to replay, an error.
  auto r = run_program(program_path("vdt"), {"replay", file.string(), "--topics", "vdt/physical/*", "-q"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no topic"), std::string::npos) << r.err;
}

TEST_F(RecorderProcess, ReplayStartedPausedWaitsForSigusr2AndThenPlaysEverything) {
  const auto dir = fresh_dir("pause");
  std::vector<uint64_t> log_times;
  const auto file = write_timed_recording(dir, 11, log_times);
  bus::ParticipantOptions o;
  o.name = "test-pause-observer";
  o.domain_id = vdt::testing::test_domain_id();
  bus::Participant p(o);
  std::atomic<int> got{0};
  bus::Reader<msg::VehicleState> reader(p, bus::topics::twin_state,
                                        [&](const msg::VehicleState&, const bus::SampleMeta& m) {
                                          if (m.valid_data) ++got;
                                        });
  ChildProcess replay(program_path("vdt"), {"replay", file.string(), "--paused", "--wait-readers", "20"});
  ASSERT_TRUE(reader.wait_for_writers(1, 20s)) << replay.stderr_text();
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(got.load(), 0) << "samples published while paused";
  replay.signal(SIGUSR2);
  ASSERT_EQ(replay.wait(30s).value_or(-1), 0) << replay.stderr_text();
  EXPECT_NE(replay.stderr_text().find("resumed"), std::string::npos) << replay.stderr_text();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (got.load() < 11 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(got.load(), 11);
}

// An unpaced burst of 100 000 VehicleState samples over the bus, from a writer that keeps its samples until they
// are acknowledged (vdt pub --keep-all), is recorded whole: the recorder's keep-all readers refuse a sample
// rather than overwrite one, and the writer resends it. Every sequence number once, nothing counted lost.
TEST_F(RecorderProcess, AnUnpacedBurstOfAHundredThousandStatesIsRecordedWhole) {
  constexpr int kBurst = 100000;
  const auto dir = fresh_dir("burst");
  auto recorder = start_recorder(dir, "burst", {"--include", "vdt/twin/*"});
  ChildProcess pub(program_path("vdt"), {"pub", "vdt/twin/vehicle_state", kTwinJson, "--count",
                                         std::to_string(kBurst), "--keep-all", "1000", "--wait-readers", "20"});
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(pub.wait(400s).value_or(-1), 0) << pub.stderr_text();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  recorder->signal(SIGTERM);
  ASSERT_EQ(recorder->wait(60s).value_or(-1), 0) << recorder->stderr_text();

  vdt::mcap::Reader r((dir / "burst.mcap").string());
  r.verify();
  const auto twin = states_of(r, "vdt/twin/vehicle_state");
  std::vector<int> seen(kBurst, 0);
  for (const auto& s : twin)
    if (s.sequence_number() < static_cast<uint32_t>(kBurst)) ++seen[s.sequence_number()];
  EXPECT_EQ(twin.size(), static_cast<size_t>(kBurst)) << recorder->stderr_text();
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), kBurst) << "a sequence number missing or twice";
  std::map<std::string, vdt::mcap::KeyValueMap> meta;
  for (const auto& m : r.metadata()) meta[m.name] = m.metadata;
  const auto& sum = meta["vdt.recorder.summary"];
  EXPECT_EQ(sum.at("total.lost"), "0");
  EXPECT_EQ(sum.at("total.overflow"), "0");
  EXPECT_EQ(sum.at("reader_max_samples"), "65536");
  std::cout << "burst of " << kBurst << " published and acknowledged in " << seconds << " s ("
            << static_cast<int>(kBurst / seconds) << " samples/s), " << twin.size() << " recorded\n";
}

TEST_F(RecorderProcess, BadConfigurationIsRejectedWithFileKeyAndReason) {
  const auto dir = fresh_dir("config");
  const auto path = (dir / "recorder.yaml").string();
  std::ofstream(path) << "recorder:\n  output_dir: " << dir.string() << "\n  compresion: zstd\n";
  auto r = run_program(program_path("recorder"), {"--config", path, "--check-config"});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("recorder.compresion (line 3)"), std::string::npos) << r.err;

  std::ofstream(path) << "recorder:\n  include:\n    - 'vdt/twin/*'\n    - 'vdt/[physical'\n";
  r = run_program(program_path("recorder"), {"--config", path, "--check-config"});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find(path + ":4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("recorder.include[1]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("never closed"), std::string::npos) << r.err;

  std::ofstream(path) << "recorder:\n  exclude: ['vdt/nothing/*']\n";
  r = run_program(program_path("recorder"), {"--config", path, "--check-config"});
  EXPECT_EQ(r.exit_code, 78);
  EXPECT_NE(r.err.find("selects no topic"), std::string::npos) << r.err;

  // The shipped configuration is valid.
  r = run_program(program_path("recorder"),
                  {"--config", std::string(VDT_SOURCE_DIR) + "/config/recorder.yaml", "--check-config"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}
