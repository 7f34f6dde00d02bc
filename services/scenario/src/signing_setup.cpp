#include "signing_setup.hpp"

#include <fstream>

#include "vdt/mavlink/key_file.hpp"

namespace vdt::scenario {
namespace fs = std::filesystem;

fs::path signing_key_path(const fs::path& run_dir, const std::string& vehicle_id) {
  return run_dir / "signing" / (vehicle_id + ".key");
}

fs::path write_signed_vehicle_sim_config(const fs::path& vehicle_sim_config, const fs::path& run_dir,
                                         const std::string& vehicle_id) {
  const fs::path key = signing_key_path(run_dir, vehicle_id);
  fs::create_directories(key.parent_path());
  fs::permissions(key.parent_path(), fs::perms::owner_all, fs::perm_options::replace);
  mavlink::write_key_file(key, mavlink::random_key());

  YAML::Node root = YAML::LoadFile(vehicle_sim_config.string());
  const fs::path dir = fs::absolute(vehicle_sim_config).parent_path();
  YAML::Node s = root["vehicle_sim"];
  for (const char* k : {"vehicle_file", "gains_file"}) {
    if (s[k] && s[k].IsScalar() && fs::path(s[k].as<std::string>()).is_relative()) {
      s[k] = (dir / s[k].as<std::string>()).lexically_normal().string();
    }
  }
  YAML::Node signing;
  signing["mode"] = "required";
  signing["key_file"] = fs::absolute(key).string();
  s["signing"] = signing;
  const fs::path out = run_dir / "vehicle-sim.yaml";
  std::ofstream(out) << "# made by vdt-scenario (signed flight) from " << vehicle_sim_config.string() << "\n"
                     << root << "\n";
  return out;
}

void sign_gateway_vehicle(YAML::Node vehicle, const fs::path& run_dir, const std::string& vehicle_id) {
  vehicle["signing"]["key_file"] = fs::absolute(signing_key_path(run_dir, vehicle_id)).string();
}

}  // namespace vdt::scenario
