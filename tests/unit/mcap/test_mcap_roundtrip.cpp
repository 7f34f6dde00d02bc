// Write/read round trip through vdt::mcap: many channels, out-of-order log times, every compression,
// with and without a summary section; topic and time filters; chunk closing by size, log time and wall time.

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "mcap_test_util.hpp"
#include "vdt/mcap/crc32.hpp"
#include "vdt/mcap/error.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/recover.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::mcap {
namespace {

using test::TempDir;

struct Sent {
  std::uint16_t channel;
  std::string topic;
  std::uint64_t log_time;
  std::uint64_t publish_time;
  std::uint32_t sequence;
  Bytes data;
};

struct Recording {
  std::vector<Sent> sent;  // in write order
  std::vector<std::string> topics;
};

// 12 channels over 3 schemas, log times jittered by +-50 us around a 10 us cadence so they arrive out of
// order.
Recording write_recording(const std::string& path, WriterOptions options, std::size_t n_messages) {
  Recording rec;
  Writer w(path, std::move(options));
  const std::uint16_t s1 =
      w.add_schema("vdt::msg::A", "omgidl", "module vdt { module msg { struct A { double x; }; }; };");
  const std::uint16_t s2 =
      w.add_schema("vdt::msg::B", "omgidl", "module vdt { module msg { struct B { long y; }; }; };");
  const std::uint16_t s3 = w.add_schema("raw", "", std::string_view{});
  const std::uint16_t schemas[] = {s1, s2, s3};
  std::vector<std::uint16_t> channels;
  for (int i = 0; i < 12; ++i) {
    const std::string topic = "vdt/topic_" + std::to_string(i);
    channels.push_back(
        w.add_channel(schemas[i % 3], topic, "cdr", {{"qos", "reliable"}, {"index", std::to_string(i)}}));
    rec.topics.push_back(topic);
  }
  w.write_metadata(Metadata{"run", {{"vehicle", "KP-2"}, {"operator", "test"}}});
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> jitter(-50000, 50000);
  std::uniform_int_distribution<int> pick(0, 11);
  std::uniform_int_distribution<int> size(0, 600);
  for (std::size_t i = 0; i < n_messages; ++i) {
    const int c = pick(rng);
    const std::uint64_t t =
        1'700'000'000'000'000'000ull + i * 10'000ull + static_cast<std::uint64_t>(100000 + jitter(rng));
    Sent s{channels[static_cast<std::size_t>(c)],
           rec.topics[static_cast<std::size_t>(c)],
           t,
           t - 777,
           static_cast<std::uint32_t>(1000 + i),
           test::payload(rng, static_cast<std::size_t>(size(rng)))};
    w.write(s.channel, s.log_time, s.publish_time, s.data, s.sequence);
    rec.sent.push_back(std::move(s));
    if (i == n_messages / 2)
      w.write_attachment(Attachment{t, t - 5, "calib.yaml", "text/yaml", Bytes{'k', ':', ' ', '1'}});
  }
  w.close();
  return rec;
}

// What a reader must return: log_time order, ties in write order.
std::vector<Sent> expected_order(std::vector<Sent> sent) {
  std::stable_sort(sent.begin(), sent.end(),
                   [](const Sent& a, const Sent& b) { return a.log_time < b.log_time; });
  return sent;
}

void expect_same(const std::vector<Sent>& want, const std::vector<Message>& got) {
  ASSERT_EQ(want.size(), got.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(want[i].channel, got[i].channel_id) << "message " << i;
    ASSERT_EQ(want[i].log_time, got[i].log_time) << "message " << i;
    ASSERT_EQ(want[i].publish_time, got[i].publish_time) << "message " << i;
    ASSERT_EQ(want[i].sequence, got[i].sequence) << "message " << i;
    ASSERT_EQ(want[i].data, got[i].data) << "message " << i;
  }
}

class RoundTrip : public ::testing::TestWithParam<std::tuple<Compression, bool>> {};

TEST_P(RoundTrip, MessagesComeBackInLogTimeOrderWithAllMetadata) {
  const auto [compression, summary] = GetParam();
  TempDir dir;
  const std::string path = dir.file("rt.mcap");
  WriterOptions o;
  o.compression = compression;
  o.chunk_size = 16 * 1024;
  o.write_summary = summary;
  o.profile = "vdt";
  const Recording rec = write_recording(path, o, 4000);

  Reader r(path);
  EXPECT_EQ(r.has_summary(), summary);
  EXPECT_EQ(r.header().profile, "vdt");
  ASSERT_EQ(r.schemas().size(), 3u);
  EXPECT_EQ(r.schemas().at(1).name, "vdt::msg::A");
  EXPECT_EQ(r.schemas().at(1).encoding, "omgidl");
  ASSERT_EQ(r.channels().size(), 12u);
  EXPECT_EQ(r.channels().at(5).topic, "vdt/topic_4");
  EXPECT_EQ(r.channels().at(5).message_encoding, "cdr");
  EXPECT_EQ(r.channels().at(5).metadata.at("index"), "4");
  EXPECT_EQ(r.channels().at(5).schema_id, 2);

  const auto want = expected_order(rec.sent);
  expect_same(want, r.read_messages());

  const Statistics& st = r.statistics();
  EXPECT_EQ(st.message_count, rec.sent.size());
  EXPECT_EQ(st.message_start_time, want.front().log_time);
  EXPECT_EQ(st.message_end_time, want.back().log_time);
  EXPECT_EQ(st.channel_count, 12u);
  EXPECT_EQ(st.metadata_count, 1u);
  EXPECT_EQ(st.attachment_count, 1u);
  EXPECT_GT(st.chunk_count, 20u);
  std::uint64_t per_channel = 0;
  for (const auto& [id, n] : st.channel_message_counts) per_channel += n;
  EXPECT_EQ(per_channel, rec.sent.size());
  if (summary) {
    EXPECT_EQ(r.chunk_indexes().size(), st.chunk_count);
  }

  const auto md = r.metadata();
  ASSERT_EQ(md.size(), 1u);
  EXPECT_EQ(md[0].name, "run");
  EXPECT_EQ(md[0].metadata.at("vehicle"), "KP-2");
  const auto att = r.attachments();
  ASSERT_EQ(att.size(), 1u);
  EXPECT_EQ(att[0].name, "calib.yaml");
  EXPECT_EQ(att[0].data, (Bytes{'k', ':', ' ', '1'}));

  EXPECT_NO_THROW(r.verify());
}

TEST_P(RoundTrip, TopicAndTimeFiltersSelectExactlyTheMatchingMessages) {
  const auto [compression, summary] = GetParam();
  TempDir dir;
  const std::string path = dir.file("filter.mcap");
  WriterOptions o;
  o.compression = compression;
  o.chunk_size = 8 * 1024;
  o.write_summary = summary;
  const Recording rec = write_recording(path, o, 3000);
  const auto all = expected_order(rec.sent);

  MessageFilter f;
  f.topics = {"vdt/topic_3", "vdt/topic_7"};
  f.start_time = all[all.size() / 4].log_time;
  f.end_time = all[all.size() / 2].log_time;
  std::vector<Sent> want;
  for (const auto& s : all)
    if (f.topics.count(s.topic) && s.log_time >= f.start_time && s.log_time <= f.end_time) want.push_back(s);
  ASSERT_GT(want.size(), 50u);

  Reader r(path);
  expect_same(want, r.read_messages(f));

  std::size_t seen = 0;
  r.for_each_message(MessageFilter{{"vdt/topic_0"}, 0, ~0ull}, [&](const MessageView& m) {
    EXPECT_EQ(m.channel.topic, "vdt/topic_0");
    ASSERT_NE(m.schema, nullptr);
    EXPECT_EQ(m.schema->name, "vdt::msg::A");
    ++seen;
  });
  EXPECT_EQ(seen, static_cast<std::size_t>(std::count_if(
                      all.begin(), all.end(), [](const Sent& s) { return s.topic == "vdt/topic_0"; })));
  EXPECT_TRUE(r.read_messages(MessageFilter{{"no/such/topic"}, 0, ~0ull}).empty());
}

std::string case_name(const ::testing::TestParamInfo<std::tuple<Compression, bool>>& p) {
  const auto name = compression_name(std::get<0>(p.param));
  return std::string(name.empty() ? "none" : name) + (std::get<1>(p.param) ? "_summary" : "_nosummary");
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, RoundTrip,
                         ::testing::Combine(::testing::Values(Compression::kZstd, Compression::kLz4,
                                                              Compression::kNone),
                                            ::testing::Bool()),
                         case_name);

TEST(McapCrc32, MatchesTheZlibCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
  Crc32 c;
  c.update({reinterpret_cast<const std::uint8_t*>(s.data()), 4});
  c.update({reinterpret_cast<const std::uint8_t*>(s.data()) + 4, 5});
  EXPECT_EQ(c.value(), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
}

TEST(McapWriter, FileStartsAndEndsWithMagicAndSequencesDefaultToPerChannelCounters) {
  TempDir dir;
  const std::string path = dir.file("seq.mcap");
  {
    Writer w(path, WriterOptions{});
    const auto a = w.add_channel(0, "a", "cdr");
    const auto b = w.add_channel(0, "b", "cdr");
    const Bytes d{1, 2, 3};
    w.write(a, 10, 10, d);
    w.write(b, 11, 11, d);
    w.write(a, 12, 12, d);
    w.write(a, 13, 13, d, 99u);
  }  // the destructor closes the file
  const Bytes bytes = test::read_file(path);
  ASSERT_GT(bytes.size(), 16u);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), bytes.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), bytes.end() - 8));
  const auto m = Reader(path).read_messages();
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0].sequence, 1u);
  EXPECT_EQ(m[1].sequence, 1u);
  EXPECT_EQ(m[2].sequence, 2u);
  EXPECT_EQ(m[3].sequence, 99u);
}

