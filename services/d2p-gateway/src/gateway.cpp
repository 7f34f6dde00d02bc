#include "vdt/d2p_gateway/gateway.hpp"

#include <poll.h>

#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "messages.hpp"
#include "vdt/app/pacer.hpp"
#include "vdt/app/realtime.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/mavlink/key_file.hpp"
#include "vdt/mavlink_router/error.hpp"
#include "vdt/mavlink_router/udp_link.hpp"

namespace vdt::d2p_gateway {
namespace {

using d2p::EngagementState;
using Steady = std::chrono::steady_clock;

d2p::Instant clock_now() {
  return {Steady::now(), std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count()};
}

// At most one signing.rejected event per vehicle this often: a stranger's flood must not flood the bus.
constexpr auto kSigningEventPeriod = std::chrono::seconds(10);

struct EventRecord {
  d2p::EventSeverity severity;
  std::string code;
  std::string text;
};

// The aircraft's link: a client of its address. With allow_remote, a reply from another of the aircraft's
// addresses on the same port is accepted too.
mavlink_router::UdpLink aircraft_link(const VehicleEndpoint& e, const GatewayConfig& config) {
  mavlink_router::EndpointConfig c;
  c.name = e.vehicle_id;
  c.mode = mavlink_router::EndpointMode::client;
  c.address = e.aircraft;
  c.allow_remote = config.allow_remote;
  c.client_match_port_only = config.allow_remote;
  return mavlink_router::UdpLink(std::move(c));
}

}  // namespace

struct Gateway::Impl {
  struct Channel {
    Channel(const VehicleEndpoint& e, const GatewayConfig& config, const std::optional<mavlink::SigningKey>& key,
            const d2p::Instant& start)
        : endpoint(e),
          endpoint_text("udp:" + mavlink_router::to_string(e.aircraft)),
          link(aircraft_link(e, config)),
          bridge(config.bridge_for(e), start,
                 key ? std::optional<mavlink::Signer>(mavlink::Signer(*key, 0)) : std::nullopt,
                 key ? std::optional<mavlink::SignatureVerifier>(mavlink::SignatureVerifier(*key)) : std::nullopt) {}

    VehicleEndpoint endpoint;
    std::string endpoint_text;
    // Sent on under `mutex` (stream and receive threads); received on by the receive thread alone.
    mavlink_router::UdpLink link;
    std::mutex mutex;
    d2p::Bridge bridge;
    std::uint32_t physical_sequence = 0;
    std::uint32_t reanchor_sequence = 0;
    // LinkStatus on change: the fields an operator reacts to.
    std::tuple<EngagementState, bool, bool, std::uint32_t> last_key{EngagementState::disengaged, false, false, 0};
    bool published_once = false;
    Steady::time_point next_status{};
    std::uint64_t signing_rejections_reported = 0;  // by the last signing.rejected event
    Steady::time_point next_signing_event{};
    // twin_arrival, guarded by Impl::arrivals_mutex: the newest sample not yet handed to the bridge.
    std::optional<d2p::TwinSample> arrived;
    bool arrived_due = false;  // it arrived inside its slot's window (else it is the newest state, never sent)
    // twin_arrival: the bridge's arrival_window_opens() (steady ns; max: none), for the listener to tell
    // whether a sample is due without taking the bridge's lock.
    std::atomic<std::int64_t> window_opens_ns{std::numeric_limits<std::int64_t>::max()};
  };

  // Everything a bridge call asks for; the datagrams leave at once, the bus records after the lock is released.
  struct Output final : d2p::BridgeOutput {
    Output(Impl& i, Channel& c) : impl(i), ch(c) {}
    void send(const mavlink::Frame& frame) override {
      if (ch.link.send(frame) != mavlink_router::SendOutcome::sent)
        impl.send_failures.fetch_add(1, std::memory_order_relaxed);
    }
    void setpoint_sent(const d2p::Setpoint& sp, std::uint32_t sequence, const d2p::Instant& at) override {
      setpoints.push_back(control_setpoint(ch.endpoint.vehicle_id, sp, sequence, at.wall_ns));
    }
    void aircraft_state(const d2p::AircraftState& s) override { physical = s; }
    void reanchor(const d2p::AircraftState& s) override { reanchors.push_back(s); }
    void event(d2p::EventSeverity severity, const std::string& code, const std::string& text) override {
      events.push_back({severity, code, text});
    }

