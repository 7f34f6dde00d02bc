#include "vdt/bus/reader.hpp"

#include <cstring>
#include <thread>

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

ReaderBase::ReaderBase(Participant& participant, dds::Topic& topic, const QosSpec& qos, bool keyed)
    : participant_(participant), topic_(topic), topic_name_(topic.get_name()), qos_(reader_qos(qos, keyed)) {}

void ReaderBase::start(WriterLostCallback on_writer_lost) {
  on_writer_lost_ = std::move(on_writer_lost);
  reader_ = participant_.subscriber().create_datareader(&topic_, qos_, &listener_, dds::StatusMask::all());
  if (!reader_) throw BusError("cannot create a reader on topic " + topic_name_);
}

void ReaderBase::close() {
  if (!reader_) return;
  reader_->set_listener(nullptr);
  participant_.subscriber().delete_datareader(reader_);
  reader_ = nullptr;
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
