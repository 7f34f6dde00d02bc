// Interoperability: files written (and recovered) by vdt::mcap are read by an independent implementation,
// the reference TypeScript reader @mcap/core, and their CDR payloads decoded by
// @foxglove/omgidl-serialization from the IDL schema embedded in the file. The harness lives in
// tests/interop/mcap (node dump_mcap.js).

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mcap_test_util.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/recover.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::mcap {
namespace {

using test::TempDir;

constexpr const char* kIdl =
    "module vdt { module msg { @final struct Sample { @key string vehicle_id; double t; double x[3]; }; }; "
    "};";

struct Sample {
  std::string vehicle_id;
  double t;
  double x[3];
};

// XCDR1 little endian (plain CDR, encapsulation CDR_LE 0x0001) of a @final struct: no DHEADER, primitives
// aligned to their size counted from the byte after the 4-byte encapsulation header.
class CdrLe {
 public:
  CdrLe() : b_{0x00, 0x01, 0x00, 0x00} {}
  void align(std::size_t n) {
    while ((b_.size() - 4) % n != 0) b_.push_back(0);
  }
  void u32(std::uint32_t v) {
    align(4);
    for (int i = 0; i < 4; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) {
    align(8);
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    for (int i = 0; i < 8; ++i) b_.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
  }
  void string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));  // CDR strings count their terminating NUL
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  const Bytes& bytes() const { return b_; }

 private:
  Bytes b_;
};

Bytes encode(const Sample& s) {
  CdrLe c;
  c.string(s.vehicle_id);
  c.f64(s.t);
  for (double v : s.x) c.f64(v);
  return c.bytes();
}

struct Expected {
  std::string topic;
  std::uint64_t log_time;
  Sample sample;
};

bool have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Interop : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have("node") || !have("npm"))
      GTEST_SKIP() << "node and npm are not installed: interop with @mcap/core not checked";
    harness_ = std::filesystem::path(VDT_SOURCE_DIR) / "tests" / "interop" / "mcap";
    if (!std::filesystem::exists(harness_ / "node_modules" / "@mcap" / "core")) {
      const std::string cmd = "cd '" + harness_.string() + "' && npm install --no-audit --no-fund >'" +
                              dir_.file("npm.log") + "' 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << "npm install failed in " << harness_ << ":\n"
                                             << slurp(dir_.file("npm.log"));
    }
  }

  // Runs the node harness; returns its JSON lines (messages then one summary).
  std::vector<nlohmann::json> dump(const std::string& mcap) {
    const std::string out = dir_.file("dump.jsonl");
    const std::string err = dir_.file("dump.err");
    const std::string cmd =
        "node '" + (harness_ / "dump_mcap.js").string() + "' '" + mcap + "' >'" + out + "' 2>'" + err + "'";
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << "dump_mcap.js rejected " << mcap << ":\n" << slurp(err);
    std::vector<nlohmann::json> lines;
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
    return lines;
  }

  // Writes `n` samples on two topics, log times out of order; returns them in the order a reader must give.
  std::vector<Expected> write_samples(const std::string& path, Compression compression, int n) {
    WriterOptions o;
    o.compression = compression;
    o.chunk_size = 4096;
    o.profile = "vdt";
    Writer w(path, o);
    const auto schema = w.add_schema("vdt::msg::Sample", "omgidl", kIdl);
    const auto a = w.add_channel(schema, "vdt/sample/a", "cdr", {{"vehicle", "KP-2"}});
    const auto b = w.add_channel(schema, "vdt/sample/b", "cdr");
    w.write_metadata(Metadata{"run", {{"id", "interop"}}});
    std::vector<Expected> want;
    for (int i = 0; i < n; ++i) {
      Sample s;
      s.vehicle_id = "KP2-" + std::string(static_cast<std::size_t>(i % 9), static_cast<char>('a' + i % 26));
      s.t = i * 0.02 + 1.0 / 3.0;
      s.x[0] = i * 1.5;
      s.x[1] = -i / 7.0;
      s.x[2] = 1e-300 * i;
      // Every 5th message is logged 3 steps early: out of order in the file.
      const std::uint64_t log =
          1'000'000'000ull + static_cast<std::uint64_t>(i) * 1'000'000ull - (i % 5 == 0 ? 3'000'000ull : 0);
      const bool on_a = (i % 3) != 0;
      w.write(on_a ? a : b, log, log, encode(s));
      want.push_back(Expected{on_a ? "vdt/sample/a" : "vdt/sample/b", log, s});
    }
    w.close();
    std::stable_sort(want.begin(), want.end(),
                     [](const Expected& x, const Expected& y) { return x.log_time < y.log_time; });
    return want;
  }

  void expect_matches(const std::vector<Expected>& want, const std::vector<nlohmann::json>& lines) {
    ASSERT_EQ(lines.size(), want.size() + 1);
    for (std::size_t i = 0; i < want.size(); ++i) {
      const auto& j = lines[i];
      ASSERT_EQ(j.at("kind"), "message");
      EXPECT_EQ(j.at("topic"), want[i].topic) << i;
      EXPECT_EQ(std::stoull(j.at("log_time").get<std::string>()), want[i].log_time) << i;
      EXPECT_EQ(j.at("schema"), "vdt::msg::Sample");
      const auto& f = j.at("fields");
      EXPECT_EQ(f.at("vehicle_id"), want[i].sample.vehicle_id) << i;
      EXPECT_EQ(f.at("t").get<double>(), want[i].sample.t) << i;
      ASSERT_EQ(f.at("x").size(), 3u);
      for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(f.at("x")[k].get<double>(), want[i].sample.x[k]) << i;
    }
  }

  TempDir dir_;
  std::filesystem::path harness_;
};

