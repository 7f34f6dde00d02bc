// vdt rate TOPIC: the publication rate of a topic and the one-way latency of its samples (reception time minus
// source time, meaningful on one host or with synchronised clocks), once a second.
#include <algorithm>
#include <vector>

#include "commands.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/msg/json.hpp"

namespace vdt::cli {
namespace {

struct RateOptions {
  std::string topic;
  std::string vehicle;
  double duration_s = 0;
  bool json = false;
};

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  auto k = static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

template <class T>
int rate(const bus::Topic<T>& topic, const RateOptions& o, Shared& shared) {
  auto participant = join_bus(shared.bus, "rate");
  std::mutex mutex;
  std::vector<double> latencies_ms;
  uint64_t window_count = 0;
  bus::Reader<T> reader(participant, topic, [&](const T& sample, const bus::SampleMeta& meta) {
    if (!meta.valid_data) return;
    if (!o.vehicle.empty()) {
      if constexpr (requires { sample.vehicle_id(); }) {
        if (o.vehicle != sample.vehicle_id().c_str()) return;
      }
    }
    std::lock_guard lock(mutex);
    ++window_count;
    latencies_ms.push_back(static_cast<double>(meta.reception_stamp_ns - meta.source_stamp_ns) / 1e6);
  });
  const auto start = std::chrono::steady_clock::now();
  auto window_start = start;
  LinePrinter out;
  while (!shared.stop.wait_for(std::chrono::seconds(1))) {
    const auto now = std::chrono::steady_clock::now();
    std::vector<double> lat;
    uint64_t n = 0;
    {
      std::lock_guard lock(mutex);
      lat.swap(latencies_ms);
      n = window_count;
      window_count = 0;
    }
    const double window = std::chrono::duration<double>(now - window_start).count();
    window_start = now;
    const double hz = static_cast<double>(n) / window;
    const double p50 = percentile(lat, 0.5), p99 = percentile(lat, 0.99);
    const double max = lat.empty() ? 0 : *std::max_element(lat.begin(), lat.end());
    char line[256];
    if (o.json)
      std::snprintf(line, sizeof line,
                    R"({"topic":"%s","rate_hz":%.3f,"samples":%llu,"latency_ms":{"p50":%.4f,"p99":%.4f,"max":%.4f}})",
                    std::string(topic.name).c_str(), hz, static_cast<unsigned long long>(n), p50, p99, max);
    else
      std::snprintf(line, sizeof line, "%s: %.2f Hz (%llu samples)  latency p50 %.3f ms  p99 %.3f ms  max %.3f ms",
                    std::string(topic.name).c_str(), hz, static_cast<unsigned long long>(n), p50, p99, max);
    out.print(line);
    if (o.duration_s > 0 && std::chrono::duration<double>(now - start).count() >= o.duration_s) break;
  }
  const auto stats = reader.stats();
  if (stats.lost || stats.rejected)
    std::cerr << "vdt rate: " << stats.lost << " samples lost, " << stats.rejected << " rejected\n";
  return 0;
}

}  // namespace

void register_rate(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<RateOptions>();
  auto* cmd = root.add_subcommand("rate", "measure the rate and latency of a topic, once a second");
  cmd->add_option("topic", o->topic, "topic name")->required();
  cmd->add_option("-v,--vehicle", o->vehicle, "only samples of this vehicle_id");
  cmd->add_option("--duration", o->duration_s, "stop after this many seconds (default: until Ctrl-C)");
  cmd->add_flag("--json", o->json, "print JSON lines");
  cmd->callback([&shared, o] {
    with_topic(o->topic, [&](const auto& topic) { shared.exit_code = rate(topic, *o, shared); });
  });
}

}  // namespace vdt::cli
