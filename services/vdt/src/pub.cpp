// vdt pub TOPIC JSON: publish a sample given as (partial) JSON, once or at a rate. stamp_ns is set to the
// current time on each publication and sequence_number counts up, unless the JSON gives them.
#include "commands.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/msg/json.hpp"

namespace vdt::cli {
namespace {

struct PubOptions {
  std::string topic;
  std::string json;
  double rate_hz = 0;
  uint64_t count = 1;
  double wait_readers_s = 2.0;
  // Keep every sample until each reader acknowledged it (a blocking write) instead of the topic's keep-last
  // history: an unpaced burst then arrives whole at every keep-all reader (the recorder's) however fast it is
  // published. The number is the writer's bound of unacknowledged samples.
  int32_t keep_all = 0;
};

template <class T>
int pub(const bus::Topic<T>& topic, const PubOptions& o, Shared& shared) {
  msg::Json patch;
  try {
    patch = msg::Json::parse(o.json);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(std::string("the sample is not valid JSON: ") + e.what());
  }
  T sample;
  try {
    msg::from_json(patch, sample);
  } catch (const msg::JsonFieldError& e) {
    throw std::invalid_argument(std::string("the sample does not fit ") + std::string(msg::reflect::type_name<T>()) +
                                ": " + e.what());
  }
  const bool auto_stamp = !patch.contains("stamp_ns");
  const bool auto_seq = !patch.contains("sequence_number");
  auto participant = join_bus(shared.bus, "pub");
  bus::QosSpec qos = topic.qos;
  if (o.keep_all > 0) {
    qos.keep_all = true;
    qos.depth = o.keep_all;
  }
  bus::Writer<T> writer(participant, bus::Topic<T>{topic.name, qos, topic.description});
  // A sample written before any reader matched reaches nobody on a volatile topic.
  writer.wait_for_readers(1, std::chrono::milliseconds(static_cast<int64_t>(o.wait_readers_s * 1000)));
  const auto period = std::chrono::duration<double>(o.rate_hz > 0 ? 1.0 / o.rate_hz : 0.0);
  for (uint64_t i = 0; (o.count == 0 || i < o.count) && !shared.stop.stop_requested(); ++i) {
    if constexpr (requires { sample.stamp_ns(int64_t{}); })
      if (auto_stamp) sample.stamp_ns(now_ns());
    if constexpr (requires { sample.sequence_number(uint32_t{}); })
      if (auto_seq) sample.sequence_number(static_cast<uint32_t>(i));
    if (!writer.write(sample))
      throw std::runtime_error("Fast DDS refused sample " + std::to_string(i) +
                               (o.keep_all > 0 ? " (no reader acknowledged the full history within 5 s)" : ""));
    if (o.rate_hz > 0) shared.stop.wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(period));
  }
  // Let reliable delivery finish before the writer goes: a keep-all writer waits for every acknowledgment.
  if (o.keep_all > 0 && !writer.wait_for_acknowledgments(std::chrono::seconds(30)))
    throw std::runtime_error("not every reader acknowledged the samples within 30 s");
  shared.stop.wait_for(std::chrono::milliseconds(200));
  return 0;
}

}  // namespace

void register_pub(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<PubOptions>();
  auto* cmd = root.add_subcommand("pub", "publish a sample given as JSON (fields not given keep their defaults)");
  cmd->add_option("topic", o->topic, "topic name")->required();
  cmd->add_option("json", o->json, R"(the sample, e.g. '{"vehicle_id":"kp2-1","kind":"COMMAND_KIND_HOLD"}')")
      ->required();
  cmd->add_option("-r,--rate", o->rate_hz, "publications per second (default: as fast as possible)");
  cmd->add_option("-n,--count", o->count, "how many to publish; 0 = until Ctrl-C")->capture_default_str();
  cmd->add_option("--wait-readers", o->wait_readers_s, "seconds to wait for a reader before publishing")
      ->capture_default_str();
  cmd->add_option("--keep-all", o->keep_all,
                  "keep every sample until acknowledged, at most N unacknowledged (writes block): a burst "
                  "arrives whole at keep-all readers")
      ->check(CLI::Range(1, 10000000));
  cmd->callback([&shared, o] {
    with_topic(o->topic, [&](const auto& topic) { shared.exit_code = pub(topic, *o, shared); });
  });
}

}  // namespace vdt::cli
