#include "vdt/bus/reader.hpp"

#include <sstream>
#include <thread>

#include "vdt/bus/filtered_reader.hpp"

namespace vdt::bus {
namespace dds = eprosima::fastdds::dds;

uint64_t publisher_id_of(const dds::InstanceHandle_t& handle) {
  // The handle is the writer's 16-byte GUID; fold it (FNV-1a) into one number for maps and logs.
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < 16; ++i) {
    h ^= handle.value[i];
    h *= 1099511628211ull;
  }
  return h;
}

int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<int64_t>(t.seconds()) * 1000000000LL + static_cast<int64_t>(t.nanosec());
}

SampleMeta ReaderBase::meta_of(const dds::SampleInfo& info) {
  SampleMeta meta;
  meta.source_stamp_ns = to_ns(info.source_timestamp);
  meta.reception_stamp_ns = to_ns(info.reception_timestamp);
  meta.publisher_id = publisher_id_of(info.publication_handle);
  meta.valid_data = info.valid_data;
  meta.instance_state = info.instance_state == dds::ALIVE_INSTANCE_STATE ? InstanceState::Alive
                        : info.instance_state == dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE ? InstanceState::Disposed
                                                                                        : InstanceState::NoWriters;
  return meta;
}

ReaderBase::ReaderBase(Participant& participant, dds::Topic& topic, const QosSpec& qos, bool keyed,
                       std::optional<std::vector<std::string>> vehicle_filter)
    : participant_(participant),
      topic_(topic),
      topic_name_(topic.get_name()),
      vehicles_(vehicle_filter.value_or(std::vector<std::string>{})),
      filtered_(vehicle_filter.has_value()),
      qos_(reader_qos(qos, keyed)) {
  if (!filtered_) return;
  if (vehicles_.empty()) throw BusError("a filtered reader of " + topic_name_ + " needs at least one vehicle id");
  for (const auto& v : vehicles_)
    if (v.empty() || v.size() > 32)
      throw BusError("a filtered reader of " + topic_name_ + ": vehicle id '" + v + "' is not 1 to 32 characters");
}

void ReaderBase::start(WriterLostCallback on_writer_lost) {
  on_writer_lost_ = std::move(on_writer_lost);
  dds::TopicDescription* source = &topic_;
  if (filtered_) {
    enable_vehicle_filter(participant_);
    // Topic names are unique within a participant: this reader's address makes its filtered topic's name so.
    std::ostringstream name;
    name << topic_name_ << "|vehicle_id|" << static_cast<const void*>(this);
    filtered_topic_ = participant_.dds().create_contentfilteredtopic(name.str(), &topic_, kVehicleFilterExpression,
                                                                     vehicles_, kVehicleFilterClass);
    if (!filtered_topic_) throw BusError("cannot create the vehicle filter on topic " + topic_name_);
    source = filtered_topic_;
  }
  reader_ = participant_.subscriber().create_datareader(source, qos_, &listener_, dds::StatusMask::all());
  if (!reader_) {
    close();
    throw BusError(std::string("cannot create a ") + (filtered_ ? "filtered " : "") + "reader on topic " + topic_name_);
  }
}

void ReaderBase::close() {
  if (reader_) {
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
    reader_ = nullptr;
  }
  if (filtered_topic_) {
    participant_.dds().delete_contentfilteredtopic(filtered_topic_);
    filtered_topic_ = nullptr;
  }
}

ReaderBase::~ReaderBase() { close(); }

ReaderStats ReaderBase::stats() const {
  return ReaderStats{received_.load(), lost_.load(), rejected_.load(), matched_.load()};
}

bool ReaderBase::wait_for_writers(size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched_.load() < n) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace vdt::bus
