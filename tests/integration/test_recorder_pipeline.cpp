// The DDS-free half of the recorder: topic patterns, config checks, CDR as on the wire, flattening, and the
// bounded queue + writer thread (overflow counted, never silent; split files; closing metadata).
#include <gtest/gtest.h>

#include <filesystem>

#include "vdt/mcap/reader.hpp"
#include "vdt/msg/flatten.hpp"
#include "vdt/recorder/catalog.hpp"
#include "vdt/recorder/cdr.hpp"
#include "vdt/recorder/config.hpp"
#include "vdt/recorder/decode.hpp"
#include "vdt/recorder/glob.hpp"
#include "vdt/recorder/recording.hpp"

namespace rec = vdt::recorder;
namespace msg = vdt::msg;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("vdt_recorder_pipeline_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

rec::RecorderConfig parse(const std::string& yaml) {
  auto doc = vdt::config::Document::parse(yaml, "test.yaml");
  auto c = rec::read_config(doc.root(), rec::catalog_topic_names());
  doc.reject_unknown_keys();
  return c;
}

msg::VehicleState state(uint32_t seq) {
  msg::VehicleState s;
  s.vehicle_id("kp2-7");
  s.sequence_number(seq);
  s.stamp_ns(1'700'000'000'000'000'000 + seq);
  s.velocity_ned_mps().x(0.5 * seq);
  s.actuators().rotor_throttle()[3] = 0.25;
  s.flight_mode(msg::FLIGHT_MODE_OFFBOARD);
  s.armed(true);
  return s;
}

}  // namespace

TEST(RecorderGlob, MatchesStarsSetsAndRejectsBadPatterns) {
  EXPECT_TRUE(rec::glob_match("*", "vdt/twin/vehicle_state"));
  EXPECT_TRUE(rec::glob_match("vdt/*/vehicle_state", "vdt/physical/vehicle_state"));
  EXPECT_FALSE(rec::glob_match("vdt/*/vehicle_state", "vdt/d2p/link_status"));
  EXPECT_TRUE(rec::glob_match("vdt/system/?ealth", "vdt/system/health"));
  EXPECT_TRUE(rec::glob_match("vdt/[dt]*", "vdt/d2p/link_status"));
  EXPECT_FALSE(rec::glob_match("vdt/[!dt]*", "vdt/twin/vehicle_state"));
  EXPECT_TRUE(rec::glob_match("vdt/[a-s]*", "vdt/physical/vehicle_state"));
  EXPECT_FALSE(rec::glob_match("vdt/twin", "vdt/twin/vehicle_state"));
  EXPECT_THROW(rec::check_pattern(""), rec::PatternError);
  EXPECT_THROW(rec::check_pattern("vdt/[twin"), rec::PatternError);
  EXPECT_THROW(rec::check_pattern("vdt/[]"), rec::PatternError);
  EXPECT_THROW(rec::check_pattern("vdt/twin]"), rec::PatternError);
  rec::TopicSelection s{{"vdt/*"}, {"vdt/system/*"}};
  EXPECT_TRUE(s.selects("vdt/twin/vehicle_state"));
  EXPECT_FALSE(s.selects("vdt/system/health"));
}

