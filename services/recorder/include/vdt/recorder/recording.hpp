// The DDS-free half of the recorder: serialized samples go through a bounded queue to one writer thread that
// owns the MCAP file (single or split). A full queue refuses the sample and counts it against its channel, so
// that nothing is dropped silently; the counts go into the file's summary metadata at close().
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vdt/mcap/record_writer.hpp"
#include "vdt/mcap/records.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::recorder {

struct QueuedSample {
  uint16_t channel = 0;
  uint64_t log_time = 0;      // reception time, ns since the UNIX epoch
  uint64_t publish_time = 0;  // source time, ns since the UNIX epoch
  std::vector<uint8_t> data;  // CDR with encapsulation header
};

struct RecordingOptions {
  std::filesystem::path directory;
  std::string base_name;  // <base_name>.mcap, or <base_name>_0001.mcap ... when split
  uint64_t split_max_bytes = 0;
  std::chrono::nanoseconds split_max_duration{0};
  mcap::WriterOptions writer;
  size_t queue_capacity = 65536;
  // How often the writer thread polls the file so that the open chunk reaches the disk within its wall limit
  // even when every topic falls silent.
  std::chrono::milliseconds poll_period{100};
};

struct ChannelSpec {
  std::string topic;
  std::string schema_name;  // e.g. vdt::msg::VehicleState; one schema per distinct name
  std::string schema_text;  // OMG IDL
  mcap::KeyValueMap metadata;
};

struct ChannelCounts {
  std::string topic;
  uint64_t queued = 0;    // accepted into the queue
  uint64_t written = 0;   // handed to the MCAP writer
  uint64_t overflow = 0;  // refused because the queue was full
};

class Recording {
 public:
  explicit Recording(RecordingOptions options);
  ~Recording();  // close() if not done; errors are swallowed there, call close()
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  // Before start(): declares a channel (its schema once per name); returns the channel id.
  uint16_t add_channel(const ChannelSpec& spec);
  // Before start(): metadata written at the head of the file (and of every part when split).
  void add_metadata(const mcap::Metadata& metadata);
  // Starts the writer thread.
  void start();

  // From any thread: queues a sample; false (counted as overflow of its channel) if the queue is full, and
  // then the sample is left untouched (a producer that may wait can offer it again).
  bool offer(QueuedSample&& sample);

  // Drains the queue, writes the given closing metadata (e.g. the run summary), writes the summary
  // section and footer, and closes the file. Rethrows a write error the writer thread met. Idempotent.
  void close(const std::vector<mcap::Metadata>& closing_metadata = {});

  std::vector<ChannelCounts> counts() const;
  uint64_t total_overflow() const { return overflow_total_.load(std::memory_order_relaxed); }
  // The file being written (the current part when split).
  std::filesystem::path current_path() const;
  // Files finished so far (each part when split).
  std::vector<std::filesystem::path> closed_files() const;
  size_t queue_depth() const;
  size_t queue_high_water() const { return high_water_.load(std::memory_order_relaxed); }

 private:
  struct Channel {
    std::string topic;
    std::atomic<uint64_t> queued{0}, written{0}, overflow{0};
  };
  void run();

  RecordingOptions options_;
  std::unique_ptr<mcap::RecordWriter> sink_;  // one file or a rolling sequence: the recording does not care
  std::vector<std::unique_ptr<Channel>> channels_;  // index = channel id - 1
  std::map<std::string, uint16_t> schemas_by_name_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<QueuedSample> queue_;
  bool stopping_ = false;
  bool closed_ = false;
  std::atomic<uint64_t> overflow_total_{0};
  std::atomic<size_t> high_water_{0};
  std::exception_ptr writer_error_;
  std::thread thread_;
};

}  // namespace vdt::recorder
