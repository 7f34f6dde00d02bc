// What the recorder, replay and export know of the catalog: each topic's channel description (schema and
// metadata), and finding a catalog type by the schema name stored in a file.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "vdt/bus/topics.hpp"
#include "vdt/recorder/recording.hpp"

namespace vdt::recorder {

inline std::string_view reliability_name(bus::Reliability r) {
  return r == bus::Reliability::Reliable ? "reliable" : "best_effort";
}
inline std::string_view durability_name(bus::Durability d) {
  return d == bus::Durability::TransientLocal ? "transient_local" : "volatile";
}

// The channel of a catalog topic: schema = the type's stand-alone OMG IDL, metadata = its QoS and key, so
// that a replay or another tool can recreate the topic as it was.
template <class T>
ChannelSpec channel_spec(const bus::Topic<T>& topic) {
  using Info = msg::reflect::StructInfo<T>;
  ChannelSpec c;
  c.topic = std::string(topic.name);
  c.schema_name = std::string(Info::type_name);
  c.schema_text = std::string(Info::idl_schema());
  c.metadata = {
      {"dds.type", std::string(Info::type_name)},
      {"dds.key", std::string(Info::key_field)},
      {"dds.qos.profile", std::string(topic.qos.name)},
      {"dds.qos.reliability", std::string(reliability_name(topic.qos.reliability))},
      {"dds.qos.durability", std::string(durability_name(topic.qos.durability))},
      {"dds.qos.history_depth", std::to_string(topic.qos.depth)},
      {"dds.qos.liveliness_lease_ms", std::to_string(topic.qos.liveliness_lease.count())},
      {"cdr.encapsulation", "CDR_LE (XCDR1)"},
      {"description", std::string(topic.description)},
  };
  return c;
}

inline std::vector<std::string> catalog_topic_names() {
  std::vector<std::string> names;
  bus::for_each_topic([&](const auto& t) { names.emplace_back(t.name); });
  return names;
}

// Calls f(std::type_identity<T>{}) for the catalog type whose name is type_name; false if none has it.
template <class F>
bool with_catalog_type(std::string_view type_name, F&& f) {
  bool found = false;
  bus::for_each_topic([&](const auto& topic) {
    using T = typename std::remove_cvref_t<decltype(topic)>::Type;
    if (!found && msg::reflect::StructInfo<T>::type_name == type_name) {
      found = true;
      f(std::type_identity<T>{});
    }
  });
  return found;
}

// Calls f(topic) for the catalog topic of that name; false if none.
template <class F>
bool with_catalog_topic(std::string_view name, F&& f) {
  bool found = false;
  bus::for_each_topic([&](const auto& topic) {
    if (!found && topic.name == name) {
      found = true;
      f(topic);
    }
  });
  return found;
}

}  // namespace vdt::recorder
