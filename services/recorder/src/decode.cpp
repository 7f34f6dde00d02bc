#include "vdt/recorder/decode.hpp"

#include "vdt/recorder/catalog.hpp"
#include "vdt/recorder/cdr.hpp"

namespace vdt::recorder {

std::string schema_mismatch(const mcap::Channel& channel, const mcap::Schema* schema,
                            std::string_view type_name, std::string_view idl) {
  if (!schema) return "channel has no schema";
  if (channel.message_encoding != "cdr")
    return "message encoding '" + channel.message_encoding + "', expected cdr";
  if (schema->encoding != "omgidl") return "schema encoding '" + schema->encoding + "', expected omgidl";
  if (schema->name != type_name) return "schema '" + schema->name + "' is not " + std::string(type_name);
  if (std::string_view(reinterpret_cast<const char*>(schema->data.data()), schema->data.size()) != idl)
    return "schema " + schema->name + " differs from this build's IDL (recorded by another version)";
  return {};
}

std::map<uint16_t, DecodedChannel> decodable_channels(const mcap::Reader& reader,
                                                      std::vector<ChannelProblem>* problems) {
  std::map<uint16_t, DecodedChannel> out;
  for (const auto& [id, channel] : reader.channels()) {
    const mcap::Schema* schema = nullptr;
    if (auto it = reader.schemas().find(channel.schema_id); it != reader.schemas().end())
      schema = &it->second;
    std::string problem =
        schema ? "schema '" + schema->name + "' is no catalog type" : "channel has no schema";
    const bool known = schema && with_catalog_type(schema->name, [&](auto tag) {
                         using T = typename decltype(tag)::type;
                         problem = schema_mismatch(channel, schema, msg::reflect::StructInfo<T>::type_name,
                                                   msg::reflect::StructInfo<T>::idl_schema());
                         if (!problem.empty()) return;
                         DecodedChannel d;
                         d.id = id;
                         d.topic = channel.topic;
                         d.type_name = std::string(msg::reflect::StructInfo<T>::type_name);
                         d.columns = msg::flat::columns<T>();
                         d.decode = [](std::span<const uint8_t> bytes) {
                           return msg::flat::values(deserialize_cdr<T>(bytes));
                         };
                         out.emplace(id, std::move(d));
                       });
    if ((!known || !problem.empty()) && problems) problems->push_back({channel.topic, problem});
  }
  return out;
}

}  // namespace vdt::recorder