class InteropCompression : public Interop, public ::testing::WithParamInterface<Compression> {};

TEST_P(InteropCompression, ReferenceReaderDecodesEveryMessageWithTheEmbeddedIdl) {
  const std::string path = dir_.file("interop.mcap");
  const auto want = write_samples(path, GetParam(), 300);
  const auto lines = dump(path);
  expect_matches(want, lines);
  ASSERT_FALSE(lines.empty());
  const auto& s = lines.back();
  ASSERT_EQ(s.at("kind"), "summary");
  EXPECT_EQ(s.at("profile"), "vdt");
  EXPECT_EQ(s.at("messages"), want.size());
  EXPECT_EQ(std::stoull(s.at("statistics_message_count").get<std::string>()), want.size());
  EXPECT_GT(s.at("chunks").get<int>(), 5);
  EXPECT_EQ(s.at("compressions"), nlohmann::json::array({std::string(compression_name(GetParam()))}));
  EXPECT_EQ(s.at("metadata_records"), 1);
  EXPECT_EQ(s.at("data_crc_checked"), true);
  EXPECT_EQ(s.at("channels")[0].at("metadata").at("vehicle"), "KP-2");
}

INSTANTIATE_TEST_SUITE_P(All, InteropCompression,
                         ::testing::Values(Compression::kZstd, Compression::kLz4, Compression::kNone),
                         [](const ::testing::TestParamInfo<Compression>& p) {
                           const auto n = compression_name(p.param);
                           return std::string(n.empty() ? "none" : n);
                         });

TEST_F(Interop, RecoveredFileIsValidForTheReferenceReader) {
  const std::string path = dir_.file("whole.mcap");
  const auto want = write_samples(path, Compression::kZstd, 300);
  const Bytes bytes = test::read_file(path);
  Reader whole(path);
  const auto& chunks = whole.chunk_indexes();
  ASSERT_GT(chunks.size(), 4u);
  // Cut in the middle of the fourth chunk, as a kill -9 would leave it.
  const std::uint64_t cut = chunks[3].chunk_start_offset + chunks[3].chunk_length / 2;
  const std::string cut_path = dir_.file("cut.mcap");
  test::write_file(cut_path, bytes, static_cast<std::size_t>(cut));
  const std::string fixed = dir_.file("fixed.mcap");
  const RecoveryReport rep = recover(cut_path, fixed);
  EXPECT_EQ(rep.chunks_kept, 3u);

  const auto lines = dump(fixed);
  ASSERT_EQ(lines.size(), rep.messages_kept + 1);
  const auto mine = Reader(fixed).read_messages();
  ASSERT_EQ(mine.size(), rep.messages_kept);
  for (std::size_t i = 0; i < mine.size(); ++i)
    EXPECT_EQ(std::stoull(lines[i].at("log_time").get<std::string>()), mine[i].log_time);
}

}  // namespace
}  // namespace vdt::mcap
