#include "vdt/mcap/recover.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <memory>

#include "chunk_codec.hpp"
#include "compression.hpp"
#include "file_io.hpp"
#include "record_codec.hpp"
#include "vdt/mcap/error.hpp"

namespace vdt::mcap {

using detail::ByteReader;
using detail::kRecordPrefix;
using detail::RecordView;

namespace {

constexpr std::uint8_t op(Opcode o) {
  return static_cast<std::uint8_t>(o);
}
constexpr std::uint64_t kMaxChunk = 1ull << 31;

void widen(std::optional<TimeRange>& range, std::uint64_t start, std::uint64_t end) {
  if (!range) {
    range = TimeRange{start, end};
  } else {
    range->start = std::min(range->start, start);
    range->end = std::max(range->end, end);
  }
}

// Counts whole Message records at the front of (possibly cut or damaged) chunk data.
std::uint64_t count_messages(std::span<const std::uint8_t> records) {
  std::uint64_t n = 0;
  const std::string label = "<damaged chunk>";
  ByteReader r(records, label, 0);
  try {
    while (r.remaining() > 0) {
      const RecordView v = detail::next_record(r);
      if (v.opcode == op(Opcode::kMessage)) ++n;
      if (v.opcode == 0) break;
    }
  } catch (const McapError&) {
    // The cut: everything before it was counted.
  }
  return n;
}

class Recovery {
 public:
  Recovery(const std::string& input, const std::string& output, const RecoverOptions& options)
      : in_(input), output_(output), options_(options) {}

  RecoveryReport run() {
    report_.input_bytes = in_.size();
    check_magic();
    std::uint64_t at = kMagic.size();
    const std::uint64_t size = in_.size();
    Bytes content;
    while (true) {
      if (at == size) {
        stop("file ends at a record boundary without DataEnd", at);
        break;
      }
      if (size - at < kRecordPrefix) {
        lose_tail(at, "record prefix cut");
        break;
      }
      std::array<std::uint8_t, kRecordPrefix> prefix{};
      in_.read_exact(at, prefix, "record prefix");
      const std::uint8_t opcode = prefix[0];
      std::uint64_t length = 0;
      for (int i = 0; i < 8; ++i)
        length |= static_cast<std::uint64_t>(prefix[1 + static_cast<std::size_t>(i)]) << (8 * i);
      if (opcode == 0) {
        lose_tail(at, "invalid opcode 0 (garbage after the last good record)");
        break;
      }
      if (length > size - at - kRecordPrefix) {
        if (opcode == op(Opcode::kChunk)) note_cut_chunk(at);
        lose_tail(at, "record (opcode " + std::to_string(opcode) + ") cut by the end of the file");
        break;
      }
      if (length > kMaxChunk * 2) {
        lose_tail(at, "record length " + std::to_string(length) + " is implausible");
        break;
      }
      content.resize(static_cast<std::size_t>(length));
      in_.read_exact(at + kRecordPrefix, content, "record content");
      RecordView v;
      v.opcode = opcode;
      v.offset = at;
      v.content = content;
      if (opcode == op(Opcode::kDataEnd) || opcode == op(Opcode::kFooter)) {
        report_.input_was_complete = true;
        break;
      }
      handle(v);
      at += kRecordPrefix + length;
    }
    if (!writer_) open_writer(Header{});
    writer_->close();
    report_.bytes_kept = report_.input_bytes - report_.bytes_lost;
    return report_;
  }

 private:
  void check_magic() {
    std::array<std::uint8_t, 8> magic{};
    const std::uint64_t n = std::min<std::uint64_t>(in_.size(), magic.size());
    in_.read_exact(0, std::span<std::uint8_t>(magic).first(static_cast<std::size_t>(n)), "leading magic");
    if (!std::equal(magic.begin(), magic.begin() + static_cast<std::ptrdiff_t>(n), kMagic.begin()))
      throw McapError(ErrorKind::kBadMagic, in_.path(), 0,
                      "not an MCAP file: no leading magic, nothing to recover");
    if (n < magic.size())
      throw McapError(ErrorKind::kTruncated, in_.path(), n,
                      "file cut inside the leading magic, nothing to recover");
  }

  void stop(const std::string& why, std::uint64_t at) {
    report_.stop_reason = why + " at offset " + std::to_string(at);
  }
  void lose_tail(std::uint64_t at, const std::string& why) {
    report_.bytes_lost += in_.size() - at;
    stop(why, at);
  }

  void open_writer(const Header& h) {
    WriterOptions o = options_.writer.value_or(WriterOptions{});
    if (!options_.writer) {
      o.profile = h.profile;
      o.library = h.library.empty() ? "vdt-mcap recover" : h.library + " (recovered by vdt-mcap)";
    }
    writer_ = std::make_unique<Writer>(output_, std::move(o));
  }
  Writer& writer() {
    if (!writer_) open_writer(Header{});
    return *writer_;
  }

