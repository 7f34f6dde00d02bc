// recorder: records every selected catalog topic to MCAP (omgidl schemas, CDR as on the wire), with the
// reception time as log_time and the source time as publish_time. DDS callbacks serialise and queue; one
// thread writes. Every sample the bus or the queue could not deliver is counted, reported (health DEGRADED,
// an Event) and written into the file's summary metadata at the clean stop.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "vdt/app/program.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/recorder/catalog.hpp"
#include "vdt/recorder/cdr.hpp"
#include "vdt/recorder/config.hpp"
#include "vdt/runtime/health.hpp"
#include "vdt/runtime/service.hpp"

namespace vdt::recorder {
namespace {

struct CliOverrides {
  std::string output_dir;
  std::string file_name;
  std::vector<std::string> include;
  std::vector<std::string> exclude;
};

// One recorded topic: its channel, its DDS reader (type-erased owner) and what the bus said about it.
struct Tap {
  std::string topic;
  uint16_t channel = 0;
  std::shared_ptr<void> reader_owner;
  const bus::ReaderBase* reader = nullptr;
  std::atomic<uint64_t> disposals{0};  // instance disposals / writers lost: no data, not recorded
  bus::ReaderStats last_stats;         // as of the last check (or the final one, after the reader is gone)
};

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string utc_text(int64_t ns) {
  const std::time_t t = static_cast<std::time_t>(ns / 1000000000);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ",") + e;
  return s;
}

class Recorder {
 public:
  Recorder(runtime::ServiceContext& ctx, const RecorderConfig& cfg) : ctx_(ctx), cfg_(cfg) {}

  int run() {
    const int64_t start_ns = runtime::wall_clock_ns();
    RecordingOptions ro;
    ro.directory = cfg_.output_dir;
    ro.base_name = expand_file_name(cfg_.file_name, std::chrono::system_clock::now(), host_,
                                    ctx_.bus().domain_id(), ::getpid());
    ro.split_max_bytes = cfg_.split_max_bytes;
    ro.split_max_duration = cfg_.split_max_duration;
    ro.queue_capacity = cfg_.queue_capacity;
    ro.writer.profile = "vdt";
    ro.writer.library = "vdt-recorder " + std::string(app::version());
    ro.writer.compression = cfg_.compression;
    ro.writer.compression_level = cfg_.compression_level;
    ro.writer.chunk_size = cfg_.chunk_size_bytes;
    ro.writer.max_chunk_duration = cfg_.chunk_duration;
    ro.writer.max_chunk_wall_duration = cfg_.chunk_duration;
    ro.writer.sync = cfg_.sync;
    Recording recording(ro);

    std::vector<std::string> recorded;
    bus::for_each_topic([&](const auto& topic) {
      if (!cfg_.topics.selects(topic.name)) return;
      auto tap = std::make_unique<Tap>();
      tap->topic = std::string(topic.name);
      tap->channel = recording.add_channel(channel_spec(topic));
      taps_.push_back(std::move(tap));
      recorded.emplace_back(topic.name);
    });
    recording.add_metadata(
        {"vdt.recorder.run",
         {{"recorder_version", std::string(app::version())},
          {"domain_id", std::to_string(ctx_.bus().domain_id())},
          {"host", host_},
          {"pid", std::to_string(::getpid())},
          {"start_time_ns", std::to_string(start_ns)},
          {"start_time_utc", utc_text(start_ns)},
          {"topics", join(recorded)},
          {"include", join(cfg_.topics.include)},
          {"exclude", join(cfg_.topics.exclude)},
          {"log_time", "reception time (this host's clock), ns since the UNIX epoch"},
          {"publish_time", "DDS source timestamp (the writer's clock), ns since the UNIX epoch"}}});
    recording.start();

    // Readers last: from here on samples flow into the running recording.
    size_t i = 0;
    bus::for_each_topic([&](const auto& topic) {
      if (!cfg_.topics.selects(topic.name)) return;
      attach(topic, *taps_[i++], recording);
    });
    ctx_.log().info("recording.start", {{"file", recording.current_path().string()},
                                        {"topics", static_cast<int>(taps_.size())},
                                        {"queue_capacity", static_cast<long>(cfg_.queue_capacity)},
                                        {"reader_max_samples", static_cast<long>(cfg_.reader_max_samples)}});
    ctx_.event(msg::SEVERITY_INFO, "recorder.started", "recording to " + recording.current_path().string());

    while (!ctx_.stop().wait_for(std::chrono::seconds(1))) check(recording);

    // Readers first, so that no callback runs into a closed recording; then the last counts.
    for (auto& tap : taps_) {
      tap->last_stats = tap->reader->stats();
      tap->reader = nullptr;
      tap->reader_owner.reset();
    }
    check(recording);
    const int64_t stop_ns = runtime::wall_clock_ns();
    recording.close({summary(recording, start_ns, stop_ns)});
    for (const auto& c : recording.counts())
      ctx_.log().info("recording.topic", {{"topic", c.topic},
                                          {"written", static_cast<long>(c.written)},
                                          {"overflow", static_cast<long>(c.overflow)}});
    for (const auto& f : recording.closed_files())
      ctx_.log().info("recording.closed", {{"file", f.string()}});
    return 0;
  }

