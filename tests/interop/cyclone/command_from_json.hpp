// An OperatorCommand for the Cyclone writer, read from the JSON the observer prints (IDL field names, enums
// as wire values). Strict: every field must be present, with the right JSON type, within its bounds.
#pragma once

#include <vdt_cyclone/operator_command.h>

#include <vector>

#include "cyclone_types.hpp"

namespace vdt::cyclone {

class OwnedCommand {
 public:
  // Throws ObserverError naming the field path and the reason.
  explicit OwnedCommand(const Json& document);
  // The waypoint buffer points into this object.
  OwnedCommand(const OwnedCommand&) = delete;
  OwnedCommand& operator=(const OwnedCommand&) = delete;

  const vdt_msg_OperatorCommand& sample() const { return command_; }

 private:
  vdt_msg_OperatorCommand command_{};
  std::vector<vdt_msg_Vector3> waypoints_;
};

}  // namespace vdt::cyclone
