// vdt list: the topics, their types and the participants on the bus, from discovery.
#include <map>
#include <set>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "commands.hpp"

namespace vdt::cli {
namespace {
namespace rtps = eprosima::fastrtps::rtps;

struct ParticipantEntry {
  std::string name;
  std::string pid;
  int writers = 0;
  int readers = 0;
};

struct TopicEntry {
  std::set<std::string> types;
  int writers = 0;
  int readers = 0;
};

std::string prefix_of(const rtps::GUID_t& guid) {
  std::ostringstream s;
  s << guid.guidPrefix;
  return s.str();
}

class DiscoveryCollector : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    const auto key = prefix_of(info.info.m_guid);
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      auto& p = participants_[key];
      p.name = info.info.m_participantName.to_string();
      for (const auto& prop : info.info.m_properties)
        if (prop.first() == "vdt.pid") p.pid = prop.second();
    } else if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
               info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      participants_.erase(key);
    }
  }
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    std::lock_guard lock(mutex_);
    auto& t = topics_[info.info.topicName().to_string()];
    t.types.insert(info.info.typeName().to_string());
    ++t.writers;
    ++participants_[prefix_of(info.info.guid())].writers;
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::lock_guard lock(mutex_);
    auto& t = topics_[info.info.topicName().to_string()];
    t.types.insert(info.info.typeName().to_string());
    ++t.readers;
    ++participants_[prefix_of(info.info.guid())].readers;
  }

  void print(const std::string& self_prefix, bool show_catalog) {
    std::lock_guard lock(mutex_);
    std::printf("%-34s %-30s %7s %7s\n", "TOPIC", "TYPE", "WRITERS", "READERS");
    std::set<std::string> shown;
    auto row = [&](const std::string& name, const TopicEntry& t) {
      std::string types;
      for (const auto& ty : t.types) types += (types.empty() ? "" : ",") + ty;
      std::printf("%-34s %-30s %7d %7d\n", name.c_str(), types.c_str(), t.writers, t.readers);
      shown.insert(name);
    };
    for (const auto& [name, t] : topics_) row(name, t);
    if (show_catalog) {
      bus::for_each_topic([&](const auto& topic) {
        using T = typename std::remove_cvref_t<decltype(topic)>::Type;
        std::string name(topic.name);
        if (shown.count(name)) return;
        TopicEntry idle;
        idle.types.insert(std::string(msg::reflect::type_name<T>()));
        row(name, idle);
      });
    }
    std::printf("\n%-34s %-10s %7s %7s\n", "PARTICIPANT", "PID", "WRITERS", "READERS");
    for (const auto& [key, p] : participants_) {
      if (key == self_prefix || p.name.empty()) continue;
      std::printf("%-34s %-10s %7d %7d\n", p.name.c_str(), p.pid.empty() ? "-" : p.pid.c_str(), p.writers,
                  p.readers);
    }
    std::fflush(stdout);
  }

 private:
  std::mutex mutex_;
  std::map<std::string, ParticipantEntry> participants_;
  std::map<std::string, TopicEntry> topics_;
};

}  // namespace

void register_list(CLI::App& root, Shared& shared) {
  auto* cmd = root.add_subcommand("list", "list the topics, types and participants on the bus");
  auto wait_s = std::make_shared<double>(2.0);
  auto catalog = std::make_shared<bool>(false);
  cmd->add_option("-w,--wait", *wait_s, "seconds to listen for discovery")->capture_default_str();
  cmd->add_flag("--catalog", *catalog, "also list catalog topics that nobody uses right now");
  cmd->callback([&shared, wait_s, catalog] {
    DiscoveryCollector collector;
    auto participant = join_bus(shared.bus, "list", &collector);
    shared.stop.wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(*wait_s)));
    std::ostringstream self;
    self << participant.dds().guid().guidPrefix;
    collector.print(self.str(), *catalog);
    participant.dds().set_listener(nullptr);
  });
}

}  // namespace vdt::cli