 private:
  // The topic's QoS with the recorder's own reader history: same reliability, durability and liveliness (so
  // it matches every writer the topic's readers match), keep-all up to the configured bound so that no unread
  // sample is overwritten in the reader.
  const bus::QosSpec& recorder_qos(const bus::QosSpec& spec) {
    for (const auto& q : qos_) {
      if (q->name == spec.name) return *q;
    }
    auto q = std::make_unique<bus::QosSpec>(spec);
    q->keep_all = true;
    q->depth = std::max(spec.depth, cfg_.reader_max_samples);
    qos_.push_back(std::move(q));
    return *qos_.back();
  }

  template <class T>
  void attach(const bus::Topic<T>& catalog_topic, Tap& tap, Recording& recording) {
    const bus::Topic<T> topic{catalog_topic.name, recorder_qos(catalog_topic.qos), catalog_topic.description};
    auto reader = std::make_shared<bus::Reader<T>>(
        ctx_.bus(), topic, [this, &tap, &recording](const T& s, const bus::SampleMeta& m) {
          if (!m.valid_data) {
            tap.disposals.fetch_add(1, std::memory_order_relaxed);
            return;
          }
          if constexpr (std::is_same_v<T, msg::ServiceHealth>) {
            std::lock_guard lock(hosts_mutex_);
            hosts_.insert(s.host().c_str());
          }
          QueuedSample q;
          q.channel = tap.channel;
          // Fast DDS fills the reception stamp; a zero would put the sample at 1970, so fall back to now.
          q.log_time = static_cast<uint64_t>(m.reception_stamp_ns > 0 ? m.reception_stamp_ns
                                                                      : runtime::wall_clock_ns());
          q.publish_time = static_cast<uint64_t>(m.source_stamp_ns > 0 ? m.source_stamp_ns : 0);
          serialize_cdr(s, q.data);
          recording.offer(std::move(q));
        });
    tap.reader = reader.get();
    tap.reader_owner = std::move(reader);
  }

  // Compares the counts with the last check: any new loss makes the service DEGRADED and raises an Event.
  void check(Recording& recording) {
    uint64_t lost = 0, rejected = 0;
    for (auto& tap : taps_) {
      if (tap->reader) tap->last_stats = tap->reader->stats();
      lost += tap->last_stats.lost;
      rejected += tap->last_stats.rejected;
    }
    const uint64_t overflow = recording.total_overflow();
    if (overflow == overflow_seen_ && lost == lost_seen_ && rejected == rejected_seen_) return;
    std::string worst;
    uint64_t worst_n = 0;
    for (const auto& c : recording.counts())
      if (c.overflow > worst_n) {
        worst_n = c.overflow;
        worst = c.topic;
      }
    std::ostringstream detail;
    detail << "samples not recorded: queue overflow " << overflow << ", lost on the bus " << lost
           << ", rejected " << rejected;
    if (!worst.empty()) detail << "; most overflow on " << worst << " (" << worst_n << ")";
    ctx_.set_health(msg::SERVICE_STATE_DEGRADED, detail.str());
    if (overflow > overflow_seen_)
      ctx_.event(msg::SEVERITY_WARNING, "recorder.overflow",
                 std::to_string(overflow - overflow_seen_) +
                     " samples refused by the full writer queue (capacity " +
                     std::to_string(cfg_.queue_capacity) + "); total " + std::to_string(overflow));
    if (lost > lost_seen_ || rejected > rejected_seen_)
      ctx_.event(msg::SEVERITY_WARNING, "recorder.samples_lost",
                 "the bus reports " + std::to_string(lost) + " samples lost and " + std::to_string(rejected) +
                     " rejected");
    ctx_.log().warn("recording.degraded", {{"overflow", static_cast<long>(overflow)},
                                           {"lost", static_cast<long>(lost)},
                                           {"rejected", static_cast<long>(rejected)}});
    overflow_seen_ = overflow;
    lost_seen_ = lost;
    rejected_seen_ = rejected;
  }

