// vdt echo TOPIC: every sample as one JSON line, optionally only one vehicle's. With --vehicle on a topic whose
// type has a vehicle_id the reader is content-filtered (services/bus FilteredReader), so watching one aircraft
// of a fleet takes one aircraft's samples, not the fleet's; other topics are filtered here, on the JSON.
#include <atomic>

#include "commands.hpp"
#include "vdt/bus/filtered_reader.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/msg/json.hpp"

namespace vdt::cli {
namespace {

struct EchoOptions {
  std::string topic;
  std::string vehicle;
  uint64_t count = 0;
  double timeout_s = 0;
  bool meta = false;
};

// Until --count samples were printed, --timeout passed or the user stopped it.
template <class T>
int wait_until_done(const bus::Topic<T>& topic, const EchoOptions& o, Shared& shared, const std::atomic<uint64_t>& printed) {
  const auto start = std::chrono::steady_clock::now();
  while (!shared.stop.stop_requested()) {
    shared.stop.wait_for(std::chrono::milliseconds(50));
    if (o.timeout_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(o.timeout_s))
      break;
  }
  if (o.count && printed.load() < o.count) {
    std::cerr << "vdt echo: got " << printed.load() << " of " << o.count << " samples on " << topic.name
              << " before the timeout\n";
    return kExitTimeout;
  }
  return 0;
}

template <class T>
int echo(const bus::Topic<T>& topic, const EchoOptions& o, Shared& shared) {
  auto participant = join_bus(shared.bus, "echo");
  LinePrinter out;
  std::atomic<uint64_t> printed{0};
  auto on_sample = [&](const T& sample, const bus::SampleMeta& meta) {
    if (!meta.valid_data) return;
    if (o.count && printed.load() >= o.count) return;
    msg::Json data = msg::to_json(sample);
    if (!o.vehicle.empty() && data.value("vehicle_id", std::string()) != o.vehicle) return;
    if (o.meta) {
      msg::Json line{{"topic", topic.name},
                          {"source_stamp_ns", meta.source_stamp_ns},
                          {"reception_stamp_ns", meta.reception_stamp_ns},
                          {"data", std::move(data)}};
      out.print(line.dump());
    } else {
      out.print(data.dump());
    }
    if (o.count && printed.fetch_add(1) + 1 >= o.count) shared.stop.request_stop();
  };
  if constexpr (bus::HasVehicleId<T>) {
    if (!o.vehicle.empty()) {
      bus::FilteredReader<T> reader(participant, topic, {o.vehicle}, on_sample);
      return wait_until_done(topic, o, shared, printed);
    }
  }
  bus::Reader<T> reader(participant, topic, on_sample);
  return wait_until_done(topic, o, shared, printed);
}

}  // namespace

void register_echo(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<EchoOptions>();
  auto* cmd = root.add_subcommand("echo", "print the samples of a topic as JSON lines");
  cmd->add_option("topic", o->topic, "topic name, e.g. vdt/twin/vehicle_state")->required();
  cmd->add_option("-v,--vehicle", o->vehicle, "only samples whose vehicle_id is this");
  cmd->add_option("-n,--count", o->count, "exit after this many samples");
  cmd->add_option("-t,--timeout", o->timeout_s, "give up after this many seconds (exit code 3 if --count not met)");
  cmd->add_flag("--meta", o->meta, "wrap each sample with its topic and source/reception stamps");
  cmd->callback([&shared, o] {
    with_topic(o->topic, [&](const auto& topic) { shared.exit_code = echo(topic, *o, shared); });
  });
}

}  // namespace vdt::cli
