// Crash safety and recovery: a file cut at any offset keeps every complete chunk; a process killed with
// SIGKILL loses only its open chunk; a chunk damaged in the middle of a file is dropped alone.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mcap_test_util.hpp"
#include "vdt/mcap/error.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/recover.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::mcap {
namespace {

using test::TempDir;

struct Written {
  std::uint64_t log_time;
  std::size_t chunk;  // index of the chunk the writer put it in
  Bytes data;
};

struct Fixture {
  std::vector<Written> messages;
  std::vector<ChunkIndex> chunks;  // file order
  std::uint64_t metadata_end = 0;  // offset just past the Metadata record
  Bytes bytes;
};

Fixture make_file(const std::string& path, Compression compression) {
  Fixture f;
  WriterOptions o;
  o.compression = compression;
  o.chunk_size = 2048;
  o.max_chunk_wall_duration = std::chrono::hours(1);  // chunk boundaries from size alone: repeatable
  {
    Writer w(path, o);
    const auto schema =
        w.add_schema("vdt::msg::X", "omgidl", "module vdt { module msg { struct X { double v; }; }; };");
    const auto a = w.add_channel(schema, "a", "cdr");
    const auto b = w.add_channel(schema, "b", "cdr");
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> size(1, 180);
    for (std::uint64_t i = 0; i < 600; ++i) {
      if (i == 100) {
        w.write_metadata(Metadata{"run", {{"k", "v"}}});
        f.metadata_end = w.stats().bytes_written;
      }
      const std::uint64_t t = 5'000'000 + i * 1000 - (i % 7 == 0 ? 2500 : 0);
      Written m{t, static_cast<std::size_t>(w.stats().chunks),
                test::payload(rng, static_cast<std::size_t>(size(rng)))};
      w.write(i % 2 ? a : b, t, t, m.data);
      f.messages.push_back(std::move(m));
    }
    w.close();
  }
  Reader r(path);
  f.chunks = r.chunk_indexes();
  std::sort(f.chunks.begin(), f.chunks.end(), [](const ChunkIndex& x, const ChunkIndex& y) {
    return x.chunk_start_offset < y.chunk_start_offset;
  });
  f.bytes = test::read_file(path);
  return f;
}

// The log times (sorted) of messages in chunks that lie wholly inside the first `cut` bytes.
std::vector<std::uint64_t> expected_after_cut(const Fixture& f, std::uint64_t cut,
                                              std::size_t* complete_chunks) {
  std::set<std::size_t> complete;
  for (std::size_t k = 0; k < f.chunks.size(); ++k)
    if (f.chunks[k].chunk_start_offset + f.chunks[k].chunk_length <= cut) complete.insert(k);
  *complete_chunks = complete.size();
  std::vector<std::uint64_t> t;
  for (const auto& m : f.messages)
    if (complete.count(m.chunk)) t.push_back(m.log_time);
  std::stable_sort(t.begin(), t.end());
  return t;
}

class Truncation : public ::testing::TestWithParam<Compression> {};

TEST_P(Truncation, CutAtAnyOffsetKeepsExactlyTheCompleteChunks) {
  TempDir dir;
  const std::string whole = dir.file("whole.mcap");
  const Fixture f = make_file(whole, GetParam());
  ASSERT_GT(f.chunks.size(), 20u);

  // Every chunk boundary and its neighbours (cuts inside prefixes, headers and payloads), plus a sweep.
  std::set<std::uint64_t> cuts;
  for (const auto& c : f.chunks) {
    for (std::uint64_t d : {0ull, 1ull, 8ull, 9ull, 17ull, 30ull, 45ull})
      cuts.insert(c.chunk_start_offset + d);
    cuts.insert(c.chunk_start_offset + c.chunk_length - 1);
    cuts.insert(c.chunk_start_offset + c.chunk_length);
    cuts.insert(c.chunk_start_offset + c.chunk_length + c.message_index_length - 1);
  }
  for (std::uint64_t c = 8; c < f.bytes.size(); c += f.bytes.size() / 300) cuts.insert(c);
  for (std::uint64_t c = 0; c < 64; ++c) cuts.insert(c);
  cuts.insert(f.bytes.size() - 1);
  cuts.insert(f.bytes.size());

  const std::string cut_path = dir.file("cut.mcap");
  const std::string out_path = dir.file("out.mcap");
  std::size_t checked = 0;
  for (const std::uint64_t cut : cuts) {
    if (cut > f.bytes.size()) continue;
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(f.bytes.size()));
    test::write_file(cut_path, f.bytes, static_cast<std::size_t>(cut));
    if (cut < kMagic.size()) {
      EXPECT_THROW(recover(cut_path, out_path), McapError);
      continue;
    }
    if (cut < f.bytes.size()) {
      try {
        Reader raw(cut_path);
        ADD_FAILURE() << "a cut file opened as complete";
      } catch (const McapError& e) {
        EXPECT_EQ(e.kind(), ErrorKind::kTruncated);
        EXPECT_EQ(e.file(), cut_path);
      }
    }
    const RecoveryReport rep = recover(cut_path, out_path);
    std::size_t complete = 0;
    const auto want = expected_after_cut(f, cut, &complete);
    EXPECT_EQ(rep.chunks_kept, complete);
    EXPECT_LE(rep.chunks_dropped, 1u);
    EXPECT_EQ(rep.messages_kept, want.size());
    EXPECT_EQ(rep.input_bytes, cut);
    EXPECT_EQ(rep.bytes_kept + rep.bytes_lost, cut);
    EXPECT_EQ(rep.metadata_kept, cut >= f.metadata_end ? 1u : 0u);
    if (rep.chunks_dropped == 1) {
      // The lost chunk is the one the cut went through; its header times are reported when they survived.
      const auto it = std::find_if(f.chunks.begin(), f.chunks.end(), [&](const ChunkIndex& c) {
        return c.chunk_start_offset < cut && cut < c.chunk_start_offset + c.chunk_length;
      });
      ASSERT_NE(it, f.chunks.end());
      if (cut >= it->chunk_start_offset + 9 + 16) {
        ASSERT_TRUE(rep.lost_time.has_value());
        EXPECT_EQ(rep.lost_time->start, it->message_start_time);
        EXPECT_EQ(rep.lost_time->end, it->message_end_time);
      }
    }

    Reader out(out_path);
    EXPECT_NO_THROW(out.verify());
    const auto got = out.read_messages();
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].log_time, want[i]);
    if (!want.empty()) {
      ASSERT_TRUE(rep.kept_time.has_value());
      EXPECT_EQ(rep.kept_time->start, want.front());
      EXPECT_EQ(rep.kept_time->end, want.back());
    }
    EXPECT_EQ(out.channels().size(), cut > f.chunks.front().chunk_start_offset ? 2u : rep.channels);
    ++checked;
  }
  EXPECT_GT(checked, 400u);
}

