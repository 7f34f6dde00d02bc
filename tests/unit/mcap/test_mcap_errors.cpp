// Damaged files are rejected with a typed McapError that names the file, the offset and the reason:
// bad magic, truncation, chunk / summary / data-section / attachment CRC mismatch, unknown compression.

#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "mcap_test_util.hpp"
#include "vdt/mcap/error.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::mcap {
namespace {

using test::TempDir;

void write_sample(const std::string& path, Compression compression, bool summary = true) {
  WriterOptions o;
  o.compression = compression;
  o.chunk_size = 1024;
  o.write_summary = summary;
  o.library = "errors-test-library";
  Writer w(path, o);
  const auto c = w.add_channel(0, "topic/with/a/long/name", "cdr");
  for (std::uint64_t i = 0; i < 200; ++i) {
    const Bytes d(64, static_cast<std::uint8_t>(i));
    w.write(c, i, i, d);
  }
  w.write_attachment(Attachment{1, 2, "blob.bin", "application/octet-stream", Bytes(100, 0x42)});
  w.close();
}

std::size_t find(const Bytes& b, const std::string& needle, std::size_t from = 0) {
  for (std::size_t i = from; i + needle.size() <= b.size(); ++i)
    if (std::memcmp(b.data() + i, needle.data(), needle.size()) == 0) return i;
  ADD_FAILURE() << "'" << needle << "' not in file";
  return 0;
}

// Runs fn, expecting an McapError of `kind` at `offset` (any offset if offset == ~0) naming `file`.
template <typename Fn>
void expect_error(Fn fn, ErrorKind kind, const std::string& file, std::uint64_t offset = ~0ull) {
  try {
    fn();
    ADD_FAILURE() << "no error, expected " << to_string(kind);
  } catch (const McapError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_EQ(e.file().substr(0, file.size()), file) << e.what();
    if (offset != ~0ull) {
      EXPECT_EQ(e.offset(), offset) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(std::string(to_string(kind))), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos);
  }
}

TEST(McapErrors, ChunkCrcMismatchNamesTheChunkOffset) {
  TempDir dir;
  const std::string path = dir.file("crc.mcap");
  write_sample(path, Compression::kNone);
  ChunkIndex victim;
  {
    Reader r(path);
    ASSERT_GT(r.chunk_indexes().size(), 3u);
    victim = r.chunk_indexes()[2];
  }
  Bytes b = test::read_file(path);
  b[static_cast<std::size_t>(victim.chunk_start_offset + victim.chunk_length - 10)] ^= 0x01;
  test::write_file(path, b);
  Reader r(path);  // the summary is intact: opening works, reading the chunk does not
  expect_error([&] { r.read_messages(); }, ErrorKind::kCrcMismatch, path, victim.chunk_start_offset);
  expect_error([&] { r.verify(); }, ErrorKind::kCrcMismatch, path, victim.chunk_start_offset);

  // With CRC checks off the damaged byte goes through unnoticed, which is why they are on by default.
  Reader lax(path, ReadOptions{false, 1ull << 31});
  EXPECT_EQ(lax.read_messages().size(), 200u);
}

TEST(McapErrors, SummaryCrcMismatchIsCaughtWhenOpening) {
  TempDir dir;
  const std::string path = dir.file("summary.mcap");
  write_sample(path, Compression::kZstd);
  Bytes b = test::read_file(path);
  // The topic appears twice: the data-section Channel record and its copy in the summary.
  const std::size_t first = find(b, "topic/with/a/long/name");
  const std::size_t second = find(b, "topic/with/a/long/name", first + 1);
  b[second] = 'T';
  test::write_file(path, b);
  expect_error([&] { Reader r(path); }, ErrorKind::kCrcMismatch, path);
}

TEST(McapErrors, DataSectionCrcCoversBytesOutsideChunks) {
  TempDir dir;
  const std::string path = dir.file("data.mcap");
  write_sample(path, Compression::kLz4);
  Bytes b = test::read_file(path);
  b[find(b, "errors-test-library")] =
      'E';  // the Header record: inside no chunk, only the DataEnd CRC sees it
  test::write_file(path, b);
  Reader r(path);
  EXPECT_EQ(r.header().library, "Errors-test-library");
  EXPECT_EQ(r.read_messages().size(), 200u);
  expect_error([&] { r.verify(); }, ErrorKind::kCrcMismatch, path, 0);
}

TEST(McapErrors, AttachmentCrcMismatch) {
  TempDir dir;
  const std::string path = dir.file("att.mcap");
  write_sample(path, Compression::kZstd);
  Bytes b = test::read_file(path);
  b[find(b, "application/octet-stream") + 40] ^= 0xFF;  // inside the attachment data
  test::write_file(path, b);
  Reader r(path);
  expect_error([&] { r.attachments(); }, ErrorKind::kCrcMismatch, path);
}

TEST(McapErrors, BadMagicAtEitherEnd) {
  TempDir dir;
  const std::string path = dir.file("magic.mcap");
  write_sample(path, Compression::kZstd);
  Bytes b = test::read_file(path);
  Bytes front = b;
  front[1] = 'X';
  test::write_file(path, front);
  expect_error([&] { Reader r(path); }, ErrorKind::kBadMagic, path, 0);
  Bytes back = b;
  back[back.size() - 2] = 0;
  test::write_file(path, back);
  expect_error([&] { Reader r(path); }, ErrorKind::kTruncated, path, b.size() - 8);
  test::write_file(path, Bytes{});
  expect_error([&] { Reader r(path); }, ErrorKind::kTruncated, path, 0);
  expect_error([&] { Reader r(dir.file("absent.mcap")); }, ErrorKind::kIo, dir.file("absent.mcap"));
}

TEST(McapErrors, UnknownCompressionIsNamed) {
  TempDir dir;
  const std::string path = dir.file("comp.mcap");
  write_sample(path, Compression::kZstd);
  std::uint64_t chunk_at = 0;
  {
    Reader r(path);
    chunk_at = r.chunk_indexes().at(0).chunk_start_offset;
  }
  Bytes b = test::read_file(path);
  // Chunk content: start(8) end(8) uncompressed_size(8) crc(4) then the compression string (length 4,
  // "zstd").
  const std::size_t name_at = static_cast<std::size_t>(chunk_at + 9 + 28 + 4);
  ASSERT_EQ(std::string(b.begin() + static_cast<std::ptrdiff_t>(name_at),
                        b.begin() + static_cast<std::ptrdiff_t>(name_at) + 4),
            "zstd");
  std::memcpy(b.data() + name_at, "brot", 4);
  test::write_file(path, b);
  Reader r(path);
  expect_error([&] { r.read_messages(); }, ErrorKind::kUnknownCompression, path, chunk_at);
  try {
    r.read_messages();
  } catch (const McapError& e) {
    EXPECT_NE(e.reason().find("brot"), std::string::npos);
  }
}

TEST(McapErrors, RecordLengthRunningPastTheFileIsTruncation) {
  TempDir dir;
  const std::string path = dir.file("len.mcap");
  write_sample(path, Compression::kNone, /*summary=*/false);
  Bytes b = test::read_file(path);
  // Walk the records from the header to the first chunk.
  std::size_t at = 8;
  while (b[at] != 0x06) at += 9 + static_cast<std::size_t>(test::get_u64(b, at + 1));
  for (int i = 0; i < 8; ++i) b[at + 1 + static_cast<std::size_t>(i)] = i == 5 ? 0x10 : 0x00;  // 2^40 bytes
  test::write_file(path, b);
  expect_error([&] { Reader r(path); }, ErrorKind::kTruncated, path, at);
}

TEST(McapErrors, ChunkClaimingAnAbsurdSizeIsRefusedBeforeAllocating) {
  TempDir dir;
  const std::string path = dir.file("huge.mcap");
  write_sample(path, Compression::kZstd);
  std::uint64_t chunk_at = 0;
  {
    Reader r(path);
    chunk_at = r.chunk_indexes().at(0).chunk_start_offset;
  }
  Bytes b = test::read_file(path);
  const std::size_t usize_at = static_cast<std::size_t>(chunk_at + 9 + 16);
  for (int i = 0; i < 8; ++i) b[usize_at + static_cast<std::size_t>(i)] = 0xFF;
  test::write_file(path, b);
  Reader r(path);
  expect_error([&] { r.read_messages(); }, ErrorKind::kMalformed, path, chunk_at);
}

// Found by the mcap_reader fuzzer (tests/fuzz/long-run.sh): a 1055-byte file whose zstd chunk is a streamed
// frame (no content size in its header) and whose chunk header claims 1.2 GB uncompressed. The reader used to
// allocate and clear the 1.2 GB before decoding (5 s and 1.3 GB here, a libFuzzer timeout under load); the
// frame's blocks bound what it can hold (ZSTD_decompressBound, which also finds this one's blocks incomplete),
// so the claim is refused before any allocation.
TEST(McapErrors, StreamedZstdChunkClaimingMoreThanItsBlocksCanHoldIsRefusedBeforeAllocating) {
  const std::string path = std::string(VDT_SOURCE_DIR) + "/tests/unit/mcap/data/zstd-chunk-of-unstated-size-claiming-1.2GB.mcap";
  try {
    Reader r(path);
    (void)r.read_messages();
    ADD_FAILURE() << "the file was read";
  } catch (const McapError& e) {
    // Refused by the frame check before the allocation (this frame's blocks do not even add up), not by the
    // decoder after it ("decoded N bytes, header says ...").
    const std::string what = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::kMalformed) << what;
    EXPECT_TRUE(what.find("not a complete zstd frame") != std::string::npos ||
                what.find("beyond what its zstd blocks can hold") != std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace vdt::mcap
