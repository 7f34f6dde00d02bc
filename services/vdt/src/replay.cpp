// vdt replay FILE: republishes a recording on its original topics with its original timing (log time, i.e. as
// the recorder received it), scaled by --speed, from --start seconds into the file, optionally only some
// topics. SIGUSR2 or Enter on a terminal pauses and resumes; 'q' + Enter or Ctrl-C stops.
//
// Sample contents are published unchanged (stamp_ns and the like are the original ones, unless
// --mark-replay); the DDS source timestamp an observer sees is the time of republication, because the bus
// writer stamps samples when they are written.
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/recorder/catalog.hpp"
#include "vdt/recorder/cdr.hpp"
#include "vdt/recorder/decode.hpp"
#include "vdt/recorder/glob.hpp"

namespace vdt::cli {
namespace {

struct ReplayOptions {
  std::string file;
  double speed = 1.0;
  double start_s = 0.0;
  double duration_s = 0.0;
  std::vector<std::string> topics;
  double wait_readers_s = 2.0;
  bool mark_replay = false;
  bool start_paused = false;
  bool quiet = false;
};

// SIGUSR2 toggles pause. A signal handler can only reach the program through something static; this one
// counter is written by the handler alone and read by the replay loop.
std::atomic<unsigned>& pause_toggles() {
  static std::atomic<unsigned> toggles{0};
  return toggles;
}
extern "C" void on_sigusr2(int) {
  pause_toggles().fetch_add(1, std::memory_order_relaxed);
}

class PauseSignal {
 public:
  PauseSignal() {
    struct sigaction sa {};
    sa.sa_handler = on_sigusr2;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGUSR2, &sa, &previous_);
  }
  ~PauseSignal() { sigaction(SIGUSR2, &previous_, nullptr); }
  PauseSignal(const PauseSignal&) = delete;
  PauseSignal& operator=(const PauseSignal&) = delete;

