// One DDS participant per process, created from the profiles file (config/dds/profiles.xml), owning the
// publisher, the subscriber and the topics it has created. Writers and readers borrow it and must not
// outlive it.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "vdt/bus/type_support.hpp"

namespace vdt::bus {

class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view kDefaultProfile = "vdt.localhost";

struct ParticipantOptions {
  std::string name;                        // shown to observers, e.g. flight-dynamics
  int domain_id = 0;
  std::string profile{kDefaultProfile};
  std::filesystem::path profiles_file;     // empty: default_profiles_file()
  // Optional observer of discovery (vdt list); not owned, must outlive the participant.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
};

// VDT_DDS_PROFILES if set, else share/vdt/dds_profiles.xml beside the running program's bin/ directory.
std::filesystem::path default_profiles_file();

// The domain id: the command line's if given, else VDT_DOMAIN_ID, else the config's, else 0. Checked to lie
// within the range the RTPS port mapping allows (0..232).
int resolve_domain_id(std::optional<int> command_line, std::optional<int> config_value);

// VDT_DDS_PROFILE if set, else the config's, else vdt.localhost.
std::string resolve_profile(std::optional<std::string> config_value);

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& dds() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }
  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }

  // The DDS topic of that name and type, created on first use.
  template <class T>
  eprosima::fastdds::dds::Topic& topic(std::string_view name) {
    return topic_for(name, [] { return eprosima::fastdds::dds::TypeSupport(new typename TypeSupport<T>::PubSubType()); });
  }

 private:
  eprosima::fastdds::dds::Topic& topic_for(std::string_view name,
                                           const std::function<eprosima::fastdds::dds::TypeSupport()>& make_type);

  std::string name_;
  int domain_id_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;  // deleted through the factory
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
};

}  // namespace vdt::bus
