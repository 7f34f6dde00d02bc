// When the bridge sends a setpoint (SetpointTrigger), on a fake clock with a 100 Hz twin and a 30 Hz stream,
// the tick at the phase the gateway uses: with twin_arrival every slot is served once, by the twin sample that
// falls due (carrying a state as old as its bus delay), the mean rate stays 30 Hz, a late, missing or bursty
// twin is covered by the timer fallback, a stalled process skips slots instead of bursting, a sample handed
// over late (note_twin_state) is never sent on arrival but feeds the fallback; the timer trigger on the same
// input sends states up to a twin period old.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "fake_aircraft.hpp"

namespace d2p = vdt::d2p;
using d2p::EngagementState;
using d2p::SetpointTrigger;
using d2p::testing::FakeAircraft;
using d2p::testing::RecordingOutput;
using namespace std::chrono_literals;
using std::chrono::nanoseconds;

namespace {

constexpr nanoseconds kTwinPeriod = 10ms;  // a 100 Hz twin
constexpr nanoseconds kPhase = 1234us;     // the twin's clock is not aligned with the stream's slots

// The arrival delay of twin sample i (stamped at t0 + kPhase + i * kTwinPeriod); nullopt: never arrives.
using DelayOf = std::function<std::optional<nanoseconds>(long i)>;

struct Sim {
  Sim(SetpointTrigger trigger, DelayOf delay_of) : delay(std::move(delay_of)) {
    cfg.setpoint_trigger = trigger;
    cfg.type_mask = d2p::masks::velocity_yaw;  // the shaper leaves the state as it is: stamps stay traceable
    cfg.auto_engage = true;
    cfg.require_twin_health = false;
    bridge.emplace(cfg, t0);
    period = bridge->stream_period();
  }

  // Runs the twin, the aircraft and the ticks in time order until `end` (from t0). Ticks (with the aircraft's
  // telemetry delivered first) fall at t0 + k * period + tick_phase(), except inside [stall_from, stall_to):
  // there the process stands still, and what fell due is handled at stall_to.
  void run(nanoseconds end) {
    struct Ev {
      nanoseconds at;
      int kind;  // 0 twin, 1 tick
      long index;
    };
    std::vector<Ev> evs;
    for (long i = 0; kPhase + i * kTwinPeriod < end; ++i) {
      if (auto d = delay(i)) evs.push_back({kPhase + i * kTwinPeriod + *d, 0, i});
    }
    for (long k = 1; k * period + bridge->tick_phase() < end; ++k) evs.push_back({k * period + bridge->tick_phase(), 1, k});
    bool stall_tick = false;
    for (auto& e : evs) {
      if (e.at >= stall_from && e.at < stall_to) {
        if (e.kind == 1) {
          // The stream thread wakes once, late; the ticks it missed are skipped (Gateway::run).
          e.kind = stall_tick ? -1 : 1;
          stall_tick = true;
        }
        e.at = stall_to;
      }
    }
    std::stable_sort(evs.begin(), evs.end(), [](const Ev& a, const Ev& b) { return a.at < b.at; });
    for (const auto& e : evs) {
      if (e.kind < 0) continue;
      const d2p::Instant now = t0 + e.at;
      out.now = now;
      if (e.kind == 0) {
        d2p::TwinSample t;
        t.stamp_ns = (t0 + kPhase + e.index * kTwinPeriod).wall_ns;
        t.sequence = static_cast<std::uint32_t>(e.index);
        t.velocity_ned_mps = {0.0, 1.0, 0.0};
        bridge->on_twin_state(t, now, out);
      } else {
        ac.heartbeat();
        ac.local_position();
        ac.deliver(*bridge, out);
        bridge->tick(now, out);
      }
      for (int i = 0; i < 3; ++i) {
        ac.take(out.frames, cursor);
        ac.deliver(*bridge, out);
      }
    }
  }

  // The setpoints whose send time lies in [from, to) after t0.
  [[nodiscard]] std::vector<d2p::testing::SetpointRecord> sent(nanoseconds from, nanoseconds to) const {
    std::vector<d2p::testing::SetpointRecord> r;
    for (const auto& s : out.setpoints) {
      const nanoseconds at = s.at.steady - t0.steady;
      if (at >= from && at < to) r.push_back(s);
    }
    return r;
  }
  // The slot a setpoint sent at `at` belongs to: its window is [due - period / 2, due + period / 2).
  [[nodiscard]] long slot_of(const d2p::Instant& at) const { return (at.steady - t0.steady + period / 2) / period; }
  [[nodiscard]] static double age_ms(const d2p::testing::SetpointRecord& s) {
    return static_cast<double>(s.at.wall_ns - s.sp.twin_stamp_ns) * 1e-6;
  }

