// A typed DDS writer on a catalog topic (RAII: the DataWriter is deleted with it).
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include "vdt/bus/participant.hpp"
#include "vdt/bus/qos.hpp"
#include "vdt/bus/topics.hpp"

namespace vdt::bus {

class WriterBase {
 public:
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  size_t matched_readers() const { return listener_.matched.load(); }
  // Waits until at least n readers have matched; false on timeout.
  bool wait_for_readers(size_t n, std::chrono::milliseconds timeout) const;
  uint64_t failed_writes() const { return failed_.load(); }
  // Blocks until every matched reliable reader acknowledged what was written, or the timeout; false on timeout.
  // A process about to exit calls it so that its last samples (a disposal) are not lost with its participant.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  const std::string& topic_name() const { return topic_name_; }

 protected:
  WriterBase(Participant& participant, eprosima::fastdds::dds::Topic& topic, const QosSpec& qos, bool keyed);
  ~WriterBase();

  bool write_raw(void* sample);
  bool dispose_raw(void* sample);

 private:
  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
      matched = static_cast<size_t>(status.current_count);
    }
    std::atomic<size_t> matched{0};
  };

  Participant& participant_;
  std::string topic_name_;
  Listener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;  // deleted through the publisher
  std::atomic<uint64_t> failed_{0};
};

template <class T>
class Writer : public WriterBase {
 public:
  Writer(Participant& participant, const Topic<T>& topic)
      : WriterBase(participant, participant.topic<T>(topic.name), topic.qos, is_keyed<T>()) {}

  // Publishes one sample; false (and counted) if Fast DDS refused it.
  bool write(const T& sample) { return write_raw(const_cast<T*>(&sample)); }
  // Ends the instance with the key of sample: readers see it disposed (a clean end, unlike a lost writer).
  bool dispose(const T& sample) { return dispose_raw(const_cast<T*>(&sample)); }
};

}  // namespace vdt::bus