  void handle(const RecordView& v) {
    const std::string& file = in_.path();
    ByteReader r = detail::content_reader(v, file);
    try {
      switch (static_cast<Opcode>(v.opcode)) {
        case Opcode::kHeader:
          if (!writer_) open_writer(detail::decode_header(r));
          break;
        case Opcode::kSchema:
          add_schema(detail::decode_schema(r));
          break;
        case Opcode::kChannel:
          add_channel(detail::decode_channel(r));
          break;
        case Opcode::kMessage: {
          const auto m = detail::decode_message(r);
          if (!keep_message(m)) report_.bytes_lost += v.total_size();
          break;
        }
        case Opcode::kChunk:
          handle_chunk(v, r);
          break;
        case Opcode::kMetadata:
          writer().write_metadata(detail::decode_metadata(r));
          ++report_.metadata_kept;
          break;
        case Opcode::kAttachment:
          writer().write_attachment(detail::decode_attachment(r, true));
          ++report_.attachments_kept;
          break;
        default:
          break;  // indexes and summary records are rebuilt by the writer; unknown opcodes skipped
      }
    } catch (const McapError& e) {
      if (e.kind() == ErrorKind::kIo && e.file() == output_) throw;  // the output, not the input, failed
      report_.bytes_lost += v.total_size();
    }
  }

  void add_schema(const Schema& s) {
    if (s.id == 0 || schema_ids_.count(s.id) > 0) return;
    schema_ids_[s.id] = writer().add_schema(s.name, s.encoding, s.data);
    ++report_.schemas;
  }
  void add_channel(const Channel& c) {
    if (channel_ids_.count(c.id) > 0) return;
    std::uint16_t schema = 0;
    if (c.schema_id != 0) {
      const auto it = schema_ids_.find(c.schema_id);
      if (it == schema_ids_.end()) return;  // its schema was lost: messages on it cannot be decoded
      schema = it->second;
    }
    channel_ids_[c.id] = writer().add_channel(schema, c.topic, c.message_encoding, c.metadata);
    ++report_.channels;
  }
  bool keep_message(const detail::MessageRecordView& m) {
    const auto it = channel_ids_.find(m.channel_id);
    if (it == channel_ids_.end()) {
      ++report_.messages_lost;
      return false;
    }
    writer().write(it->second, m.log_time, m.publish_time, m.data, m.sequence);
    ++report_.messages_kept;
    widen(report_.kept_time, m.log_time, m.log_time);
    return true;
  }

  void handle_chunk(const RecordView& v, ByteReader& r) {
    const detail::ChunkView c = detail::decode_chunk(r);
    const std::string label = in_.path() + " (chunk at " + std::to_string(v.offset) + ")";
    std::vector<RecordView> inner;
    try {
      detail::load_chunk(decompressor_, c, in_.path(), v.offset, true, kMaxChunk, records_);
      // Parse everything first so a chunk is kept or dropped as a whole.
      detail::for_each_chunk_record(records_, label, [&](const RecordView& x) {
        ByteReader ir = detail::content_reader(x, label);
        if (x.opcode == op(Opcode::kSchema)) detail::decode_schema(ir);
        if (x.opcode == op(Opcode::kChannel)) detail::decode_channel(ir);
        if (x.opcode == op(Opcode::kMessage)) detail::decode_message(ir);
        inner.push_back(x);
      });
    } catch (const McapError&) {
      ++report_.chunks_dropped;
      report_.messages_lost +=
          count_messages(c.uncompressed_size <= kMaxChunk
                             ? decompressor_.decompress_prefix(c.compression, c.records, c.uncompressed_size)
                             : Bytes{});
      widen(report_.lost_time, c.message_start_time, c.message_end_time);
      report_.bytes_lost += v.total_size();
      return;
    }
    ++report_.chunks_kept;
    for (const RecordView& x : inner) {
      ByteReader ir = detail::content_reader(x, label);
      if (x.opcode == op(Opcode::kSchema)) add_schema(detail::decode_schema(ir));
      if (x.opcode == op(Opcode::kChannel)) add_channel(detail::decode_channel(ir));
      if (x.opcode == op(Opcode::kMessage)) keep_message(detail::decode_message(ir));
    }
  }

  // The chunk runs past the end of the file: report what its header and surviving payload still tell.
  void note_cut_chunk(std::uint64_t at) {
    ++report_.chunks_dropped;
    const Bytes rest = in_.read(at + kRecordPrefix, in_.size() - at - kRecordPrefix, "cut chunk");
    ByteReader r(rest, in_.path(), at + kRecordPrefix);
    try {
      const std::uint64_t start = r.u64();
      const std::uint64_t end = r.u64();
      widen(report_.lost_time, start, end);
      const std::uint64_t usize = r.u64();
      r.u32();
      const std::string compression = r.string("chunk compression");
      const std::uint64_t n = r.u64();
      const auto payload = r.take(std::min<std::uint64_t>(n, r.remaining()), "chunk records");
      if (usize <= kMaxChunk)
        report_.messages_lost += count_messages(decompressor_.decompress_prefix(compression, payload, usize));
    } catch (const McapError&) {
      // Cut inside the chunk header: nothing more to learn.
    }
  }

  detail::InputFile in_;
  std::string output_;
  RecoverOptions options_;
  RecoveryReport report_;
  std::unique_ptr<Writer> writer_;
  std::map<std::uint16_t, std::uint16_t> schema_ids_;   // input id -> output id
  std::map<std::uint16_t, std::uint16_t> channel_ids_;  // input id -> output id
  detail::ChunkDecompressor decompressor_;
  Bytes records_;
};

}  // namespace

RecoveryReport recover(const std::string& input, const std::string& output, const RecoverOptions& options) {
  std::error_code ec;
  if (std::filesystem::equivalent(input, output, ec))
    throw McapError(ErrorKind::kInvalidArgument, output, 0, "recover() output must not be its input");
  Recovery r(input, output, options);
  return r.run();
}

}  // namespace vdt::mcap
