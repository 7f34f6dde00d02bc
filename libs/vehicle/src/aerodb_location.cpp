#include "vdt/vehicle/aerodb_location.hpp"

#include <cstdlib>

#include "vdt/aero/aerodb_io.hpp"

namespace vdt::vehicle {

std::filesystem::path default_kp2_aerodb_path() {
  // Reading the environment is not mutable global state of ours; it lets an installed program find its data.
  if (const char* env = std::getenv("VDT_KP2_AERODB"); env != nullptr && *env != '\0') return env;
  return VDT_KP2_AERODB_DEFAULT;
}

std::shared_ptr<const aero::AeroDb> load_default_kp2_aerodb() {
  return std::make_shared<const aero::AeroDb>(aero::read_aerodb(default_kp2_aerodb_path()));
}

}  // namespace vdt::vehicle
