#pragma once

#include <filesystem>
#include <memory>

#include "vdt/aero/aerodb.hpp"

namespace vdt::vehicle {

// The generated KP-2 AeroDB of this build (build/data/kp2_aerodb.json), or $VDT_KP2_AERODB when set.
std::filesystem::path default_kp2_aerodb_path();
// Reads and validates it (aero::AeroDbError on a bad or missing file).
std::shared_ptr<const aero::AeroDb> load_default_kp2_aerodb();

}  // namespace vdt::vehicle
