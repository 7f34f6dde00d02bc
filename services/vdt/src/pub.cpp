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
  bus::Writer<T> writer(participant, topic);
  // A sample written before any reader matched reaches nobody on a volatile topic.
  writer.wait_for_readers(1, std::chrono::milliseconds(static_cast<int64_t>(o.wait_readers_s * 1000)));
  const auto period = std::chrono::duration<double>(o.rate_hz > 0 ? 1.0 / o.rate_hz : 0.0);
  for (uint64_t i = 0; (o.count == 0 || i < o.count) && !shared.stop.stop_requested(); ++i) {
    if constexpr (requires { sample.stamp_ns(int64_t{}); })
      if (auto_stamp) sample.stamp_ns(now_ns());
    if constexpr (requires { sample.sequence_number(uint32_t{}); })
      if (auto_seq) sample.sequence_number(static_cast<uint32_t>(i));
    if (!writer.write(sample)) throw std::runtime_error("Fast DDS refused the sample");
    if (o.rate_hz > 0) shared.stop.wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(period));
  }
  // Let reliable delivery finish before the writer goes.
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
  cmd->callback([&shared, o] {
    with_topic(o->topic, [&](const auto& topic) { shared.exit_code = pub(topic, *o, shared); });
  });
}

}  // namespace vdt::cli