TEST(McapWriter, RejectsUnknownChannelsAndSchemasNamingTheFile) {
  TempDir dir;
  const std::string path = dir.file("bad.mcap");
  Writer w(path, WriterOptions{});
  const Bytes d{1};
  try {
    w.write(3, 1, 1, d);
    FAIL() << "unknown channel accepted";
  } catch (const McapError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("channel id 3"), std::string::npos);
  }
  EXPECT_THROW(w.add_channel(7, "t", "cdr"), McapError);
  WriterOptions bad;
  bad.compression = Compression::kLz4;
  bad.compression_level = 40;
  EXPECT_THROW(Writer(dir.file("b2.mcap"), bad), McapError);
}

TEST(McapWriter, ChunksNeverSpanMoreThanMaxChunkDurationOfLogTime) {
  TempDir dir;
  const std::string path = dir.file("dur.mcap");
  WriterOptions o;
  o.chunk_size = 1ull << 30;  // only the duration limit closes chunks
  o.max_chunk_duration = std::chrono::milliseconds(1000);
  o.max_chunk_wall_duration = std::chrono::hours(1);
  auto now = std::chrono::steady_clock::time_point{};
  o.clock = [&now] { return now; };
  {
    Writer w(path, o);
    const auto c = w.add_channel(0, "t", "cdr");
    const Bytes d(100, 7);
    for (std::uint64_t i = 0; i < 550; ++i)
      w.write(c, i * 10'000'000ull, i * 10'000'000ull, d);  // 5.5 s at 100 Hz
    // A late message far in the past must not stretch the open chunk over 5 s either.
    w.write(c, 1'000, 1'000, d);
    w.close();
  }
  Reader r(path);
  ASSERT_EQ(r.chunk_indexes().size(), 7u);
  for (const auto& ci : r.chunk_indexes())
    EXPECT_LE(ci.message_end_time - ci.message_start_time, 1'000'000'000ull);
  const auto m = r.read_messages();
  ASSERT_EQ(m.size(), 551u);
  EXPECT_EQ(m.front().log_time, 0u);
  EXPECT_EQ(m[1].log_time, 1'000u);  // merged back into log-time order from the last chunk
}

TEST(McapWriter, OpenChunkReachesTheFileOnceItIsOlderThanTheWallClockLimit) {
  TempDir dir;
  const std::string path = dir.file("wall.mcap");
  WriterOptions o;
  o.chunk_size = 1ull << 30;
  o.max_chunk_duration = std::chrono::hours(1);
  o.max_chunk_wall_duration = std::chrono::seconds(1);
  auto now = std::chrono::steady_clock::time_point{} + std::chrono::hours(5);
  o.clock = [&now] { return now; };
  Writer w(path, o);
  const auto c = w.add_channel(0, "t", "cdr");
  const Bytes d(50, 1);
  for (int i = 0; i < 3; ++i) w.write(c, 5, 5, d);  // same log time: only wall time can close the chunk
  now += std::chrono::milliseconds(999);
  w.poll();
  EXPECT_EQ(w.stats().chunks, 0u);
  EXPECT_GT(w.stats().open_chunk_bytes, 0u);
  now += std::chrono::milliseconds(1);
  w.poll();  // a silent recorder's timer
  EXPECT_EQ(w.stats().chunks, 1u);
  EXPECT_EQ(w.stats().open_chunk_bytes, 0u);

  // While the writer is still open, the bytes on disk already hold those three messages.
  const std::string snapshot = dir.file("snapshot.mcap");
  std::filesystem::copy_file(path, snapshot);
  const RecoveryReport rep = recover(snapshot, dir.file("snapshot_recovered.mcap"));
  EXPECT_EQ(rep.messages_kept, 3u);
  EXPECT_EQ(rep.bytes_lost, 0u);

  // write() applies the same limit: with 100 ms steps the 11th message of a chunk is 1 s after its first.
  for (int i = 0; i < 30; ++i) {
    w.write(c, 6, 6, d);
    now += std::chrono::milliseconds(100);
  }
  EXPECT_EQ(w.stats().chunks, 3u);  // the one closed by poll() plus 30 / 11 = 2
  EXPECT_EQ(w.stats().open_chunk_bytes, 8u * (9u + 22u + 50u));
  w.close();
  EXPECT_EQ(Reader(path).read_messages().size(), 33u);
}

TEST(McapWriter, FdatasyncPolicyAndEmptyFileStillProduceValidFiles) {
  TempDir dir;
  WriterOptions o;
  o.sync = SyncPolicy::kFdatasync;
  const std::string path = dir.file("sync.mcap");
  {
    Writer w(path, o);
    const auto c = w.add_channel(0, "t", "cdr");
    const Bytes d(10, 3);
    w.write(c, 1, 1, d);
    w.flush();
    w.write(c, 2, 2, d);
    w.close();
    EXPECT_FALSE(w.is_open());
    w.close();  // second close is a no-op
  }
  EXPECT_EQ(Reader(path).read_messages().size(), 2u);
  const std::string empty = dir.file("empty.mcap");
  Writer(empty, WriterOptions{}).close();
  Reader r(empty);
  EXPECT_TRUE(r.read_messages().empty());
  EXPECT_EQ(r.statistics().message_count, 0u);
  EXPECT_NO_THROW(r.verify());
}

}  // namespace
}  // namespace vdt::mcap
