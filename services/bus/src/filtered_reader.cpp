#include "vdt/bus/filtered_reader.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

#include <map>
#include <mutex>
#include <optional>
#include <set>

namespace vdt::bus {
namespace dds = eprosima::fastdds::dds;
namespace {

// Reads the vehicle_id of a serialized sample of one type (the whole sample is decoded: robust to where the
// field sits; a VehicleState takes about a microsecond). Empty optional: not decodable.
using VehicleIdOf = std::optional<std::string> (*)(const dds::IContentFilter::SerializedPayload&);

template <class T>
std::optional<std::string> vehicle_id_of(const dds::IContentFilter::SerializedPayload& payload) {
  // FastBuffer wants a mutable pointer but deserialization only reads.
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<eprosima::fastrtps::rtps::octet*>(payload.data)),
                                       payload.length);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  T sample;
  try {
    cdr.read_encapsulation();
    sample.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return std::nullopt;
  }
  return std::string(sample.vehicle_id().c_str());
}

// Every catalog type with a vehicle_id, by its registered type name: built once, never changed.
const std::map<std::string, VehicleIdOf, std::less<>>& decoders() {
  static const auto table = [] {
    std::map<std::string, VehicleIdOf, std::less<>> t;
    for_each_topic([&t](const auto& topic) {
      using T = typename std::decay_t<decltype(topic)>::Type;
      if constexpr (HasVehicleId<T>) {
        typename TypeSupport<T>::PubSubType type;
        t.emplace(type.getName(), &vehicle_id_of<T>);
      }
    });
    return t;
  }();
  return table;
}

// Fast DDS's filter interfaces have no virtual destructor; ours are only ever deleted as their own type.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class VehicleFilter final : public dds::IContentFilter {
 public:
  VehicleFilter(VehicleIdOf decode, std::set<std::string> ids) : decode_(decode), ids_(std::move(ids)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    const auto id = decode_(payload);
    if (!id) return true;  // not a sample we can read (a key-only notice): let the reader decide, lose nothing
    std::lock_guard lock(mutex_);
    return ids_.count(*id) > 0;
  }
  void set_ids(std::set<std::string> ids) {
    std::lock_guard lock(mutex_);
    ids_ = std::move(ids);
  }

 private:
  VehicleIdOf decode_;
  mutable std::mutex mutex_;  // a remote reader may change its parameters while a writer filters
  std::set<std::string> ids_;
};

// Stateless (filters are owned by Fast DDS between create and delete), so one instance serves every participant.
class VehicleFilterFactory final : public dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char* type_name, const dds::TopicDataType*,
                                     const char* filter_expression, const ParameterSeq& parameters,
                                     dds::IContentFilter*& filter_instance) override {
    std::set<std::string> ids;
    for (dds::LoanableCollection::size_type i = 0; i < parameters.length(); ++i) ids.insert(parameters[i]);
    if (filter_instance && !filter_expression) {  // new parameters for an existing filter
      if (ids.empty()) return ReturnCode_t::RETCODE_BAD_PARAMETER;
      static_cast<VehicleFilter*>(filter_instance)->set_ids(std::move(ids));
      return ReturnCode_t::RETCODE_OK;
    }
    if (!filter_expression || std::string_view(filter_expression) != kVehicleFilterExpression || ids.empty())
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    const auto it = decoders().find(std::string_view(type_name));
    if (it == decoders().end()) return ReturnCode_t::RETCODE_UNSUPPORTED;
    if (filter_instance) delete_content_filter(nullptr, filter_instance);
    filter_instance = new VehicleFilter(it->second, std::move(ids));  // owned by Fast DDS until delete
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, dds::IContentFilter* filter_instance) override {
    delete static_cast<VehicleFilter*>(filter_instance);
    return ReturnCode_t::RETCODE_OK;
  }
};

#pragma GCC diagnostic pop

VehicleFilterFactory& factory() {
  static VehicleFilterFactory instance;  // stateless; outlives every participant
  return instance;
}

std::mutex& registration_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void enable_vehicle_filter(Participant& participant) {
  std::lock_guard lock(registration_mutex());
  if (participant.dds().lookup_content_filter_factory(kVehicleFilterClass)) return;
  if (participant.dds().register_content_filter_factory(kVehicleFilterClass, &factory()) != ReturnCode_t::RETCODE_OK)
    throw BusError(std::string("cannot register the content filter class ") + kVehicleFilterClass);
}

}  // namespace vdt::bus