TEST(RecorderConfig, ReadsEveryKeyAndRejectsBadValuesWithFileKeyAndReason) {
  const auto c = parse(
      "recorder:\n  output_dir: /data/flights\n  file_name: flight_{date}_{domain}\n  include: "
      "['vdt/*/vehicle_state']\n"
      "  exclude: ['vdt/physical/*']\n  compression: lz4\n  compression_level: 3\n  chunk_size_bytes: 65536\n"
      "  chunk_duration_s: 0.5\n  split:\n    max_bytes: 1000000\n    max_duration_s: 60\n  queue_capacity: "
      "1000\n"
      "  reader_max_samples: 200000\n  sync: fdatasync\n");
  EXPECT_EQ(c.output_dir, "/data/flights");
  EXPECT_EQ(c.compression, vdt::mcap::Compression::kLz4);
  EXPECT_EQ(c.compression_level, 3);
  EXPECT_EQ(c.chunk_size_bytes, 65536u);
  EXPECT_EQ(c.chunk_duration, std::chrono::milliseconds(500));
  EXPECT_EQ(c.split_max_bytes, 1000000u);
  EXPECT_EQ(c.split_max_duration, std::chrono::seconds(60));
  EXPECT_EQ(c.queue_capacity, 1000u);
  EXPECT_EQ(c.reader_max_samples, 200000);
  EXPECT_EQ(c.sync, vdt::mcap::SyncPolicy::kFdatasync);
  EXPECT_TRUE(c.topics.selects("vdt/twin/vehicle_state"));
  EXPECT_FALSE(c.topics.selects("vdt/physical/vehicle_state"));
  EXPECT_FALSE(c.topics.selects("vdt/system/health"));

  auto expect_error = [](const std::string& yaml, const std::string& key, const std::string& reason_part) {
    try {
      parse(yaml);
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const vdt::config::ConfigError& e) {
      EXPECT_EQ(e.file(), "test.yaml");
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason_part), std::string::npos) << e.what();
    }
  };
  expect_error("recorder:\n  compresion: zstd\n", "recorder.compresion (line 2)", "unknown key");
  expect_error("recorder:\n  compression: brotli\n", "recorder.compression", "not one of");
  expect_error("recorder:\n  include: ['vdt/[twin']\n", "recorder.include[0]", "never closed");
  expect_error("recorder:\n  exclude: ['vdt/nothing/*']\n", "recorder.exclude[0]", "selects no topic");
  expect_error("recorder:\n  include: []\n", "recorder.include", "nothing would be recorded");
  expect_error("recorder:\n  file_name: 'a/{time}'\n", "recorder.file_name", "plain");
  expect_error("recorder:\n  file_name: 'run_{when}'\n", "recorder.file_name", "unknown placeholder");
  expect_error("recorder:\n  queue_capacity: 0\n", "recorder.queue_capacity", "");
  expect_error("recorder:\n  split:\n    max_bytes: 100\n", "recorder.split.max_bytes", "65536");
  expect_error("recorder:\n  reader_max_samples: 10\n", "recorder.reader_max_samples", "");
  // The key of the keep-last design is refused with what replaced it, not as merely unknown.
  expect_error("recorder:\n  reader_history_depth: 1024\n", "recorder.reader_history_depth", "reader_max_samples");
}

TEST(RecorderCdr, EveryCatalogTypeRoundTripsWithTheWireEncapsulation) {
  vdt::bus::for_each_topic([](const auto& topic) {
    using T = typename std::remove_cvref_t<decltype(topic)>::Type;
    T sample{};
    const auto bytes = rec::serialize_cdr(sample);
    ASSERT_GE(bytes.size(), 4u);
    EXPECT_EQ(bytes[0], 0x00) << topic.name;  // CDR_LE: plain CDR (XCDR1), little endian
    EXPECT_EQ(bytes[1], 0x01) << topic.name;
    // The same bytes as Fast DDS's own type support puts on the wire.
    typename vdt::bus::TypeSupport<T>::PubSubType support;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&sample)());
    ASSERT_TRUE(support.serialize(&sample, &payload));
    ASSERT_EQ(payload.length, bytes.size()) << topic.name;
    EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), payload.data)) << topic.name;
    T back = rec::deserialize_cdr<T>(bytes);
    EXPECT_EQ(msg::to_json(back), msg::to_json(sample)) << topic.name;
  });
  const auto s = state(42);
  auto bytes = rec::serialize_cdr(s);
  EXPECT_EQ(msg::to_json(rec::deserialize_cdr<msg::VehicleState>(bytes)), msg::to_json(s));
  bytes.resize(bytes.size() / 2);
  EXPECT_THROW(rec::deserialize_cdr<msg::VehicleState>(bytes), rec::CdrError);
  EXPECT_THROW(rec::deserialize_cdr<msg::VehicleState>(std::vector<uint8_t>{0, 1}), rec::CdrError);
  msg::OperatorCommand c;
  c.waypoints_ned_m().resize(3);
  c.waypoints_ned_m()[2].z(-30);
  EXPECT_EQ(rec::deserialize_cdr<msg::OperatorCommand>(rec::serialize_cdr(c)).waypoints_ned_m()[2].z(), -30);
}

