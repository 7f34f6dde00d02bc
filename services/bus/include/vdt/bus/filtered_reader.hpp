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

// A reader of the samples of the named vehicles only. Throws BusError naming the topic when no vehicle id is
// given or one is empty or longer than 32 characters.
template <HasVehicleId T>
class FilteredReader final : public ReaderBase {
 public:
  using Callback = std::function<void(const T&, const SampleMeta&)>;

  FilteredReader(Participant& participant, const Topic<T>& topic, std::vector<std::string> vehicles, Callback on_sample)
      : ReaderBase(participant, participant.topic<T>(topic.name), topic.qos, true, std::move(vehicles)),
        on_sample_(std::move(on_sample)) {
    start({});
  }
  ~FilteredReader() override { close(); }

 private:
  void drain(eprosima::fastdds::dds::DataReader& reader) override { take_all(reader, sample_, on_sample_); }

  Callback on_sample_;
  T sample_;
};

}  // namespace vdt::bus
