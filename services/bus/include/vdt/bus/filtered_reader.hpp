// A typed reader of a catalog topic that receives only the samples of the vehicles it names: a DDS
// ContentFilteredTopic on the topic's vehicle_id, so an observer watching one aircraft of a fleet does not take
// (deserialize, store, hand over) the samples of the others.
//
// The filter is a custom Fast DDS content filter class (kVehicleFilterClass), not the built-in DDS-SQL one: the
// built-in filter needs the types' TypeObjects, which the generated code (fastddsgen without -typeobject, for
// interoperability with Cyclone) does not register. The class is the expression "vehicle_id" with the accepted
// ids as parameters. A writer whose participant has the class too (enable_vehicle_filter) can filter before
// sending, where Fast DDS 2.9 filters on the writer side: only for writers with an infinite liveliness lease,
// not over intra-process or data-sharing delivery (docs/FLEET.md has what this means for the bus's stream QoS,
// measured); otherwise the reader's participant filters on arrival, before the sample is stored or handed over.
#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "vdt/bus/participant.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/topics.hpp"

namespace vdt::bus {

inline constexpr const char* kVehicleFilterClass = "VDT_VEHICLE_ID";
inline constexpr const char* kVehicleFilterExpression = "vehicle_id";

template <class T>
concept HasVehicleId = requires(const T& t) { t.vehicle_id(); };

// Registers the vehicle filter class on this participant (idempotent, thread-safe): needed by every
// participant that creates a FilteredReader, and by a writer's participant that should filter for them.
void enable_vehicle_filter(Participant& participant);

class FilteredReaderBase {
 public:
  FilteredReaderBase(const FilteredReaderBase&) = delete;
  FilteredReaderBase& operator=(const FilteredReaderBase&) = delete;

  ReaderStats stats() const;
  bool wait_for_writers(size_t n, std::chrono::milliseconds timeout) const;
  const std::vector<std::string>& vehicles() const { return vehicles_; }

 protected:
  // Throws BusError naming the topic when a vehicle id is empty, longer than 32 characters, or none is given.
  FilteredReaderBase(Participant& participant, eprosima::fastdds::dds::Topic& topic, const QosSpec& qos,
                     std::vector<std::string> vehicles);
  virtual ~FilteredReaderBase();
  void start();
  void close();  // the DataReader, then the filtered topic; idempotent
  virtual void drain(eprosima::fastdds::dds::DataReader& reader) = 0;
  void count_received() { received_.fetch_add(1, std::memory_order_relaxed); }

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(FilteredReaderBase& o) : owner(o) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { owner.drain(*reader); }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      owner.matched_.store(static_cast<size_t>(s.current_count));
    }
    void on_sample_lost(eprosima::fastdds::dds::DataReader*, const eprosima::fastdds::dds::SampleLostStatus& s) override {
      owner.lost_.store(static_cast<uint64_t>(s.total_count));
    }
    void on_sample_rejected(eprosima::fastdds::dds::DataReader*,
                            const eprosima::fastdds::dds::SampleRejectedStatus& s) override {
      owner.rejected_.store(static_cast<uint64_t>(s.total_count));
    }
    FilteredReaderBase& owner;
  };

  Participant& participant_;
  eprosima::fastdds::dds::Topic& topic_;
  std::vector<std::string> vehicles_;
  eprosima::fastdds::dds::DataReaderQos qos_;
  Listener listener_{*this};
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_ = nullptr;  // deleted through the participant
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;              // deleted through the subscriber
  std::atomic<uint64_t> received_{0}, lost_{0}, rejected_{0};
  std::atomic<size_t> matched_{0};
};

template <HasVehicleId T>
class FilteredReader final : public FilteredReaderBase {
 public:
  using Callback = std::function<void(const T&, const SampleMeta&)>;

  FilteredReader(Participant& participant, const Topic<T>& topic, std::vector<std::string> vehicles, Callback on_sample)
      : FilteredReaderBase(participant, participant.topic<T>(topic.name), topic.qos, std::move(vehicles)),
        on_sample_(std::move(on_sample)) {
    start();
  }
  ~FilteredReader() override { close(); }

 private:
  void drain(eprosima::fastdds::dds::DataReader& reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader.take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      SampleMeta meta;
      meta.source_stamp_ns = to_ns(info.source_timestamp);
      meta.reception_stamp_ns = to_ns(info.reception_timestamp);
      meta.publisher_id = publisher_id_of(info.publication_handle);
      meta.valid_data = info.valid_data;
      meta.instance_state = info.instance_state == eprosima::fastdds::dds::ALIVE_INSTANCE_STATE ? InstanceState::Alive
                            : info.instance_state == eprosima::fastdds::dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE
                                ? InstanceState::Disposed
                                : InstanceState::NoWriters;
      if (info.valid_data) count_received();
      on_sample_(sample_, meta);
    }
  }

  Callback on_sample_;
  T sample_;
};

}  // namespace vdt::bus