INSTANTIATE_TEST_SUITE_P(All, Truncation,
                         ::testing::Values(Compression::kZstd, Compression::kLz4, Compression::kNone),
                         [](const ::testing::TestParamInfo<Compression>& p) {
                           const auto n = compression_name(p.param);
                           return std::string(n.empty() ? "none" : n);
                         });

TEST(Recovery, ACompleteFileRecoversUnchanged) {
  TempDir dir;
  const Fixture f = make_file(dir.file("whole.mcap"), Compression::kZstd);
  const RecoveryReport rep = recover(dir.file("whole.mcap"), dir.file("again.mcap"));
  EXPECT_TRUE(rep.input_was_complete);
  EXPECT_EQ(rep.messages_kept, f.messages.size());
  EXPECT_EQ(rep.chunks_dropped, 0u);
  EXPECT_EQ(rep.messages_lost, 0u);
  EXPECT_EQ(rep.bytes_lost, 0u);
  EXPECT_FALSE(rep.lost_time.has_value());
  EXPECT_EQ(Reader(dir.file("again.mcap")).read_messages().size(), f.messages.size());
  EXPECT_THROW(recover(dir.file("whole.mcap"), dir.file("whole.mcap")), McapError);
}

TEST(Recovery, ADamagedChunkInTheMiddleIsDroppedAloneAndCounted) {
  TempDir dir;
  const std::string path = dir.file("whole.mcap");
  Fixture f = make_file(path, Compression::kNone);
  const std::size_t victim = f.chunks.size() / 2;
  const ChunkIndex& c = f.chunks[victim];
  // Flip a byte in the middle of the records payload: the length fields stay valid, the CRC does not.
  Bytes damaged = f.bytes;
  damaged[static_cast<std::size_t>(c.chunk_start_offset + c.chunk_length - c.compressed_size / 2)] ^= 0x5A;
  const std::string bad = dir.file("bad.mcap");
  test::write_file(bad, damaged);

  const RecoveryReport rep = recover(bad, dir.file("fixed.mcap"));
  std::size_t in_victim = 0;
  for (const auto& m : f.messages) in_victim += m.chunk == victim ? 1 : 0;
  EXPECT_EQ(rep.chunks_dropped, 1u);
  EXPECT_EQ(rep.chunks_kept, f.chunks.size() - 1);
  EXPECT_EQ(rep.messages_kept, f.messages.size() - in_victim);
  EXPECT_EQ(rep.messages_lost, in_victim);  // uncompressed: every record still parses, so the count is exact
  EXPECT_EQ(rep.bytes_lost, c.chunk_length);
  ASSERT_TRUE(rep.lost_time.has_value());
  EXPECT_EQ(rep.lost_time->start, c.message_start_time);
  EXPECT_EQ(rep.lost_time->end, c.message_end_time);
  EXPECT_EQ(Reader(dir.file("fixed.mcap")).read_messages().size(), f.messages.size() - in_victim);
}

