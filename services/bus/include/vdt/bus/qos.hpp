// The QoS of the bus, as data: each topic of the catalog names one QosSpec, so the code and the docs agree.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>
#include <cstdint>
#include <string_view>

namespace vdt::bus {

enum class Reliability { BestEffort, Reliable };
enum class Durability { Volatile, TransientLocal };

struct QosSpec {
  std::string_view name;
  Reliability reliability;
  Durability durability;
  int32_t depth;                              // KEEP_LAST depth per instance; with keep_all, the bound per instance
  std::chrono::milliseconds liveliness_lease;  // 0 = infinite
  // Samples of megabytes: published asynchronously (fragmented) and stored in history sized per sample, not
  // preallocated at the type's maximum.
  bool large_samples = false;
  // KEEP_ALL: nothing is overwritten; a full history (depth samples of an instance, a configured limit) refuses the
  // next sample instead, so a reliable writer waits and resends rather than a sample being lost. For the
  // recorder and for a writer that must deliver a burst whole (`vdt pub --keep-all`), never for the streams.
  bool keep_all = false;
};

// Fleet sizing for keyed topics: Fast DDS keeps only 10 instances by default and drops the rest silently.
inline constexpr int32_t kMaxInstances = 4096;

// Streams of state at tens to hundreds of hertz. Reliable on this host (loopback UDP); the writer never blocks
// on a slow reader because history is keep-last.
inline constexpr QosSpec kStreamQos{"stream", Reliability::Reliable, Durability::Volatile, 8,
                                    std::chrono::milliseconds(1000)};
// Commands: reliable, in order, never replayed to a late joiner (an old command must not fly the aircraft).
inline constexpr QosSpec kCommandQos{"command", Reliability::Reliable, Durability::Volatile, 32,
                                     std::chrono::milliseconds(0)};
// Latest status per key: a late joiner gets the current value.
inline constexpr QosSpec kStatusQos{"status", Reliability::Reliable, Durability::TransientLocal, 1,
                                    std::chrono::milliseconds(0)};
// Service health: latest value per process, with a liveliness lease so a dead process is seen within 2 s.
inline constexpr QosSpec kHealthQos{"health", Reliability::Reliable, Durability::TransientLocal, 1,
                                    std::chrono::milliseconds(1000)};
// Events: an ordered log; a late joiner gets the most recent ones.
inline constexpr QosSpec kEventQos{"event", Reliability::Reliable, Durability::TransientLocal, 100,
                                   std::chrono::milliseconds(0)};

// Documents of up to megabytes (an AeroDB's content): the latest per key to every joiner, sent in fragments.
inline constexpr QosSpec kDocumentQos{"document", Reliability::Reliable, Durability::TransientLocal, 1,
                                      std::chrono::milliseconds(0), true};

eprosima::fastdds::dds::DataWriterQos writer_qos(const QosSpec& spec, bool keyed);
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosSpec& spec, bool keyed);

}  // namespace vdt::bus
