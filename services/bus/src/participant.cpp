#include "vdt/bus/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstdlib>
#include <unistd.h>

namespace vdt::bus {
namespace dds = eprosima::fastdds::dds;

std::filesystem::path default_profiles_file() {
  if (const char* env = std::getenv("VDT_DDS_PROFILES"); env && *env) return env;
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // build/bin, build/tests, build/bench and an install's bin/ all find ../share/vdt/.
    auto candidate = exe.parent_path().parent_path() / "share" / "vdt" / "dds_profiles.xml";
    if (std::filesystem::exists(candidate)) return candidate;
  }
  throw BusError(
      "no DDS profiles file: set VDT_DDS_PROFILES to config/dds/profiles.xml, or run the programs from the build "
      "tree, where share/vdt/dds_profiles.xml sits beside bin/");
}

int resolve_domain_id(std::optional<int> command_line, std::optional<int> config_value) {
  int id = 0;
  std::string from = "default";
  if (command_line) {
    id = *command_line;
    from = "--domain";
  } else if (const char* env = std::getenv("VDT_DOMAIN_ID"); env && *env) {
    char* end = nullptr;
    long v = std::strtol(env, &end, 10);
    if (*end != '\0') throw BusError(std::string("VDT_DOMAIN_ID='") + env + "' is not an integer");
    id = static_cast<int>(v);
    from = "VDT_DOMAIN_ID";
  } else if (config_value) {
    id = *config_value;
    from = "config dds.domain_id";
  }
  if (id < 0 || id > 232) throw BusError(from + ": domain id " + std::to_string(id) + " is outside 0..232");
  return id;
}

std::string resolve_profile(std::optional<std::string> config_value) {
  if (const char* env = std::getenv("VDT_DDS_PROFILE"); env && *env) return env;
  return config_value ? *config_value : std::string(kDefaultProfile);
}

Participant::Participant(const ParticipantOptions& options) : name_(options.name), domain_id_(options.domain_id) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  const auto file = options.profiles_file.empty() ? default_profiles_file() : options.profiles_file;
  if (!std::filesystem::exists(file)) throw BusError("DDS profiles file " + file.string() + " does not exist");
  // Loading the same file twice is harmless (Fast DDS keeps the first definition of each profile).
  if (factory->load_XML_profiles_file(file.string()) != ReturnCode_t::RETCODE_OK)
    throw BusError("cannot load DDS profiles file " + file.string() + " (malformed XML or unknown elements)");
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK)
    throw BusError("DDS profile '" + options.profile + "' is not defined in " + file.string());
  qos.name(options.name.empty() ? "vdt" : options.name);
  // Observers identify processes by these properties (vdt list).
  qos.properties().properties().emplace_back("vdt.process", options.name, true);
  qos.properties().properties().emplace_back("vdt.pid", std::to_string(::getpid()), true);
  participant_ = factory->create_participant(domain_id_, qos, options.listener,
                                             options.listener ? dds::StatusMask::all() : dds::StatusMask::none());
  if (!participant_)
    throw BusError("cannot create a DDS participant on domain " + std::to_string(domain_id_) + " with profile " +
                   options.profile);
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw BusError("cannot create the DDS publisher and subscriber");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic& Participant::topic_for(std::string_view name, const std::function<dds::TypeSupport()>& make_type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return *it->second;
  dds::TypeSupport type = make_type();
  // Other vendors (Cyclone 0.10) reject the type information Fast DDS 2.9 would attach.
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() && type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw BusError("cannot register type " + type_name);
  auto* t = participant_->create_topic(std::string(name), type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw BusError("cannot create topic " + std::string(name) + " of type " + type_name);
  topics_.emplace(std::string(name), t);
  return *t;
}

}  // namespace vdt::bus
