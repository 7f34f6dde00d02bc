// cyclone_observer: a reader (or, with --publish, a writer) of one AAM-VDT topic built on Eclipse Cyclone DDS
// instead of Fast DDS, to show that another vendor reads and writes our bus. Prints one JSON line per event.
// Exit code: 0 done, 1 bad arguments or a DDS error, 2 timeout before the samples or the match arrived.
#include <dds/dds.h>
#include <signal.h>
#include <vdt_cyclone/loopback_config.hpp>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "command_from_json.hpp"
#include "cyclone_types.hpp"
#include "observer_error.hpp"
#include "observer_options.hpp"

namespace vdt::cyclone {
namespace {

using Clock = std::chrono::steady_clock;

// One Cyclone entity; deleting it deletes what it contains.
class Entity {
 public:
  Entity(dds_entity_t handle, const std::string& what) : handle_(handle) {
    if (handle_ < 0) throw ObserverError("cannot create " + what + ": " + dds_strretcode(handle_));
  }
  ~Entity() { dds_delete(handle_); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_;
};

void check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw ObserverError(what + ": " + dds_strretcode(rc));
}

void emit(const Json& line) {
  // Bytes on the wire need not be UTF-8; replace rather than lose the line.
  std::cout << line.dump(-1, ' ', false, Json::error_handler_t::replace) << std::endl;
}

dds_duration_t remaining(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()).count();
  return left > 0 ? left : 0;
}

using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

// The catalog's QoS as far as matching and delivery go: reliable, the durability asked for, keep-last depth.
QosPtr make_qos(const ObserverOptions& o) {
  QosPtr qos(dds_create_qos(), &dds_delete_qos);
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos.get(),
                      o.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, o.depth);
  return qos;
}

// Where the configuration came from: the CYCLONEDDS_URI environment variable, or the built-in loopback.xml.
const char* configuration_source() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri && *uri ? "CYCLONEDDS_URI" : "built-in";
}

Json header(const char* event, const ObserverOptions& o, const TypeEntry& type) {
  return Json{{"event", event},
              {"domain", o.domain},
              {"topic", o.topic},
              {"type", type.descriptor->m_typename},
              {"config", configuration_source()}};
}

int observe(const ObserverOptions& o, const TypeEntry& type, dds_entity_t participant, dds_entity_t topic) {
  const auto qos = make_qos(o);
  Entity reader(dds_create_reader(participant, topic, qos.get(), nullptr), "a reader on " + o.topic);
  check(dds_set_status_mask(reader.get(), DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_DATA_AVAILABLE_STATUS),
        "status mask of the reader");
  Entity waitset(dds_create_waitset(participant), "a waitset");
  check(dds_waitset_attach(waitset.get(), reader.get(), 0), "attaching the reader to the waitset");
  emit(header("ready", o, type));

  const auto deadline = Clock::now() + o.timeout;
  uint32_t taken = 0;
  uint32_t matched = 0;
  constexpr size_t kBatch = 16;
  while (o.count == 0 || taken < o.count) {
    const auto left = remaining(deadline);
    if (left == 0) break;
    check(dds_waitset_wait(waitset.get(), nullptr, 0, left), "waiting on the reader");
    dds_subscription_matched_status_t status;
    check(dds_get_subscription_matched_status(reader.get(), &status), "subscription matched status");
    if (status.current_count != matched) {
      matched = status.current_count;
      emit(Json{{"event", "subscription_matched"}, {"writers", matched}});
    }
    for (;;) {
      std::vector<void*> samples(kBatch, nullptr);  // null entries: Cyclone lends its own buffers
      dds_sample_info_t infos[kBatch];
      const int n = dds_take(reader.get(), samples.data(), infos, kBatch, kBatch);
      check(n, "taking samples");
      if (n == 0) break;
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          emit(Json{{"event", "sample"},
                    {"topic", o.topic},
                    {"data", type.to_json(samples[static_cast<size_t>(i)])}});
          ++taken;
        } else {
          emit(Json{
              {"event", "instance"},
              {"state", infos[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? "disposed" : "no_writers"}});
        }
      }
      check(dds_return_loan(reader.get(), samples.data(), n), "returning the loan");
    }
  }
  if (o.count != 0 && taken < o.count) {
    emit(Json{{"event", "timeout"}, {"samples", taken}, {"wanted", o.count}, {"writers", matched}});
    return 2;
  }
  emit(Json{{"event", "done"}, {"samples", taken}});
  return 0;
}