    // Called without the channel lock held.
    void publish() {
      for (const auto& c : setpoints) impl.setpoint_writer.write(c);
      if (physical) {
        impl.physical_writer.write(vehicle_state(ch.endpoint.vehicle_id, *physical, physical_sequence, msg::STATE_SOURCE_PHYSICAL));
      }
      for (const auto& a : reanchors) {
        impl.reanchor_writer.write(vehicle_state(ch.endpoint.vehicle_id, a, reanchor_sequence++, msg::STATE_SOURCE_PHYSICAL));
      }
      for (const auto& e : events) {
        impl.hooks.log(ch.endpoint.vehicle_id + " " + e.code + ": " + e.text);
        impl.hooks.event(e.severity, e.code, e.text, ch.endpoint.vehicle_id);
      }
    }

    Impl& impl;
    Channel& ch;
    std::vector<msg::ControlSetpoint> setpoints;
    std::optional<d2p::AircraftState> physical;
    std::uint32_t physical_sequence = 0;
    std::vector<d2p::AircraftState> reanchors;
    std::uint32_t reanchor_sequence = 0;
    std::vector<EventRecord> events;
  };

  // Runs f(bridge, out) under the channel's lock, then publishes what it produced.
  template <class F>
  void with(Channel& ch, F&& f) {
    Output out = run_locked(ch, std::forward<F>(f));
    out.publish();
  }

  // f(bridge, out) under the channel's lock: the datagrams have left when it returns, the bus records wait in
  // the Output for publish(). Many vehicles at once publish after all their datagrams are out.
  template <class F>
  Output run_locked(Channel& ch, F&& f) {
    Output out(*this, ch);
    {
      std::lock_guard lock(ch.mutex);
      f(ch.bridge, out);
      if (hand_over_arrivals) {
        const auto w = ch.bridge.arrival_window_opens();
        ch.window_opens_ns.store(w ? w->time_since_epoch().count() : std::numeric_limits<std::int64_t>::max(),
                                 std::memory_order_relaxed);
      }
      if (out.physical) out.physical_sequence = ch.physical_sequence++;
      if (!out.reanchors.empty()) {
        out.reanchor_sequence = ch.reanchor_sequence;
        ch.reanchor_sequence += static_cast<std::uint32_t>(out.reanchors.size());
      }
    }
    return out;
  }

