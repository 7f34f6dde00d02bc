// Split recordings: RollingWriter starts <base>_0001.mcap, _0002, ... by size or by log-time span; every
// file is complete on its own (schemas, channels with the same ids, run metadata) and nothing is lost.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mcap_test_util.hpp"
#include "vdt/mcap/error.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/rolling_writer.hpp"

namespace vdt::mcap {
namespace {

using test::TempDir;

TEST(RollingWriter, SplitsBySizeAndEveryPartIsACompleteFile) {
  TempDir dir;
  RollingOptions o;
  o.directory = dir.path() / "run42";
  o.base_name = "flight";
  o.max_file_bytes = 64 * 1024;
  o.writer.chunk_size = 8 * 1024;
  o.writer.compression = Compression::kNone;  // sizes then follow the payload bytes directly
  std::vector<ClosedFile> closed;
  constexpr int kMessages = 3000;
  {
    RollingWriter w(o, [&](const ClosedFile& f) { closed.push_back(f); });
    const auto s = w.add_schema("vdt::msg::X", "omgidl", "struct X { double v; };");
    const auto a = w.add_channel(s, "vdt/a", "cdr");
    const auto b = w.add_channel(s, "vdt/b", "cdr", {{"k", "v"}});
    w.write_metadata(Metadata{"run", {{"id", "42"}}});
    const Bytes d(200, 0x11);
    for (int i = 0; i < kMessages; ++i)
      w.write(i % 2 ? a : b, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(i), d);
    char current[32];
    std::snprintf(current, sizeof current, "flight_%04u.mcap", w.file_count());
    EXPECT_EQ(w.current_path(), o.directory / current);
    w.close();
    EXPECT_EQ(closed.size(), w.file_count());
  }
  ASSERT_GE(closed.size(), 8u);  // ~600 KiB of messages in 64 KiB files

  std::vector<std::uint64_t> times;
  std::vector<std::uint32_t> seq_a;
  for (std::size_t k = 0; k < closed.size(); ++k) {
    char name[48];
    std::snprintf(name, sizeof name, "flight_%04zu.mcap", k + 1);
    EXPECT_EQ(closed[k].path, o.directory / name);
    EXPECT_EQ(closed[k].index, k + 1);
    const auto bytes = std::filesystem::file_size(closed[k].path);
    EXPECT_EQ(closed[k].stats.bytes_written, bytes);
    // A file is cut once it reaches the limit, so it exceeds it by at most one chunk and the summary.
    EXPECT_LT(bytes, o.max_file_bytes + o.writer.chunk_size + 4096);

    Reader r(closed[k].path.string());
    EXPECT_NO_THROW(r.verify());
    ASSERT_EQ(r.channels().size(), 2u);
    EXPECT_EQ(r.channels().at(1).topic, "vdt/a");
    EXPECT_EQ(r.channels().at(2).metadata.at("k"), "v");
    EXPECT_EQ(r.schemas().at(1).name, "vdt::msg::X");
    const auto md = r.metadata();
    ASSERT_EQ(md.size(), 1u);
    EXPECT_EQ(md[0].metadata.at("id"), "42");
    for (const auto& m : r.read_messages()) {
      times.push_back(m.log_time);
      if (m.channel_id == 1) seq_a.push_back(m.sequence);
    }
  }
  ASSERT_EQ(times.size(), static_cast<std::size_t>(kMessages));
  for (std::size_t i = 0; i < times.size(); ++i) ASSERT_EQ(times[i], i);
  for (std::size_t i = 0; i < seq_a.size(); ++i)
    ASSERT_EQ(seq_a[i], i + 1) << "sequence restarts across files";
}

TEST(RollingWriter, SplitsByLogTimeSpan) {
  TempDir dir;
  RollingOptions o;
  o.directory = dir.path();
  o.base_name = "dur";
  o.max_file_duration = std::chrono::seconds(1);
  std::vector<ClosedFile> closed;
  {
    RollingWriter w(o, [&](const ClosedFile& f) { closed.push_back(f); });
    const auto c = w.add_channel(0, "t", "cdr");
    const Bytes d(30, 1);
    for (std::uint64_t i = 0; i < 550; ++i) w.write(c, i * 10'000'000ull, 0, d);  // 5.5 s at 100 Hz
  }  // the destructor finishes the last file
  ASSERT_EQ(closed.size(), 6u);
  std::uint64_t total = 0;
  for (const auto& f : closed) {
    Reader r(f.path.string());
    const Statistics& st = r.statistics();
    EXPECT_LT(st.message_end_time - st.message_start_time, 1'000'000'000ull);
    EXPECT_EQ(st.message_count, f.stats.messages);
    total += st.message_count;
  }
  EXPECT_EQ(total, 550u);
  EXPECT_EQ(Reader(closed[1].path.string()).statistics().message_start_time, 1'000'000'000ull);
}

TEST(RollingWriter, UseAfterCloseAndUnknownChannelsAreRejected) {
  TempDir dir;
  RollingOptions o;
  o.directory = dir.path();
  RollingWriter w(o);
  const Bytes d(1, 0);
  EXPECT_THROW(w.write(1, 0, 0, d), McapError);
  w.close();
  EXPECT_THROW(w.add_channel(0, "t", "cdr"), McapError);
  RollingOptions unnamed = o;
  unnamed.base_name.clear();
  EXPECT_THROW(RollingWriter{unnamed}, McapError);
}

}  // namespace
}  // namespace vdt::mcap