bool wait_for_go_signal(Clock::time_point deadline) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR1);
  const auto left = remaining(deadline);
  timespec ts{static_cast<time_t>(left / 1000000000), static_cast<long>(left % 1000000000)};
  return sigtimedwait(&set, nullptr, &ts) == SIGUSR1;
}

int publish(const ObserverOptions& o, const TypeEntry& type, dds_entity_t participant, dds_entity_t topic) {
  if (type.name != "OperatorCommand") throw ObserverError("--publish: only OperatorCommand can be published");
  Json document;
  try {
    document = Json::parse(*o.publish);
  } catch (const Json::parse_error& e) {
    throw ObserverError(std::string("--publish: not a JSON document: ") + e.what());
  }
  const OwnedCommand command(document);

  const auto qos = make_qos(o);
  Entity writer(dds_create_writer(participant, topic, qos.get(), nullptr), "a writer on " + o.topic);
  check(dds_set_status_mask(writer.get(), DDS_PUBLICATION_MATCHED_STATUS), "status mask of the writer");
  Entity waitset(dds_create_waitset(participant), "a waitset");
  check(dds_waitset_attach(waitset.get(), writer.get(), 0), "attaching the writer to the waitset");
  emit(header("ready", o, type));

  // Writing before a reader has matched would lose a volatile sample: wait for one.
  const auto deadline = Clock::now() + o.timeout;
  dds_publication_matched_status_t status{};
  while (status.current_count == 0) {
    const auto left = remaining(deadline);
    if (left == 0) {
      emit(Json{{"event", "timeout"}, {"readers", 0}});
      return 2;
    }
    check(dds_waitset_wait(waitset.get(), nullptr, 0, left), "waiting for a reader");
    check(dds_get_publication_matched_status(writer.get(), &status), "publication matched status");
  }
  emit(Json{{"event", "publication_matched"}, {"readers", status.current_count}});

  // A match seen here may not yet be seen by the reader; the test says when both sides agree.
  if (o.wait_signal && !wait_for_go_signal(deadline)) {
    emit(Json{{"event", "timeout"}, {"waiting_for", "SIGUSR1"}});
    return 2;
  }
  // A volatile reader may still drop the very first sample after a match (its writer proxy is set up by the
  // first HEARTBEAT, and a DATA before it can be acknowledged as irrelevant): more than one copy rides that out.
  for (uint32_t copy = 0; copy < o.count; ++copy) {
    if (copy > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    check(dds_write(writer.get(), &command.sample()), "writing the sample");
    const dds_return_t acked = dds_wait_for_acks(writer.get(), remaining(deadline));
    if (acked == DDS_RETCODE_TIMEOUT) {
      emit(Json{{"event", "timeout"}, {"waiting_for", "acknowledgements"}});
      return 2;
    }
    check(acked, "waiting for acknowledgements");
    emit(Json{{"event", "written"}, {"topic", o.topic}, {"data", type.to_json(&command.sample())}});
  }
  emit(Json{{"event", "done"}, {"samples", o.count}});
  return 0;
}

int run(const ObserverOptions& o) {
  const TypeEntry& type = find_type(o.type);
  std::optional<Entity> domain;
  if (std::string_view(configuration_source()) == "built-in")
    domain.emplace(
        dds_create_domain(o.domain, kLoopbackConfig),
        "Cyclone domain " + std::to_string(o.domain) + " with the built-in loopback configuration");
  Entity participant(dds_create_participant(o.domain, nullptr, nullptr),
                     "a participant on domain " + std::to_string(o.domain));
  Entity topic(dds_create_topic(participant.get(), type.descriptor, o.topic.c_str(), nullptr, nullptr),
               "topic " + o.topic + " of type " + type.descriptor->m_typename);
  return o.publish ? publish(o, type, participant.get(), topic.get())
                   : observe(o, type, participant.get(), topic.get());
}

}  // namespace
}  // namespace vdt::cyclone

int main(int argc, char** argv) {
  // Blocked before Cyclone starts its threads, so that only sigtimedwait takes the go signal.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  try {
    return vdt::cyclone::run(vdt::cyclone::parse_options(std::vector<std::string>(argv + 1, argv + argc)));
  } catch (const std::exception& e) {
    std::cerr << "cyclone_observer: " << e.what() << std::endl;
    return 1;
  }
}
