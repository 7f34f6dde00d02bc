#include "observer.hpp"

#include <chrono>

namespace vdt::cli {

bus::Participant join_bus(const BusOptions& options, const std::string& what,
                          eprosima::fastdds::dds::DomainParticipantListener* listener) {
  bus::ParticipantOptions p;
  p.name = "vdt-" + what;
  p.domain_id = bus::resolve_domain_id(options.domain, std::nullopt);
  p.profile = options.profile.empty() ? bus::resolve_profile(std::nullopt) : options.profile;
  p.listener = listener;
  return bus::Participant(p);
}

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace vdt::cli