TEST(RecorderFlatten, DottedNamesIndexedArraysEnumNamesAndTypedCells) {
  const auto cols = msg::flat::columns<msg::VehicleState>();
  const auto vals = msg::flat::values(state(3));
  ASSERT_EQ(cols.size(), vals.size());
  auto find = [&](const std::string& name) -> size_t {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i].name == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  };
  EXPECT_EQ(cols[0].name, "vehicle_id");
  EXPECT_EQ(std::get<std::string>(vals[find("vehicle_id")]), "kp2-7");
  EXPECT_EQ(cols[find("velocity_ned_mps.x")].type, msg::flat::ColumnType::Real);
  EXPECT_DOUBLE_EQ(std::get<double>(vals[find("velocity_ned_mps.x")]), 1.5);
  EXPECT_DOUBLE_EQ(std::get<double>(vals[find("actuators.rotor_throttle[3]")]), 0.25);
  EXPECT_EQ(std::get<std::string>(vals[find("flight_mode")]), "FLIGHT_MODE_OFFBOARD");
  EXPECT_EQ(cols[find("armed")].type, msg::flat::ColumnType::Integer);
  EXPECT_EQ(std::get<int64_t>(vals[find("armed")]), 1);
  EXPECT_EQ(std::get<int64_t>(vals[find("sequence_number")]), 3);
  // A sequence is one JSON text cell, so every row has the same columns.
  msg::OperatorCommand c;
  c.waypoints_ned_m().resize(2);
  const auto ccols = msg::flat::columns<msg::OperatorCommand>();
  const auto cvals = msg::flat::values(c);
  for (size_t i = 0; i < ccols.size(); ++i)
    if (ccols[i].name == "waypoints_ned_m") {
      EXPECT_EQ(ccols[i].type, msg::flat::ColumnType::Text);
      EXPECT_EQ(msg::Json::parse(std::get<std::string>(cvals[i])).size(), 2u);
    }
}

TEST(RecorderRecording, AFullQueueRefusesAndCountsAndTheRestIsWritten) {
  const auto dir = fresh_dir("overflow");
  rec::RecordingOptions o;
  o.directory = dir;
  o.base_name = "q";
  o.queue_capacity = 16;
  rec::Recording r(o);
  const auto ch = r.add_channel(rec::channel_spec(vdt::bus::topics::twin_state));
  r.add_metadata({"vdt.recorder.run", {{"k", "v"}}});
  // Not started: nothing drains the queue, so exactly capacity samples fit.
  uint64_t refused = 0;
  for (uint32_t i = 0; i < 40; ++i)
    if (!r.offer({ch, 1000 + i, 900 + i, rec::serialize_cdr(state(i))})) ++refused;
  EXPECT_EQ(refused, 24u);
  EXPECT_EQ(r.total_overflow(), 24u);
  r.start();
  r.close({{"vdt.recorder.summary", {{"overflow", std::to_string(r.total_overflow())}}}});
  const auto counts = r.counts();
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0].queued, 16u);
  EXPECT_EQ(counts[0].written, 16u);
  EXPECT_EQ(counts[0].overflow, 24u);

  vdt::mcap::Reader reader((dir / "q.mcap").string());
  reader.verify();
  const auto msgs = reader.read_messages();
  ASSERT_EQ(msgs.size(), 16u);
  for (uint32_t i = 0; i < 16; ++i) {
    EXPECT_EQ(msgs[i].log_time, 1000 + i);
    EXPECT_EQ(msgs[i].publish_time, 900 + i);
    EXPECT_EQ(rec::deserialize_cdr<msg::VehicleState>(msgs[i].data).sequence_number(), i);
  }
  std::map<std::string, std::string> meta;
  for (const auto& m : reader.metadata()) meta[m.name] = m.metadata.begin()->second;
  EXPECT_EQ(meta["vdt.recorder.run"], "v");
  EXPECT_EQ(meta["vdt.recorder.summary"], "24");
  const auto& schema = reader.schemas().begin()->second;
  EXPECT_EQ(schema.name, "vdt::msg::VehicleState");
  EXPECT_EQ(schema.encoding, "omgidl");
  const auto decodable = rec::decodable_channels(reader);
  ASSERT_EQ(decodable.size(), 1u);
  EXPECT_EQ(decodable.begin()->second.topic, "vdt/twin/vehicle_state");
  // A recording is never overwritten.
  EXPECT_THROW(rec::Recording{o}, std::runtime_error);
}

