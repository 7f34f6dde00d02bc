// One-way latency of a VehicleState between two processes through the bus library (vdt::bus::Writer/Reader),
// beside a plain Fast DDS DataWriter/DataReader of the same type, participant profile and QoS, measured in the
// same run. Ping-pong: this process pings, a child process (this program with --pong) echoes; one way =
// round trip / 2. The two paths alternate in batches so that machine noise falls on both alike.
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "vdt/app/stop_signal.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"

extern char** environ;

namespace {
namespace dds = eprosima::fastdds::dds;
namespace bus = vdt::bus;
namespace msg = vdt::msg;
using Clock = std::chrono::steady_clock;

constexpr bus::Topic<msg::VehicleState> kPingWrapped{"bench/ping_wrapped", bus::kStreamQos, ""};
constexpr bus::Topic<msg::VehicleState> kPongWrapped{"bench/pong_wrapped", bus::kStreamQos, ""};
constexpr const char* kPingPlain = "bench/ping_plain";
constexpr const char* kPongPlain = "bench/pong_plain";

bus::ParticipantOptions options(const char* name, int domain) {
  bus::ParticipantOptions o;
  o.name = name;
  o.domain_id = domain;
  return o;
}

// A plain Fast DDS endpoint pair on the participant of the bus library (same profile), with the same QoS.
class PlainPair : public dds::DataReaderListener {
 public:
  PlainPair(bus::Participant& p, const char* out_topic, const char* in_topic,
            std::function<void(msg::VehicleState&)> on_sample)
      : participant_(p), on_sample_(std::move(on_sample)) {
    dds::TypeSupport type(new msg::VehicleStatePubSubType());
    type.register_type(&p.dds());
    out_ = p.dds().create_topic(out_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    in_ = p.dds().create_topic(in_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    writer_ = p.publisher().create_datawriter(out_, bus::writer_qos(bus::kStreamQos, true));
    reader_ = p.subscriber().create_datareader(in_, bus::reader_qos(bus::kStreamQos, true), this);
  }
  ~PlainPair() override {
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
    participant_.publisher().delete_datawriter(writer_);
    participant_.dds().delete_topic(in_);
    participant_.dds().delete_topic(out_);
  }
  void write(msg::VehicleState& s) { writer_->write(&s); }
  bool matched() {
    dds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return st.current_count > 0;
  }
  void on_data_available(dds::DataReader* r) override {
    dds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) on_sample_(sample_);
  }

 private:
  bus::Participant& participant_;
  std::function<void(msg::VehicleState&)> on_sample_;
  dds::Topic* out_ = nullptr;
  dds::Topic* in_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  msg::VehicleState sample_;
};

int run_pong(int domain) {
  vdt::app::StopSignal stop;
  bus::Participant p(options("bench-pong", domain));
  bus::Writer<msg::VehicleState> wrapped_out(p, kPongWrapped);
  bus::Reader<msg::VehicleState> wrapped_in(p, kPingWrapped,
                                            [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                              if (m.valid_data) wrapped_out.write(s);
                                            });
  std::unique_ptr<PlainPair> plain;
  plain = std::make_unique<PlainPair>(p, kPongPlain, kPingPlain, [&](msg::VehicleState& s) { plain->write(s); });
  while (!stop.wait_for(std::chrono::milliseconds(100))) {
  }
  return 0;
}

struct Waiter {
  std::mutex m;
  std::condition_variable cv;
  uint32_t last = UINT32_MAX;
  void arrived(uint32_t seq) {
    {
      std::lock_guard l(m);
      last = seq;
    }
    cv.notify_one();
  }
  bool wait(uint32_t seq) {
    std::unique_lock l(m);
    return cv.wait_for(l, std::chrono::seconds(2), [&] { return last == seq; });
  }
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("VDT_DOMAIN_ID");
  const int domain = env ? std::atoi(env) : 90;
  if (argc > 1 && std::strcmp(argv[1], "--pong") == 0) return run_pong(domain);
  int rounds = 10, per_round = 500;
  if (argc > 1) per_round = std::max(10, std::atoi(argv[1]));

  std::string dom = "VDT_DOMAIN_ID=" + std::to_string(domain);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "VDT_DOMAIN_ID=", 14) != 0) envp.push_back(*e);
  envp.push_back(dom.data());
  envp.push_back(nullptr);
  char pong_flag[] = "--pong";
  char* child_argv[] = {argv[0], pong_flag, nullptr};
  pid_t child = -1;
  if (posix_spawn(&child, "/proc/self/exe", nullptr, nullptr, child_argv, envp.data()) != 0) {
    std::perror("posix_spawn");
    return 1;
  }

  int rc = 0;
  {
    bus::Participant p(options("bench-ping", domain));
    Waiter wrapped_wait, plain_wait;
    bus::Writer<msg::VehicleState> wrapped_out(p, kPingWrapped);
    bus::Reader<msg::VehicleState> wrapped_in(p, kPongWrapped,
                                              [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
                                                if (m.valid_data) wrapped_wait.arrived(s.sequence_number());
                                              });
    PlainPair plain(p, kPingPlain, kPongPlain, [&](msg::VehicleState& s) { plain_wait.arrived(s.sequence_number()); });
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    while ((!wrapped_out.wait_for_readers(1, std::chrono::milliseconds(10)) || !plain.matched() ||
            !wrapped_in.wait_for_writers(1, std::chrono::milliseconds(10))) &&
           Clock::now() < deadline) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the pong side match both ways

    msg::VehicleState s;
    s.vehicle_id("kp2-bench");
    std::vector<double> wrapped_us, plain_us;
    uint32_t seq = 0, timeouts = 0;
    auto ping = [&](bool wrapped, bool record) {
      s.sequence_number(++seq);
      const auto t0 = Clock::now();
      if (wrapped)
        wrapped_out.write(s);
      else
        plain.write(s);
      const bool ok = wrapped ? wrapped_wait.wait(seq) : plain_wait.wait(seq);
      const double one_way_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2.0;
      if (!ok) ++timeouts;
      if (record && ok) (wrapped ? wrapped_us : plain_us).push_back(one_way_us);
    };
    for (int i = 0; i < 200; ++i) {
      ping(true, false);
      ping(false, false);
    }
    for (int r = 0; r < rounds; ++r) {
      const bool wrapped_first = r % 2 == 0;
      for (int i = 0; i < per_round; ++i) ping(wrapped_first, true);
      for (int i = 0; i < per_round; ++i) ping(!wrapped_first, true);
    }
    if (wrapped_us.empty() || plain_us.empty()) {
      std::fprintf(stderr, "bench_bus_latency: no round trips completed (timeouts %u)\n", timeouts);
      rc = 1;
    } else {
      const double w50 = percentile(wrapped_us, 0.5), w99 = percentile(wrapped_us, 0.99);
      const double p50 = percentile(plain_us, 0.5), p99 = percentile(plain_us, 0.99);
      std::printf("VehicleState one-way latency between two processes (%zu samples each, %u timeouts)\n",
                  wrapped_us.size(), timeouts);
      std::printf("  %-28s p50 %8.1f us   p99 %8.1f us\n", "plain Fast DDS (baseline)", p50, p99);
      std::printf("  %-28s p50 %8.1f us   p99 %8.1f us\n", "vdt::bus wrappers", w50, w99);
      std::printf("  ratio wrappers/plain         p50 %8.3f      p99 %8.3f   (target <= 1.10)\n", w50 / p50,
                  w99 / p99);
    }
  }
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  return rc;
}