  Impl(bus::Participant& p, GatewayConfig cfg, GatewayHooks hk)
      : config(std::move(cfg)),
        hooks(std::move(hk)),
        physical_writer(p, bus::topics::physical_state),
        reanchor_writer(p, bus::topics::twin_reanchor),
        setpoint_writer(p, bus::topics::control_setpoint),
        status_writer(p, bus::topics::link_status) {
    for (const auto& v : config.vehicles) {
      channels.push_back(std::make_unique<Channel>(v, config, key_for(v), start));
      index.emplace(v.vehicle_id, channels.back().get());
    }
    twin_reader.emplace(p, bus::topics::twin_state, [this](const msg::VehicleState& s, const bus::SampleMeta& m) {
      // Fast DDS 2.9 has no setting for its receive threads' policy (2.10's ThreadSettings), so the thread that
      // hands twin samples over asks for the stream's policy itself, once: a due sample then reaches the stream
      // thread without waiting for a CFS slot on a busy core.
      app::enter_realtime_once(config.realtime_priority);
      if (!m.valid_data || s.source() != msg::STATE_SOURCE_TWIN) return;
      const auto it = index.find(std::string(s.vehicle_id().c_str()));
      if (it == index.end()) return;
      const d2p::TwinSample t = twin_sample(s);
      if (!hand_over_arrivals) {
        with(*it->second, [&](d2p::Bridge& b, Output& out) { b.on_twin_state(t, clock_now(), out); });
        return;
      }
      // Only a sample that falls due wakes the stream thread; the others wait for it (or for the tick).
      const bool due = Steady::now().time_since_epoch().count() >= it->second->window_opens_ns.load(std::memory_order_relaxed);
      {
        std::lock_guard lock(arrivals_mutex);
        if (!it->second->arrived) arrivals.push_back(it->second);
        it->second->arrived = t;  // a newer sample replaces one not yet handed over: the bridge wants the newest
        it->second->arrived_due = due;
        due_arrival = due_arrival || due;
      }
      if (due) arrivals_cv.notify_one();
    });
    command_reader.emplace(p, bus::topics::engagement_command, [this](const msg::EngagementCommand& c, const bus::SampleMeta& m) {
      if (!m.valid_data) return;
      const auto it = index.find(std::string(c.vehicle_id().c_str()));
      if (it == index.end()) return;
      const d2p::EngagementRequest r = c.action() == msg::ENGAGEMENT_ACTION_ENGAGE ? d2p::EngagementRequest::engage
                                       : c.action() == msg::ENGAGEMENT_ACTION_DISENGAGE_LAND
                                           ? d2p::EngagementRequest::disengage_land
                                           : d2p::EngagementRequest::disengage_hold;
      hooks.log(it->first + " engagement command " + std::to_string(static_cast<int>(c.action())) + " from " +
                std::string(c.operator_id().c_str()));
      with(*it->second, [&](d2p::Bridge& b, Output& out) { b.on_request(r, clock_now(), out); });
    });
    health_reader.emplace(
        p, bus::topics::service_health,
        [this](const msg::ServiceHealth& h, const bus::SampleMeta& m) { on_health(h, m); },
        [this](std::uint64_t publisher) { on_health_lost(publisher, "writer lost (process dead or cut off)"); });
  }

  void on_health(const msg::ServiceHealth& h, const bus::SampleMeta& m) {
    if (!m.valid_data) {
      // Disposed (a clean stop) or no writers left: the twin is gone either way.
      on_health_lost(m.publisher_id, "stopped");
      return;
    }
    if (std::string(h.service().c_str()) != config.twin_service) return;
    {
      std::lock_guard lock(health_mutex);
      auto& e = twin_instances[m.publisher_id];
      // DEGRADED is a twin service that runs with some twins behind their grid (flight-dynamics names them):
      // each of those is held by its own state age (stale_threshold_s), not the whole fleet by one late twin.
      const bool degraded = h.state() == msg::SERVICE_STATE_DEGRADED;
      if (degraded && !e.degraded)
        hooks.log(config.twin_service + " DEGRADED (" + std::string(h.detail().c_str()) +
                  "): each vehicle goes on while its own twin state is fresh");
      e.degraded = degraded;
      e.running = h.state() == msg::SERVICE_STATE_RUNNING || degraded;
      e.detail = std::string(h.instance_id().c_str()) + " state " + std::to_string(static_cast<int>(h.state())) +
                 (std::string(h.detail().c_str()).empty() ? "" : ": " + std::string(h.detail().c_str()));
    }
    apply_health({});
  }

  void on_health_lost(std::uint64_t publisher, const std::string& why) {
    std::string lost;
    {
      std::lock_guard lock(health_mutex);
      if (twin_instances.erase(publisher) == 0) return;  // not a twin's health
      lost = config.twin_service + " " + why;
    }
    apply_health(lost);
  }

