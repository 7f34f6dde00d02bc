#include "vdt/mcap/rolling_writer.hpp"

#include <cstdio>
#include <mutex>
#include <system_error>
#include <utility>
#include <vector>

#include "byte_io.hpp"
#include "vdt/mcap/error.hpp"

namespace vdt::mcap {

namespace {
struct ChannelSpec {
  std::uint16_t schema_id;
  std::string topic;
  std::string encoding;
  KeyValueMap metadata;
};
}  // namespace

class RollingWriter::Impl {
 public:
  Impl(RollingOptions options, ClosedCallback on_closed)
      : opt_(std::move(options)), on_closed_(std::move(on_closed)) {
    if (opt_.base_name.empty())
      throw McapError(ErrorKind::kInvalidArgument, opt_.directory.string(), 0, "empty base_name");
    std::error_code ec;
    std::filesystem::create_directories(opt_.directory, ec);
    if (ec)
      throw McapError(ErrorKind::kIo, opt_.directory.string(), 0, "cannot create directory: " + ec.message());
    open_next();
  }

  Writer& writer() {
    if (!writer_)
      throw McapError(ErrorKind::kInvalidArgument, current_.string(), 0, "rolling writer used after close()");
    return *writer_;
  }

  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view text) {
    const std::uint16_t id = writer().add_schema(name, encoding, text);
    schemas_.push_back(Schema{id, std::string(name), std::string(encoding), Bytes(text.begin(), text.end())});
    return id;
  }

  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view encoding,
                            const KeyValueMap& metadata) {
    const std::uint16_t id = writer().add_channel(schema_id, topic, encoding, metadata);
    channels_.push_back(ChannelSpec{schema_id, std::string(topic), std::string(encoding), metadata});
    sequences_.push_back(0);
    return id;
  }

  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
             std::span<const std::uint8_t> data, std::optional<std::uint32_t> sequence) {
    if (channel_id == 0 || channel_id > channels_.size())
      throw McapError(ErrorKind::kInvalidArgument, current_.string(), 0,
                      "message on unknown channel id " + std::to_string(channel_id));
    writer();
    if (due_for_split(log_time)) roll();
    if (!file_has_messages_) {
      file_first_time_ = log_time;
      file_has_messages_ = true;
    }
    // Sequence numbers continue across files: the writer of each file would restart them at 1.
    const std::uint32_t seq = sequence ? *sequence : ++sequences_[channel_id - 1u];
    writer_->write(channel_id, log_time, publish_time, data, seq);
  }

  void write_metadata(const Metadata& m) {
    writer().write_metadata(m);
    metadata_.push_back(m);
  }

  void poll() { writer().poll(); }
  void flush() { writer().flush(); }

  void close() {
    if (!writer_) return;
    finish_current();
  }

  std::filesystem::path current_path() const { return current_; }
  std::vector<std::filesystem::path> closed_files() const {
    std::lock_guard lock(closed_mutex_);
    return closed_;
  }
  std::uint32_t file_count() const { return index_; }

 private:
  bool due_for_split(std::uint64_t log_time) const {
    if (!file_has_messages_) return false;
    const WriterStats s = writer_->stats();
    if (opt_.max_file_bytes > 0 && s.bytes_written + s.open_chunk_bytes >= opt_.max_file_bytes) return true;
    if (opt_.max_file_duration.count() > 0 && log_time >= file_first_time_ &&
        log_time - file_first_time_ >= static_cast<std::uint64_t>(opt_.max_file_duration.count()))
      return true;
    return false;
  }

  std::filesystem::path name_for(std::uint32_t index) const {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "_%04u.mcap", index);
    return opt_.directory / (opt_.base_name + suffix);
  }

  void open_next() {
    ++index_;
    current_ = name_for(index_);
    writer_ = std::make_unique<Writer>(current_.string(), opt_.writer);
    file_has_messages_ = false;
    for (const auto& s : schemas_) writer_->add_schema(s.name, s.encoding, s.data);
    for (const auto& c : channels_) writer_->add_channel(c.schema_id, c.topic, c.encoding, c.metadata);
    for (const auto& m : metadata_) writer_->write_metadata(m);
  }

  void finish_current() {
    writer_->close();
    ClosedFile closed{current_, index_, writer_->stats()};
    writer_.reset();
    {
      std::lock_guard lock(closed_mutex_);
      closed_.push_back(closed.path);
    }
    if (on_closed_) on_closed_(closed);
  }

  void roll() {
    finish_current();
    open_next();
  }

  RollingOptions opt_;
  ClosedCallback on_closed_;
  mutable std::mutex closed_mutex_;  // closed_files() may be asked from another thread than the writer's
  std::vector<std::filesystem::path> closed_;
  std::unique_ptr<Writer> writer_;
  std::filesystem::path current_;
  std::uint32_t index_ = 0;
  bool file_has_messages_ = false;
  std::uint64_t file_first_time_ = 0;
  std::vector<Schema> schemas_;
  std::vector<ChannelSpec> channels_;
  std::vector<std::uint32_t> sequences_;
  std::vector<Metadata> metadata_;
};

RollingWriter::RollingWriter(RollingOptions options, ClosedCallback on_closed)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(on_closed))) {}

RollingWriter::~RollingWriter() {
  try {
    if (impl_) impl_->close();
  } catch (...) {
    // A destructor must not throw; callers that need to know call close() themselves.
  }
}

std::uint16_t RollingWriter::add_schema(std::string_view name, std::string_view encoding,
                                        std::string_view text) {
  return impl_->add_schema(name, encoding, text);
}
std::uint16_t RollingWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                         std::string_view message_encoding, const KeyValueMap& metadata) {
  return impl_->add_channel(schema_id, topic, message_encoding, metadata);
}
void RollingWriter::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                          std::span<const std::uint8_t> data, std::optional<std::uint32_t> sequence) {
  impl_->write(channel_id, log_time, publish_time, data, sequence);
}
void RollingWriter::write_metadata(const Metadata& metadata) {
  impl_->write_metadata(metadata);
}
void RollingWriter::poll() {
  impl_->poll();
}
void RollingWriter::flush() {
  impl_->flush();
}
void RollingWriter::close() {
  impl_->close();
}
std::filesystem::path RollingWriter::current_path() const {
  return impl_->current_path();
}
std::vector<std::filesystem::path> RollingWriter::closed_files() const {
  return impl_->closed_files();
}
std::uint32_t RollingWriter::file_count() const {
  return impl_->file_count();
}

}  // namespace vdt::mcap