 private:
  struct sigaction previous_ {};
};

// One writer per replayed topic, taking CDR bytes.
struct Publisher {
  std::string topic;
  std::shared_ptr<void> owner;
  const bus::WriterBase* writer = nullptr;
  std::function<bool(std::span<const uint8_t>)> publish;
  uint64_t count = 0;
};

template <class T>
Publisher make_publisher(bus::Participant& participant, const bus::Topic<T>& topic, bool mark_replay) {
  auto writer = std::make_shared<bus::Writer<T>>(participant, topic);
  Publisher p;
  p.topic = std::string(topic.name);
  p.writer = writer.get();
  p.publish = [w = writer.get(), mark_replay,
               sample = std::make_shared<T>()](std::span<const uint8_t> bytes) {
    recorder::deserialize_cdr(bytes, *sample);
    if constexpr (std::is_same_v<T, msg::VehicleState>)
      if (mark_replay) sample->source(msg::STATE_SOURCE_REPLAY);
    return w->write(*sample);
  };
  p.owner = std::move(writer);
  return p;
}

int replay(const ReplayOptions& o, Shared& shared) {
  if (!(o.speed > 0) || o.speed > 1000)
    throw std::invalid_argument("vdt replay: --speed must be in (0, 1000]");
  if (o.start_s < 0 || o.duration_s < 0)
    throw std::invalid_argument("vdt replay: --start and --duration must be >= 0");
  recorder::TopicSelection selection;
  if (!o.topics.empty()) selection.include = o.topics;
  for (const auto& p : selection.include) recorder::check_pattern(p);

  mcap::Reader reader(o.file);
  const auto& stats = reader.statistics();
  if (stats.message_count == 0) throw std::invalid_argument("vdt replay: " + o.file + " holds no messages");

  PauseSignal pause_signal;
  auto participant = join_bus(shared.bus, "replay");
  std::map<uint16_t, Publisher> publishers;
  mcap::MessageFilter filter;
  for (const auto& [id, channel] : reader.channels()) {
    if (!selection.selects(channel.topic)) continue;
    const mcap::Schema* schema = nullptr;
    if (auto it = reader.schemas().find(channel.schema_id); it != reader.schemas().end())
      schema = &it->second;
    const bool in_catalog = recorder::with_catalog_topic(channel.topic, [&](const auto& topic) {
      using T = typename std::remove_cvref_t<decltype(topic)>::Type;
      const auto why = recorder::schema_mismatch(channel, schema, msg::reflect::StructInfo<T>::type_name,
                                                 msg::reflect::StructInfo<T>::idl_schema());
      if (!why.empty()) {
        std::cerr << "vdt replay: skipping " << channel.topic << ": " << why << "\n";
        return;
      }
      publishers.emplace(id, make_publisher(participant, topic, o.mark_replay));
      filter.topics.insert(channel.topic);
    });
    if (!in_catalog)
      std::cerr << "vdt replay: skipping " << channel.topic << ": not a topic of the catalog\n";
  }
  if (publishers.empty())
    throw std::invalid_argument("vdt replay: no topic of " + o.file + " can be replayed");

  filter.start_time = stats.message_start_time + static_cast<uint64_t>(o.start_s * 1e9);
  if (o.duration_s > 0) filter.end_time = filter.start_time + static_cast<uint64_t>(o.duration_s * 1e9);

  // Volatile topics reach only readers matched before the write: give observers time to match.
  const auto wait_until =
      std::chrono::steady_clock::now() +
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.wait_readers_s));
  for (auto& [id, p] : publishers) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(wait_until - std::chrono::steady_clock::now());
    if (left.count() > 0) p.writer->wait_for_readers(1, left);
  }

  const bool tty = ::isatty(STDIN_FILENO) != 0;
  if (tty && !o.quiet) std::cerr << "vdt replay: Enter pauses/resumes, q + Enter stops\n";
  bool paused = o.start_paused;
  unsigned toggles_seen = pause_toggles().load();
  // Reads pause toggles (signal, terminal) and keeps `paused` current; false if the user asked to quit.
  auto controls = [&]() {
    const unsigned t = pause_toggles().load();
    if (t != toggles_seen) {
      if ((t - toggles_seen) % 2) paused = !paused;
      toggles_seen = t;
      if (!o.quiet) std::cerr << (paused ? "vdt replay: paused\n" : "vdt replay: resumed\n");
    }
    if (tty) {
      pollfd fd{STDIN_FILENO, POLLIN, 0};
      if (::poll(&fd, 1, 0) > 0) {
        std::string line;
        if (!std::getline(std::cin, line) || line == "q") return false;
        paused = !paused;
        if (!o.quiet) std::cerr << (paused ? "vdt replay: paused\n" : "vdt replay: resumed\n");
      }
    }
    return true;
  };

  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  clock::time_point origin = started;  // wall time of filter.start_time, moved on by pauses
  bool first = true;
  uint64_t first_log = 0, published = 0, failed = 0;
  struct Stop {};
  try {
    reader.for_each_message(filter, [&](const mcap::MessageView& m) {
      auto it = publishers.find(m.channel.id);
      if (it == publishers.end()) return;
      if (first) {
        first_log = m.log_time;
        origin = clock::now();
        first = false;
      }
      const auto offset = std::chrono::nanoseconds(
          static_cast<int64_t>(static_cast<double>(m.log_time - first_log) / o.speed));
      for (;;) {
        if (shared.stop.stop_requested() || !controls()) throw Stop{};
        if (paused) {
          const auto t0 = clock::now();
          shared.stop.wait_for(std::chrono::milliseconds(20));
          origin += clock::now() - t0;  // time stands still while paused
          continue;
        }
        const auto due = origin + offset;
        const auto now = clock::now();
        if (now >= due) break;
        // Short slices keep pause and stop responsive; the last one lands on time.
        std::this_thread::sleep_for(std::min<clock::duration>(due - now, std::chrono::milliseconds(20)));
      }
      if (it->second.publish(m.data)) {
        ++it->second.count;
        ++published;
      } else {
        ++failed;
      }
    });
  } catch (const Stop&) {
  }
  // Reliable delivery of the last samples before the writers go.
  shared.stop.wait_for(std::chrono::milliseconds(300));
  const double elapsed = std::chrono::duration<double>(clock::now() - started).count();
  if (!o.quiet) {
    std::cout << "replayed " << published << " samples in " << elapsed << " s at speed " << o.speed;
    if (failed) std::cout << " (" << failed << " refused by the bus)";
    std::cout << "\n";
    for (const auto& [id, p] : publishers) std::cout << "  " << p.topic << ": " << p.count << "\n";
  }
  return failed ? 1 : 0;
}

}  // namespace

void register_replay(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<ReplayOptions>();
  auto* cmd = root.add_subcommand("replay", "republish a recording on the bus with its original timing");
  cmd->add_option("file", o->file, "the MCAP recording")->required()->check(CLI::ExistingFile);
  cmd->add_option("-s,--speed", o->speed, "time factor: 2 plays twice as fast")->capture_default_str();
  cmd->add_option("--start", o->start_s, "seconds into the recording to start from")->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "seconds of the recording to play (0: to the end)");
  cmd->add_option("--topics", o->topics, "only topics matching these patterns");
  cmd->add_option("--wait-readers", o->wait_readers_s, "seconds to wait for readers before playing")
      ->capture_default_str();
  cmd->add_flag("--mark-replay", o->mark_replay, "publish VehicleState with source STATE_SOURCE_REPLAY");
  cmd->add_flag("--paused", o->start_paused, "start paused (resume with SIGUSR2 or Enter)");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress or summary output");
  cmd->callback([&shared, o] { shared.exit_code = replay(*o, shared); });
}

}  // namespace vdt::cli