  // The twin is healthy while every known instance of it runs (RUNNING or DEGRADED). A lost instance stops the flow
  // first, even if another remains, because it may have been the one flying this vehicle; the remaining ones
  // then count for a later explicit ENGAGE.
  void apply_health(const std::string& lost) {
    bool healthy = true;
    std::string detail;
    {
      std::lock_guard lock(health_mutex);
      if (twin_instances.empty()) {
        healthy = false;
        detail = "no " + config.twin_service + " reports its health";
      }
      for (const auto& [id, e] : twin_instances) {
        if (!e.running) {
          healthy = false;
          detail = e.detail;
        }
      }
    }
    for (auto& ch : channels) {
      with(*ch, [&](d2p::Bridge& b, Output& out) {
        if (!lost.empty()) b.on_twin_health(false, lost, clock_now(), out);
        b.on_twin_health(healthy, detail, clock_now(), out);
      });
    }
  }

  void tick_all() {
    std::vector<Output> outs;
    outs.reserve(channels.size());
    for (auto& ch : channels) outs.push_back(run_locked(*ch, [&](d2p::Bridge& b, Output& out) { b.tick(clock_now(), out); }));
    for (auto& o : outs) o.publish();
    for (auto& ch : channels) publish_status(*ch, false);
  }

  // Until `deadline`: twin_arrival hands each arrived twin sample to its bridge as it comes (on this, the
  // stream thread, so that datagrams and bus writes never hold up Fast DDS's receive thread); the timer
  // trigger just sleeps.
  void wait_handing_over(Steady::time_point deadline, std::stop_token stop) {
    if (!hand_over_arrivals) {
      app::sleep_until(deadline);
      return;
    }
    while (!stop.stop_requested()) {
      {
        std::unique_lock lock(arrivals_mutex);
        if (!arrivals_cv.wait_until(lock, stop, deadline, [this] { return due_arrival; })) break;
        due_arrival = false;
      }
      hand_over();
    }
    hand_over();  // the tick that follows sees the newest states
  }

  // Every arrived twin sample to its bridge (which sends the ones that fall due).
  void hand_over() {
    struct Arrived {
      Channel* channel;
      d2p::TwinSample sample;
      bool due;
    };
    std::vector<Arrived> batch;
    {
      std::lock_guard lock(arrivals_mutex);
      for (Channel* c : arrivals) {
        batch.push_back({c, *c->arrived, c->arrived_due});
        c->arrived.reset();
      }
      arrivals.clear();
    }
    std::vector<Output> outs;
    outs.reserve(batch.size());
    for (const auto& a : batch) {
      // A sample that came before its slot's window opened is not the one that falls due, even if the window
      // has opened by now: sending it would send a state older than the next sample will be.
      outs.push_back(run_locked(*a.channel, [&](d2p::Bridge& b, Output& out) {
        if (a.due) {
          b.on_twin_state(a.sample, clock_now(), out);
        } else {
          b.note_twin_state(a.sample, clock_now());
        }
      }));
    }
    for (auto& o : outs) o.publish();
  }

  // The vehicle's own key file, else the gateway's (mode 600 enforced by read_key_file), else no signing.
  std::optional<mavlink::SigningKey> key_for(const VehicleEndpoint& v) const {
    const auto own = config.vehicle_key_files.find(v.vehicle_id);
    if (own != config.vehicle_key_files.end()) return mavlink::read_key_file(own->second);
    if (config.signing_key_file) return mavlink::read_key_file(*config.signing_key_file);
    return std::nullopt;
  }