  d2p::BridgeConfig cfg;
  d2p::Instant t0{d2p::SteadyClock::time_point(std::chrono::seconds(500)), 1'700'000'000'000'000'000};
  DelayOf delay;
  std::optional<d2p::Bridge> bridge;
  nanoseconds period{};
  RecordingOutput out;
  FakeAircraft ac;
  std::size_t cursor = 0;
  nanoseconds stall_from = nanoseconds::max(), stall_to = nanoseconds::max();
};

constexpr nanoseconds kBusDelay = 300us;

// Every slot from the first to the last of `sent` served exactly once: no double sends, no gaps.
void expect_each_slot_once(const Sim& sim, const std::vector<d2p::testing::SetpointRecord>& sent,
                           const std::set<long>& allowed_gaps = {}) {
  ASSERT_FALSE(sent.empty());
  std::map<long, int> per_slot;
  for (const auto& s : sent) ++per_slot[sim.slot_of(s.at)];
  for (const auto& [slot, n] : per_slot) EXPECT_EQ(n, 1) << "slot " << slot << " served " << n << " times";
  for (long k = per_slot.begin()->first; k <= per_slot.rbegin()->first; ++k) {
    if (!allowed_gaps.count(k)) {
      EXPECT_TRUE(per_slot.count(k)) << "slot " << k << " never served";
    }
  }
}

}  // namespace

TEST(D2pSetpointTrigger, TwinArrivalSendsTheDueSampleAtThirtyHertzMean) {
  Sim sim(SetpointTrigger::twin_arrival, [](long i) { return kBusDelay + nanoseconds((i * 37) % 400 * 1000); });
  sim.run(12s);
  ASSERT_EQ(sim.bridge->engagement(), EngagementState::engaged);
  const auto sent = sim.sent(2s, 12s);
  EXPECT_NEAR(static_cast<double>(sent.size()), 300.0, 1.0) << "30 Hz mean from a 100 Hz twin";
  expect_each_slot_once(sim, sent);
  for (const auto& s : sent) {
    // Sent on the arrival of the sample it carries: its age is that sample's bus delay (0.3..0.7 ms).
    EXPECT_LE(Sim::age_ms(s), 0.7 + 1e-9) << "setpoint " << s.sequence;
    EXPECT_GE(Sim::age_ms(s), 0.3 - 1e-9);
  }
  EXPECT_EQ(sim.bridge->report(sim.t0 + 12s).setpoints_by_fallback, 0u) << "the twin served every slot";
  EXPECT_EQ(sim.bridge->report(sim.t0 + 12s).slots_skipped, 0u);
  // What the gateway's listener reads to tell whether a sample is due: after the last send, within a period.
  const auto opens = sim.bridge->arrival_window_opens();
  ASSERT_TRUE(opens.has_value());
  const auto& last = sim.out.setpoints.back().at.steady;
  EXPECT_GT(*opens, last);
  EXPECT_LE(*opens, last + sim.period);
  // PX4's rule: never 0.5 s (2 Hz) without a setpoint; here never more than a twin period past a slot.
  for (std::size_t i = 1; i < sent.size(); ++i) {
    const auto gap = sent[i].at.steady - sent[i - 1].at.steady;
    EXPECT_LE(gap, sim.period + kTwinPeriod + 1ms);
    EXPECT_GE(gap, sim.period - kTwinPeriod - 1ms);
  }
}

TEST(D2pSetpointTrigger, TimerSamplesTheNewestStateUpToATwinPeriodOld) {
  Sim sim(SetpointTrigger::timer, [](long i) { return kBusDelay + nanoseconds((i * 37) % 400 * 1000); });
  sim.run(12s);
  ASSERT_EQ(sim.bridge->engagement(), EngagementState::engaged);
  const auto sent = sim.sent(2s, 12s);
  EXPECT_NEAR(static_cast<double>(sent.size()), 300.0, 1.0);
  expect_each_slot_once(sim, sent);
  double max_age = 0.0;
  for (const auto& s : sent) max_age = std::max(max_age, Sim::age_ms(s));
  EXPECT_GT(max_age, 5.0) << "the timer is out of phase with the twin: states wait for it";
  EXPECT_LE(max_age, 10.7 + 1e-9) << "never older than a twin period plus the bus delay";
  EXPECT_FALSE(sim.bridge->arrival_window_opens().has_value()) << "the timer never sends on arrival";
}