TEST(RecorderRecording, SplitsBySizeIntoCompleteFilesWithNothingLostOrDuplicated) {
  const auto dir = fresh_dir("split");
  rec::RecordingOptions o;
  o.directory = dir;
  o.base_name = "part";
  o.split_max_bytes = 64 * 1024;
  o.writer.chunk_size = 16 * 1024;
  o.writer.compression = vdt::mcap::Compression::kNone;  // size known in advance: 2000 x ~430 bytes
  rec::Recording r(o);
  const auto twin = r.add_channel(rec::channel_spec(vdt::bus::topics::twin_state));
  const auto phys = r.add_channel(rec::channel_spec(vdt::bus::topics::physical_state));
  r.start();
  constexpr uint32_t n = 2000;
  for (uint32_t i = 0; i < n; ++i) {
    auto s = state(i);
    s.velocity_ned_mps().y(std::sin(i * 0.01));
    while (!r.offer({i % 2 ? phys : twin, 1'000'000ull * (i + 1), 1'000'000ull * i, rec::serialize_cdr(s)}))
      std::this_thread::yield();  // a producer that waits for room: none may be lost here
  }
  r.close();
  const auto files = r.closed_files();
  ASSERT_GE(files.size(), 3u);
  std::set<uint32_t> seen;
  for (const auto& f : files) {
    vdt::mcap::Reader reader(f.string());
    reader.verify();
    EXPECT_EQ(reader.schemas().size(), 1u) << "one schema for the two VehicleState topics";
    EXPECT_EQ(reader.channels().size(), 2u);
    for (const auto& m : reader.read_messages())
      EXPECT_TRUE(seen.insert(rec::deserialize_cdr<msg::VehicleState>(m.data).sequence_number()).second);
  }
  EXPECT_EQ(seen.size(), n);
}

TEST(RecorderDecode, ASchemaThatDiffersFromThisBuildIsNotDecoded) {
  const auto dir = fresh_dir("mismatch");
  const auto path = (dir / "old.mcap").string();
  {
    vdt::mcap::Writer w(path, {});
    auto s =
        w.add_schema("vdt::msg::VehicleState", "omgidl",
                     std::string_view("module vdt { module msg { struct VehicleState { double x; }; }; };"));
    auto c = w.add_channel(s, "vdt/twin/vehicle_state", "cdr");
    w.write(c, 1, 1, std::vector<uint8_t>{0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    w.close();
  }
  vdt::mcap::Reader reader(path);
  std::vector<rec::ChannelProblem> problems;
  EXPECT_TRUE(rec::decodable_channels(reader, &problems).empty());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].reason.find("differs"), std::string::npos) << problems[0].reason;
}