  void publish_status(Channel& ch, bool force) {
    const d2p::Instant now = clock_now();
    std::optional<msg::LinkStatus> s;
    std::optional<std::string> signing_event;
    {
      std::lock_guard lock(ch.mutex);
      const mavlink::ParserStats& ps = ch.bridge.parser_stats();
      const std::uint64_t rejected = signing_rejections(ps);
      if (rejected > ch.signing_rejections_reported && now.steady >= ch.next_signing_event) {
        signing_event = signing_rejection_text(ps);
        ch.signing_rejections_reported = rejected;
        ch.next_signing_event = now.steady + kSigningEventPeriod;
      }
      const auto status_key = std::make_tuple(ch.bridge.engagement(), ch.bridge.report(now).link_up,
                                       ch.bridge.aircraft().armed, ch.bridge.aircraft().custom_mode);
      if (force || !ch.published_once || status_key != ch.last_key || now.steady >= ch.next_status) {
        s = link_status(ch.endpoint.vehicle_id, ch.endpoint_text, ch.bridge.report(now), now.wall_ns);
        set_signing(*s, ch.bridge.signing(), ps);
        ch.last_key = status_key;
        ch.published_once = true;
        ch.next_status = now.steady + std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / config.link_status_rate_hz));
      }
    }
    if (s) status_writer.write(*s);
    if (signing_event) {
      hooks.log(ch.endpoint.vehicle_id + " signing.rejected: " + *signing_event);
      hooks.event(d2p::EventSeverity::warning, "signing.rejected", *signing_event, ch.endpoint.vehicle_id);
    }
  }

  void receive_loop(std::stop_token stop) {
    std::vector<pollfd> fds;
    for (auto& ch : channels) fds.push_back({ch->link.fd(), POLLIN, 0});
    std::vector<std::uint8_t> buffer(65536);
    while (!stop.stop_requested()) {
      for (auto& f : fds) f.revents = 0;
      const int n = ::poll(fds.data(), fds.size(), 50);
      if (n <= 0) continue;
      for (std::size_t i = 0; i < fds.size(); ++i) {
        if ((fds[i].revents & POLLIN) == 0) continue;
        Channel& ch = *channels[i];
        // Only the aircraft's address counts (the link refuses anyone else): a stray sender must not feed
        // telemetry or ACKs.
        ch.link.drain(buffer, Steady::now(), [&](const mavlink_router::LinkDatagram& d) {
          with(ch, [&](d2p::Bridge& b, Output& out) { b.on_datagram(d.bytes, clock_now(), out); });
        });
      }
    }
  }

  GatewayConfig config;
  GatewayHooks hooks;
  // Every bridge's slot grid (start + k * period) and the stream thread's ticks share this origin.
  const d2p::Instant start = clock_now();
  // twin_arrival: the DDS listener only hands the newest sample over, the stream thread sends. Sending from
  // the listener itself (a datagram and a bus write per setpoint) held up Fast DDS's receive thread so that
  // at 100 vehicles the twin states aged past the stale threshold (docs/D2P_GATEWAY.md, measured).
  const bool hand_over_arrivals = config.bridge.setpoint_trigger == d2p::SetpointTrigger::twin_arrival;
  std::mutex arrivals_mutex;
  std::condition_variable_any arrivals_cv;
  std::vector<Channel*> arrivals;  // channels whose `arrived` holds a sample, in order of arrival
  bool due_arrival = false;        // one of them fell due: the stream thread hands them over now
  std::atomic<std::uint64_t> send_failures{0};
  std::atomic<std::uint64_t> ticks{0};
  std::atomic<std::uint64_t> overruns{0};
  bus::Writer<msg::VehicleState> physical_writer;
  bus::Writer<msg::VehicleState> reanchor_writer;
  bus::Writer<msg::ControlSetpoint> setpoint_writer;
  bus::Writer<msg::LinkStatus> status_writer;
  std::vector<std::unique_ptr<Channel>> channels;
  std::map<std::string, Channel*, std::less<>> index;
  struct Instance {
    bool running = false;  // RUNNING or DEGRADED
    bool degraded = false;
    std::string detail;
  };
  std::mutex health_mutex;
  std::map<std::uint64_t, Instance> twin_instances;
  // Readers last: destroyed first, so no callback runs on a half-destroyed gateway.
  std::optional<bus::Reader<msg::VehicleState>> twin_reader;
  std::optional<bus::Reader<msg::EngagementCommand>> command_reader;
  std::optional<bus::Reader<msg::ServiceHealth>> health_reader;
};