TEST(D2pSetpointTrigger, LateMissingOrBurstyTwinSamplesStillGiveOneSetpointPerSlot) {
  Sim sim(SetpointTrigger::twin_arrival, [](long i) -> std::optional<nanoseconds> {
    if (i >= 500 && i < 510) return std::nullopt;  // 100 ms of twin samples lost (5.0 .. 5.1 s)
    if (i >= 700 && i < 705) return kBusDelay + (704 - i) * kTwinPeriod;  // five held back, arriving at once
    if (i == 900) return 25ms;                                          // one very late sample
    return kBusDelay;
  });
  sim.run(12s);
  ASSERT_EQ(sim.bridge->engagement(), EngagementState::engaged);
  const auto sent = sim.sent(2s, 12s);
  EXPECT_NEAR(static_cast<double>(sent.size()), 300.0, 1.0);
  expect_each_slot_once(sim, sent);
  const auto r = sim.bridge->report(sim.t0 + 12s);
  EXPECT_GE(r.setpoints_by_fallback, 2u) << "the slots of the lost 100 ms were served by the timer";
  EXPECT_LE(r.setpoints_by_fallback, 5u);
  // The fallback sends the newest state, at the slot's due time + grace.
  const nanoseconds grace = sim.bridge->tick_phase();
  EXPECT_EQ(grace, nanoseconds(std::llround(static_cast<double>(sim.period.count()) * 0.3)));
  for (std::size_t i = 1; i < sent.size(); ++i) {
    EXPECT_LE(sent[i].at.steady - sent[i - 1].at.steady, sim.period + sim.period / 2 + grace + 1us)
        << "the stream never pauses longer than a slot's window";
  }
  // The lost samples' slots: their setpoints are the last state before the gap, sent by the fallback.
  for (const auto& s : sim.sent(5010ms, 5100ms)) EXPECT_LE(s.sp.twin_stamp_ns, (sim.t0 + kPhase + 499 * kTwinPeriod).wall_ns);
}

TEST(D2pSetpointTrigger, AStalledProcessSkipsSlotsInsteadOfBursting) {
  Sim sim(SetpointTrigger::twin_arrival, [](long) { return kBusDelay; });
  sim.stall_from = 6000ms;
  sim.stall_to = 6200ms;
  sim.run(8s);
  ASSERT_EQ(sim.bridge->engagement(), EngagementState::engaged) << "200 ms is below the stale threshold";
  const auto burst = sim.sent(6200ms, 6200ms + 1ns);
  EXPECT_EQ(burst.size(), 1u) << "twenty buffered twin samples and a late tick give one setpoint";
  const auto r = sim.bridge->report(sim.t0 + 8s);
  EXPECT_GE(r.slots_skipped, 4u);
  const auto sent = sim.sent(2s, 8s);
  std::set<long> stalled;
  for (long k = sim.slot_of(sim.t0 + 6000ms); k <= sim.slot_of(sim.t0 + 6200ms) + 1; ++k) stalled.insert(k);
  expect_each_slot_once(sim, sent, stalled);
}

TEST(D2pSetpointTrigger, NothingIsSentOnArrivalBeforeTheEngagementStreams) {
  d2p::BridgeConfig cfg;
  cfg.require_twin_health = false;
  const d2p::Instant t0{d2p::SteadyClock::time_point(std::chrono::seconds(10)), 1'700'000'000'000'000'000};
  d2p::Bridge bridge(cfg, t0);
  RecordingOutput out;
  for (int i = 0; i < 100; ++i) {
    d2p::TwinSample t;
    t.stamp_ns = (t0 + i * kTwinPeriod).wall_ns;
    bridge.on_twin_state(t, t0 + i * kTwinPeriod, out);
  }
  EXPECT_TRUE(out.frames.empty()) << "disengaged: a twin sample alone sends nothing";
  EXPECT_FALSE(bridge.arrival_window_opens().has_value());
  EXPECT_EQ(bridge.engagement(), EngagementState::disengaged);
}

TEST(D2pSetpointTrigger, ANotedStateIsNeverSentOnArrivalButFeedsTheFallback) {
  // The gateway hands a sample over late when it arrived before its slot's window opened: note_twin_state.
  Sim sim(SetpointTrigger::twin_arrival, [](long i) -> std::optional<nanoseconds> {
    if (i >= 600) return std::nullopt;  // the twin goes quiet at 6 s; the test feeds it by hand below
    return kBusDelay;
  });
  sim.run(6s);
  ASSERT_EQ(sim.bridge->engagement(), EngagementState::engaged);
  const auto opens = sim.bridge->arrival_window_opens();
  ASSERT_TRUE(opens.has_value());
  const std::size_t before = sim.out.setpoints.size();
  // Inside the open window, a noted sample sends nothing...
  const d2p::Instant at{*opens + 1ms, sim.t0.wall_ns + (*opens + 1ms - sim.t0.steady).count()};
  d2p::TwinSample t;
  t.stamp_ns = at.wall_ns - 2'000'000;
  t.velocity_ned_mps = {0.0, 1.0, 0.0};
  sim.out.now = at;
  sim.bridge->note_twin_state(t, at);
  EXPECT_EQ(sim.out.setpoints.size(), before);
  // ...and the slot's fallback (the tick at due + grace) sends it as the newest state.
  const auto due = *opens + sim.period / 2;
  const d2p::Instant tick{due + sim.bridge->tick_phase(), sim.t0.wall_ns + (due + sim.bridge->tick_phase() - sim.t0.steady).count()};
  sim.out.now = tick;
  sim.bridge->tick(tick, sim.out);
  ASSERT_EQ(sim.out.setpoints.size(), before + 1);
  EXPECT_EQ(sim.out.setpoints.back().sp.twin_stamp_ns, t.stamp_ns);
  EXPECT_EQ(sim.bridge->report(tick).setpoints_by_fallback, 1u);
}
