#include "vdt/bus/qos.hpp"

#include <algorithm>
#include <limits>

namespace vdt::bus {
namespace dds = eprosima::fastdds::dds;
namespace {

// 0 s + 100 ms; Duration_t's nanosec must stay below 1e9 (a larger one makes the writer spin).
const eprosima::fastrtps::Duration_t kHeartbeatPeriod{0, 100000000U};

template <class Qos>
void apply_common(Qos& qos, const QosSpec& spec, bool keyed) {
  qos.reliability().kind =
      spec.reliability == Reliability::Reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      spec.durability == Durability::TransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  // KEEP_ALL is bounded by the same per-instance limit as KEEP_LAST's depth (Fast DDS refuses a reader whose
  // max_samples is below max_instances x max_samples_per_instance); memory is allocated as it is used.
  qos.history().kind = spec.keep_all ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = spec.depth;
  auto& limits = qos.resource_limits();
  limits.max_samples_per_instance = spec.depth;
  limits.max_instances = keyed ? (spec.large_samples ? 64 : kMaxInstances) : 1;
  limits.max_samples = static_cast<int32_t>(
      std::min<int64_t>(int64_t{limits.max_instances} * spec.depth, std::numeric_limits<int32_t>::max()));
  limits.allocated_samples = std::min(limits.max_samples, 256);
  if (spec.liveliness_lease.count() > 0) {
    qos.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    const double lease_s = static_cast<double>(spec.liveliness_lease.count()) / 1000.0;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(lease_s);
    // Assert three times per lease so that one lost announcement does not end a live writer.
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(lease_s / 3.0);
  }
  if (spec.large_samples) qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
}

}  // namespace

dds::DataWriterQos writer_qos(const QosSpec& spec, bool keyed) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  apply_common(qos, spec, keyed);
  // Synchronous publication keeps latency low on this host; large samples would need asynchronous mode.
  qos.publish_mode().kind = spec.large_samples ? dds::ASYNCHRONOUS_PUBLISH_MODE : dds::SYNCHRONOUS_PUBLISH_MODE;
  // Every reliable writer announces what it holds (RTPS HEARTBEAT, which is when a reader asks for what it
  // missed) every 100 ms instead of Fast DDS's 3 s: on a lossy link a lost command otherwise waits up to 3 s,
  // or is gone from the keep-last history before anyone asks (docs/DEPLOYMENT.md "QoS under loss").
  if (spec.reliability == Reliability::Reliable) qos.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
  // A keep-all writer whose history is full waits for the readers' acknowledgments before write() gives up
  // (Fast DDS waits 100 ms by default, too short for a reader that is draining a burst).
  if (spec.keep_all) qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5, 0);
  return qos;
}

dds::DataReaderQos reader_qos(const QosSpec& spec, bool keyed) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  apply_common(qos, spec, keyed);
  return qos;
}

}  // namespace vdt::bus