Gateway::Gateway(bus::Participant& participant, GatewayConfig config, GatewayHooks hooks)
    : impl_(std::make_unique<Impl>(participant, std::move(config), std::move(hooks))) {}

Gateway::~Gateway() = default;

std::string Gateway::local_endpoint(std::size_t i) const {
  return mavlink_router::to_string(impl_->channels.at(i)->link.local_address());
}

GatewayStats Gateway::stats() const {
  return {impl_->ticks.load(), impl_->overruns.load(), impl_->send_failures.load()};
}

void Gateway::run(std::stop_token stop, std::chrono::milliseconds drain) {
  Impl& im = *impl_;
  // This thread sends every setpoint (on the due twin sample's hand-over, or on its tick): at SCHED_FIFO the
  // hand-over wakes it at once, whatever else shares the cores.
  const std::string scheduling = app::enter_realtime(im.config.realtime_priority);
  im.hooks.log("setpoint stream: " + scheduling);
  if (im.config.realtime_priority > 0 && !app::is_realtime(scheduling))
    im.hooks.event(d2p::EventSeverity::warning, "d2p.not_realtime",
                   "realtime_priority " + std::to_string(im.config.realtime_priority) +
                       " was refused; the setpoint stream runs on the default policy", "");
  // The aircraft's telemetry shares the channels' locks with the stream: on the default policy, a receive
  // thread preempted while holding one would make the real-time stream wait for it.
  std::jthread receiver([&im](std::stop_token s) {
    app::enter_realtime(im.config.realtime_priority);
    im.receive_loop(s);
  });
  const d2p::Bridge& first = im.channels.front()->bridge;  // every bridge shares period and phase
  const auto period = first.stream_period();
  // Absolute deadlines start + phase + k * period, on the bridges' slot grid: a late tick does not shift the
  // ones after it. The twin_arrival trigger ticks `phase` after each slot's due time, when its fallback is due.
  const auto origin = im.start.steady + first.tick_phase();
  const auto elapsed = Steady::now() - origin;
  // After a stall (more than a period behind) the missed ticks are skipped, never burst: a burst of
  // setpoints would carry the same twin state several times within PX4's rate.
  app::PacerConfig pace;
  pace.period = period;
  pace.policy = app::OverrunPolicy::skip;
  pace.late_after = period;
  app::Pacer pacer(origin + (elapsed.count() <= 0 ? 0 : elapsed / period + 1) * period, pace);
  app::sleep_until(pacer.deadline());
  while (!stop.stop_requested()) {
    im.tick_all();
    pacer.advance(Steady::now());
    im.ticks.store(pacer.counts().ticks, std::memory_order_relaxed);
    im.overruns.store(pacer.counts().overruns, std::memory_order_relaxed);
    im.wait_handing_over(pacer.deadline(), stop);
  }

  // Let go of every aircraft that still follows its twin, with the configured action.
  const d2p::EngagementRequest action = im.config.disengage_action == d2p::DisengageAction::land
                                            ? d2p::EngagementRequest::disengage_land
                                            : d2p::EngagementRequest::disengage_hold;
  for (auto& ch : im.channels) {
    im.with(*ch, [&](d2p::Bridge& b, Impl::Output& out) {
      if (d2p::setpoints_flow(b.engagement())) b.on_request(action, clock_now(), out);
    });
  }
  const auto end = Steady::now() + drain;
  for (;;) {
    bool busy = false;
    for (auto& ch : im.channels) {
      std::lock_guard lock(ch->mutex);
      busy = busy || ch->bridge.engagement() == EngagementState::disengaging;
    }
    if (!busy || Steady::now() >= end) break;
    im.tick_all();
    pacer.advance(Steady::now());
    pacer.sleep();
  }
  for (auto& ch : im.channels) im.publish_status(*ch, true);
}

}  // namespace vdt::d2p_gateway
