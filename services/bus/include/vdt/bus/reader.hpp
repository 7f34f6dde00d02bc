// A typed DDS reader on a catalog topic. Samples are handed to a callback on Fast DDS's listener thread as
// they arrive; lost and rejected samples are counted, never silently dropped.
#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vdt/bus/participant.hpp"
#include "vdt/bus/qos.hpp"
#include "vdt/bus/topics.hpp"

namespace vdt::bus {

enum class InstanceState { Alive, Disposed, NoWriters };

// What the bus knows of a sample besides its data.
struct SampleMeta {
  int64_t source_stamp_ns = 0;     // when the writer wrote it (its clock)
  int64_t reception_stamp_ns = 0;  // when this reader got it (this host's clock)
  uint64_t publisher_id = 0;       // identifies the writer, stable while it lives
  InstanceState instance_state = InstanceState::Alive;
  bool valid_data = true;          // false: only the key is meaningful (a disposal or a lost writer)
};

struct ReaderStats {
  uint64_t received = 0;
  uint64_t lost = 0;      // gaps the middleware saw (e.g. a best-effort sample that never came)
  uint64_t rejected = 0;  // refused for lack of resources: a sizing error
  size_t matched_writers = 0;
};

// Called when a writer's liveliness is lost: the process behind it is dead or cut off.
using WriterLostCallback = std::function<void(uint64_t publisher_id)>;

uint64_t publisher_id_of(const eprosima::fastdds::dds::InstanceHandle_t& handle);
int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t);

// The untyped part of every reader: the DataReader, its listener and its counts. A reader may carry a vehicle
// filter (FilteredReader, filtered_reader.hpp): then it reads through a ContentFilteredTopic of its topic.
class ReaderBase {
 public:
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  ReaderStats stats() const;
  bool wait_for_writers(size_t n, std::chrono::milliseconds timeout) const;
  const std::string& topic_name() const { return topic_name_; }
  // The vehicles a filtered reader receives; empty for a reader of the whole topic.
  const std::vector<std::string>& vehicles() const { return vehicles_; }

 protected:
  // vehicle_filter: none for the whole topic; else the vehicle ids to receive (BusError naming the topic when
  // the list is empty or an id is not 1 to 32 characters).
  ReaderBase(Participant& participant, eprosima::fastdds::dds::Topic& topic, const QosSpec& qos, bool keyed,
             std::optional<std::vector<std::string>> vehicle_filter = std::nullopt);
  virtual ~ReaderBase();
  // Starts delivery; called by the typed reader once its callbacks are set.
  void start(WriterLostCallback on_writer_lost);
  // Deletes the DataReader (and its filtered topic), waiting for a callback in progress; idempotent.
  void close();
  virtual void drain(eprosima::fastdds::dds::DataReader& reader) = 0;

  // Takes every sample waiting in reader and hands each to on_sample with what the bus knows of it.
  template <class T, class Callback>
  void take_all(eprosima::fastdds::dds::DataReader& reader, T& sample, const Callback& on_sample) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader.take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      const SampleMeta meta = meta_of(info);
      if (info.valid_data) received_.fetch_add(1, std::memory_order_relaxed);
      on_sample(sample, meta);
    }
  }

 private:
  static SampleMeta meta_of(const eprosima::fastdds::dds::SampleInfo& info);

  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(ReaderBase& o) : owner(o) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { owner.drain(*reader); }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      owner.matched_.store(static_cast<size_t>(s.current_count));
    }
    void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                        const eprosima::fastdds::dds::SampleLostStatus& s) override {
      owner.lost_.store(static_cast<uint64_t>(s.total_count));
    }
    void on_sample_rejected(eprosima::fastdds::dds::DataReader*,
                            const eprosima::fastdds::dds::SampleRejectedStatus& s) override {
      owner.rejected_.store(static_cast<uint64_t>(s.total_count));
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
      if (s.not_alive_count_change > 0 && owner.on_writer_lost_)
        owner.on_writer_lost_(publisher_id_of(s.last_publication_handle));
    }
    ReaderBase& owner;
  };

  Participant& participant_;
  eprosima::fastdds::dds::Topic& topic_;
  std::string topic_name_;
  std::vector<std::string> vehicles_;
  bool filtered_ = false;
  eprosima::fastdds::dds::DataReaderQos qos_;
  Listener listener_{*this};
  WriterLostCallback on_writer_lost_;
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_topic_ = nullptr;  // deleted through the participant
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;                    // deleted through the subscriber
  std::atomic<uint64_t> received_{0}, lost_{0}, rejected_{0};
  std::atomic<size_t> matched_{0};
};

template <class T>
class Reader final : public ReaderBase {
 public:
  using Callback = std::function<void(const T&, const SampleMeta&)>;

  Reader(Participant& participant, const Topic<T>& topic, Callback on_sample,
         WriterLostCallback on_writer_lost = {})
      : ReaderBase(participant, participant.topic<T>(topic.name), topic.qos, is_keyed<T>()),
        on_sample_(std::move(on_sample)) {
    start(std::move(on_writer_lost));
  }
  // The DataReader goes before this object's members, so no callback can run on a half-destroyed reader.
  ~Reader() override { close(); }

 private:
  void drain(eprosima::fastdds::dds::DataReader& reader) override { take_all(reader, sample_, on_sample_); }

  Callback on_sample_;
  T sample_;  // reused: no allocation per sample for fixed-size types
};

}  // namespace vdt::bus
