#include "vdt/recorder/recording.hpp"

#include <map>
#include <stdexcept>

#include "vdt/mcap/rolling_writer.hpp"

namespace vdt::recorder {

namespace {

// The storage of a recording: a rolling writer when a split limit is set, else one file that must not exist
// yet (a recording is evidence: never overwrite one).
std::unique_ptr<mcap::RecordWriter> open_storage(const RecordingOptions& o) {
  std::filesystem::create_directories(o.directory);
  if (o.split_max_bytes > 0 || o.split_max_duration.count() > 0) {
    mcap::RollingOptions r;
    r.directory = o.directory;
    r.base_name = o.base_name;
    r.max_file_bytes = o.split_max_bytes;
    r.max_file_duration = o.split_max_duration;
    r.writer = o.writer;
    return std::make_unique<mcap::RollingWriter>(r);
  }
  const auto path = o.directory / (o.base_name + ".mcap");
  if (std::filesystem::exists(path))
    throw std::runtime_error("recording " + path.string() + " already exists; refusing to overwrite it");
  return std::make_unique<mcap::Writer>(path.string(), o.writer);
}

}  // namespace

Recording::Recording(RecordingOptions options) : options_(std::move(options)) {
  if (options_.queue_capacity == 0)
    throw std::invalid_argument("recording: queue capacity must be at least 1");
  sink_ = open_storage(options_);
}

Recording::~Recording() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() reports errors to callers that ask.
  }
}

uint16_t Recording::add_channel(const ChannelSpec& spec) {
  if (thread_.joinable()) throw std::logic_error("recording: add_channel after start");
  // One schema record per distinct type name.
  auto it = schemas_by_name_.find(spec.schema_name);
  if (it == schemas_by_name_.end())
    it = schemas_by_name_.emplace(spec.schema_name, sink_->add_schema(spec.schema_name, "omgidl", spec.schema_text))
             .first;
  const uint16_t schema = it->second;
  const uint16_t id = sink_->add_channel(schema, spec.topic, "cdr", spec.metadata);
  if (id != channels_.size() + 1) throw std::logic_error("recording: unexpected channel id");
  auto c = std::make_unique<Channel>();
  c->topic = spec.topic;
  channels_.push_back(std::move(c));
  return id;
}

void Recording::add_metadata(const mcap::Metadata& metadata) {
  if (thread_.joinable()) throw std::logic_error("recording: add_metadata after start");
  sink_->write_metadata(metadata);
}

void Recording::start() {
  if (thread_.joinable() || closed_) throw std::logic_error("recording: started twice");
  thread_ = std::thread([this] { run(); });
}

bool Recording::offer(QueuedSample&& sample) {
  if (sample.channel == 0 || sample.channel > channels_.size())
    throw std::invalid_argument("recording: unknown channel " + std::to_string(sample.channel));
  Channel& c = *channels_[sample.channel - 1];
  size_t depth = 0;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() >= options_.queue_capacity) {
      c.overflow.fetch_add(1, std::memory_order_relaxed);
      overflow_total_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    queue_.push_back(std::move(sample));
    depth = queue_.size();
  }
  c.queued.fetch_add(1, std::memory_order_relaxed);
  if (depth == 1) cv_.notify_one();
  if (depth > high_water_.load(std::memory_order_relaxed))
    high_water_.store(depth, std::memory_order_relaxed);
  return true;
}

void Recording::run() {
  std::deque<QueuedSample> batch;
  try {
    for (;;) {
      bool stop = false;
      {
        std::unique_lock lock(mutex_);
        cv_.wait_for(lock, options_.poll_period, [this] { return stopping_ || !queue_.empty(); });
        batch.swap(queue_);
        stop = stopping_ && batch.empty();
      }
      for (const auto& s : batch) {
        sink_->write(s.channel, s.log_time, s.publish_time, s.data, std::nullopt);
        channels_[s.channel - 1]->written.fetch_add(1, std::memory_order_relaxed);
      }
      batch.clear();
      sink_->poll();
      if (stop) return;
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    writer_error_ = std::current_exception();
    stopping_ = true;  // refuse (and count) whatever comes next
  }
}

void Recording::close(const std::vector<mcap::Metadata>& closing_metadata) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    stopping_ = true;
    closed_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (writer_error_) std::rethrow_exception(writer_error_);
  // Samples queued after the writer thread left (none once stopping_ is set) would be here.
  for (const auto& s : queue_) {
    sink_->write(s.channel, s.log_time, s.publish_time, s.data, std::nullopt);
    channels_[s.channel - 1]->written.fetch_add(1, std::memory_order_relaxed);
  }
  queue_.clear();
  for (const auto& m : closing_metadata) sink_->write_metadata(m);
  sink_->close();
}

std::vector<ChannelCounts> Recording::counts() const {
  std::vector<ChannelCounts> out;
  for (const auto& c : channels_)
    out.push_back({c->topic, c->queued.load(), c->written.load(), c->overflow.load()});
  return out;
}

std::filesystem::path Recording::current_path() const {
  return sink_->current_path();
}
std::vector<std::filesystem::path> Recording::closed_files() const {
  return sink_->closed_files();
}

size_t Recording::queue_depth() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

}  // namespace vdt::recorder