TEST(Recovery, RejectsFilesThatAreNotMcap) {
  TempDir dir;
  const std::string p = dir.file("not.mcap");
  test::write_file(p, Bytes{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '!'});
  try {
    recover(p, dir.file("out.mcap"));
    FAIL() << "accepted a non-MCAP file";
  } catch (const McapError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadMagic);
    EXPECT_EQ(e.offset(), 0u);
  }
  EXPECT_THROW(recover(dir.file("missing.mcap"), dir.file("out.mcap")), McapError);
}

TEST(Recovery, GarbageAfterTheLastGoodRecordNeverCrashesAndKeepsWhatCameBefore) {
  TempDir dir;
  const Fixture f = make_file(dir.file("whole.mcap"), Compression::kZstd);
  const std::size_t keep = 5;
  const std::uint64_t cut = f.chunks[keep].chunk_start_offset;  // five chunks and their indexes, then noise
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Bytes b(f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    const Bytes noise = test::payload(rng, 1 + static_cast<std::size_t>(trial) * 37);
    b.insert(b.end(), noise.begin(), noise.end());
    test::write_file(dir.file("noisy.mcap"), b);
    const RecoveryReport rep = recover(dir.file("noisy.mcap"), dir.file("out.mcap"));
    EXPECT_EQ(rep.chunks_kept, keep) << "trial " << trial;
    EXPECT_NO_THROW(Reader(dir.file("out.mcap")).verify());
  }
}

TEST(Recovery, RandomByteDamageIsEitherATypedErrorOrReadableNeverACrash) {
  TempDir dir;
  const Fixture f = make_file(dir.file("whole.mcap"), Compression::kZstd);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> where(0, f.bytes.size() - 1);
  std::uniform_int_distribution<int> value(0, 255);
  const std::string bad = dir.file("bad.mcap");
  const std::string out = dir.file("out.mcap");
  int rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Bytes b = f.bytes;
    for (int k = 0; k <= trial % 3; ++k) b[where(rng)] = static_cast<std::uint8_t>(value(rng));
    test::write_file(bad, b);
    try {
      Reader r(bad);
      r.read_messages();
      r.metadata();
      r.verify();
    } catch (const McapError&) {
      ++rejected;  // anything but McapError escapes and fails the test
    }
    try {
      const RecoveryReport rep = recover(bad, out);
      EXPECT_LE(rep.messages_kept, f.messages.size());
      EXPECT_NO_THROW(Reader(out).verify()) << "trial " << trial;
    } catch (const McapError& e) {
      EXPECT_LT(e.offset(), 8u) << "recover() may only refuse a damaged magic: " << e.what();
    }
  }
  EXPECT_GT(rejected, 100);  // the damage is noticed, not read through
}

