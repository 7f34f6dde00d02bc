// The message types of idl/ as Cyclone DDS sees them: the idlc-generated C structs and topic descriptors, and
// a JSON view of each sample with the IDL field names (enums as their wire values, nested structs as
// objects).
#pragma once

#include <dds/dds.h>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace vdt::cyclone {

using Json = nlohmann::ordered_json;

struct TypeEntry {
  std::string_view name;  // as in IDL, without the module: VehicleState
  const dds_topic_descriptor_t* descriptor;
  Json (*to_json)(const void* sample);
};

// Accepts VehicleState or vdt::msg::VehicleState; throws ObserverError naming the known types otherwise.
const TypeEntry& find_type(std::string_view name);

}  // namespace vdt::cyclone