  mcap::Metadata summary(const Recording& recording, int64_t start_ns, int64_t stop_ns) {
    mcap::Metadata m{"vdt.recorder.summary", {}};
    auto& kv = m.metadata;
    kv["stop_time_ns"] = std::to_string(stop_ns);
    kv["stop_time_utc"] = utc_text(stop_ns);
    kv["duration_s"] = std::to_string(static_cast<double>(stop_ns - start_ns) * 1e-9);
    kv["stop_signal"] = std::to_string(ctx_.stop().signal_number());
    {
      std::lock_guard lock(hosts_mutex_);
      std::set<std::string> hosts = hosts_;
      hosts.insert(host_);
      kv["hosts"] = join(std::vector<std::string>(hosts.begin(), hosts.end()));
    }
    kv["queue_capacity"] = std::to_string(cfg_.queue_capacity);
    kv["reader_max_samples"] = std::to_string(cfg_.reader_max_samples);
    kv["queue_high_water"] = std::to_string(recording.queue_high_water());
    uint64_t written = 0, overflow = 0, lost = 0, rejected = 0;
    const auto counts = recording.counts();
    for (size_t i = 0; i < taps_.size(); ++i) {
      const auto& t = *taps_[i];
      const auto& c = counts[i];
      const std::string p = "topic." + t.topic + ".";
      kv[p + "received"] = std::to_string(t.last_stats.received);
      kv[p + "lost"] = std::to_string(t.last_stats.lost);
      kv[p + "rejected"] = std::to_string(t.last_stats.rejected);
      kv[p + "overflow"] = std::to_string(c.overflow);
      kv[p + "written"] = std::to_string(c.written);
      kv[p + "disposals"] = std::to_string(t.disposals.load());
      written += c.written;
      overflow += c.overflow;
      lost += t.last_stats.lost;
      rejected += t.last_stats.rejected;
    }
    kv["total.written"] = std::to_string(written);
    kv["total.overflow"] = std::to_string(overflow);
    kv["total.lost"] = std::to_string(lost);
    kv["total.rejected"] = std::to_string(rejected);
    return m;
  }

  runtime::ServiceContext& ctx_;
  const RecorderConfig& cfg_;
  const std::string host_ = host_name();
  std::vector<std::unique_ptr<bus::QosSpec>> qos_;  // declared before the readers: they outlive them
  std::vector<std::unique_ptr<Tap>> taps_;
  std::mutex hosts_mutex_;
  std::set<std::string> hosts_;
  uint64_t overflow_seen_ = 0, lost_seen_ = 0, rejected_seen_ = 0;
};

}  // namespace
}  // namespace vdt::recorder

int main(int argc, char** argv) {
  using namespace vdt;
  recorder::RecorderConfig cfg;
  recorder::CliOverrides cli;
  runtime::ServiceDefinition service;
  service.name = "recorder";
  service.description = "recorder: records every topic of the AAM-VDT bus to MCAP (omgidl + CDR)";
  service.add_options = [&cli](CLI::App& app) {
    app.add_option("-o,--output-dir", cli.output_dir,
                   "directory of the recordings (overrides recorder.output_dir)");
    app.add_option("--file-name", cli.file_name, "file name pattern (overrides recorder.file_name)");
    app.add_option("--include", cli.include, "topic patterns to record (overrides recorder.include)");
    app.add_option("--exclude", cli.exclude, "topic patterns not to record (overrides recorder.exclude)");
  };
  service.configure = [&cfg](const config::Node& root) {
    cfg = recorder::read_config(root, recorder::catalog_topic_names());
  };
  service.run = [&cfg, &cli](runtime::ServiceContext& ctx) {
    if (!cli.output_dir.empty()) cfg.output_dir = cli.output_dir;
    if (!cli.file_name.empty()) cfg.file_name = cli.file_name;
    if (!cli.include.empty()) cfg.topics.include = cli.include;
    if (!cli.exclude.empty()) cfg.topics.exclude = cli.exclude;
    for (const auto& p : cfg.topics.include) recorder::check_pattern(p);
    for (const auto& p : cfg.topics.exclude) recorder::check_pattern(p);
    recorder::Recorder r(ctx, cfg);
    return r.run();
  };
  return runtime::run_service(argc, argv, service);
}