// Found by the mcap_recover fuzzer's slowness: a damaged chunk is decoded as far as it goes to count the
// messages lost, into a buffer that used to be sized by the chunk's claim (or 255 times an LZ4 payload) and
// cleared before a byte was decoded. The reader's 1055-byte finding (a streamed zstd frame claiming 1.2 GB)
// so took `vdt recover` 4.2 s and 1.7 GB of memory; the buffer now grows with what decodes.
TEST(Recovery, ADamagedChunkClaimingGigabytesCostsWhatItsBytesDecodeTo) {
  TempDir dir;
  const std::string in =
      std::string(VDT_SOURCE_DIR) + "/tests/unit/mcap/data/zstd-chunk-of-unstated-size-claiming-1.2GB.mcap";
  rusage before{};
  ::getrusage(RUSAGE_SELF, &before);
  const RecoveryReport rep = recover(in, dir.file("out.mcap"));
  rusage after{};
  ::getrusage(RUSAGE_SELF, &after);
  EXPECT_EQ(rep.chunks_dropped, 1u);
  EXPECT_EQ(rep.chunks_kept, 0u);
  EXPECT_NO_THROW(Reader(dir.file("out.mcap")).verify());
  // ru_maxrss is the process's peak in KiB: it may not rise by anything near the claimed 1.2 GB.
  EXPECT_LT(after.ru_maxrss, before.ru_maxrss + 256 * 1024) << "peak RSS " << before.ru_maxrss << " -> "
                                                            << after.ru_maxrss << " KiB";
}

TEST(CrashSafety, SigkillLosesOnlyTheOpenChunk) {
  TempDir dir;
  const std::string path = dir.file("killed.mcap");
  constexpr int kFlushed = 250;
  constexpr int kOpen = 40;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child records, has one chunk go to the OS, keeps writing into the open chunk and is killed.
    WriterOptions o;
    o.chunk_size = 1ull << 30;
    o.max_chunk_wall_duration = std::chrono::hours(1);
    o.max_chunk_duration = std::chrono::hours(1);
    Writer w(path, o);
    const auto c = w.add_channel(0, "t", "cdr");
    const Bytes d(400, 0xAB);
    for (int i = 0; i < kFlushed; ++i)
      w.write(c, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(i), d);
    w.flush();
    w.write_metadata(Metadata{"run", {{"after", "flush"}}});
    for (int i = 0; i < kOpen; ++i) w.write(c, static_cast<std::uint64_t>(kFlushed + i), 0, d);
    ::kill(::getpid(), SIGKILL);
    ::_exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);

  EXPECT_THROW(Reader{path}, McapError);
  const RecoveryReport rep = recover(path, dir.file("recovered.mcap"));
  EXPECT_FALSE(rep.input_was_complete);
  EXPECT_EQ(rep.messages_kept, static_cast<std::uint64_t>(kFlushed));
  EXPECT_EQ(rep.chunks_kept, 1u);
  EXPECT_EQ(rep.metadata_kept, 1u);
  EXPECT_EQ(rep.bytes_lost, 0u);  // the open chunk never reached the file
  Reader r(dir.file("recovered.mcap"));
  const auto m = r.read_messages();
  ASSERT_EQ(m.size(), static_cast<std::size_t>(kFlushed));
  EXPECT_EQ(m.back().log_time, static_cast<std::uint64_t>(kFlushed - 1));
  EXPECT_EQ(r.metadata().at(0).metadata.at("after"), "flush");
}

}  // namespace
}  // namespace vdt::mcap
