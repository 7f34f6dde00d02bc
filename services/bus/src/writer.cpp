#include "vdt/bus/writer.hpp"

namespace vdt::bus {
namespace dds = eprosima::fastdds::dds;

WriterBase::WriterBase(Participant& participant, dds::Topic& topic, const QosSpec& qos, bool keyed)
    : participant_(participant), topic_name_(topic.get_name()) {
  writer_ = participant_.publisher().create_datawriter(&topic, writer_qos(qos, keyed), &listener_,
                                                       dds::StatusMask::publication_matched());
  if (!writer_) throw BusError("cannot create a writer on topic " + topic_name_);
}

WriterBase::~WriterBase() { participant_.publisher().delete_datawriter(writer_); }

bool WriterBase::write_raw(void* sample) {
  if (writer_->write(sample)) return true;
  failed_.fetch_add(1);
  return false;
}

bool WriterBase::dispose_raw(void* sample) {
  return writer_->dispose(sample, dds::HANDLE_NIL) == ReturnCode_t::RETCODE_OK;
}

bool WriterBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  const eprosima::fastrtps::Duration_t max_wait(static_cast<double>(timeout.count()) / 1000.0);
  return writer_->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK;
}

bool WriterBase::wait_for_readers(size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched_readers() < n) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace vdt::bus
