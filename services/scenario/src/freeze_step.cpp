// freeze_twin: flight-dynamics stopped with SIGSTOP for duration_s, then continued with SIGCONT: a process the
// scheduler or a debugger stood still, a host that paused (a VM snapshot), for longer than the stream's
// liveliness lease and the gateway's stale threshold. While it stands still the loop must act as for a dead
// twin (Hold at the aircraft within COM_OF_LOSS_T plus the margin, no setpoint from a stale state); once it
// goes on, its states must flow again, and the gateway must stay out of ENGAGED until it is asked again: a
// twin that comes back never takes the aircraft back on its own.
#include <signal.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "runner.hpp"
#include "text.hpp"

namespace vdt::scenario {

namespace {
using Clock = std::chrono::steady_clock;
constexpr double kResumeTimeoutS = 5.0;  // the twin's states must flow again within this after SIGCONT
constexpr double kWatchAfterS = 2.0;     // and the gateway must not re-engage by itself meanwhile
}  // namespace

void Runner::freeze_twin(const Step& st) {
  Child* part = child("flight-dynamics");
  if (!part || !part->running()) {
    failures_.push_back("step " + st.name + ": flight-dynamics is not running");
    return;
  }
  const int64_t frozen = wall_clock_ns();
  if (::kill(part->pid(), SIGSTOP) != 0) {
    failures_.push_back("step " + st.name + ": SIGSTOP to flight-dynamics failed: " + std::strerror(errno));
    return;
  }
  say("froze flight-dynamics (pid " + std::to_string(part->pid()) + ") with SIGSTOP for " + number(st.duration_s) + " s");
  const bool paused = pause(st.duration_s, st.name);
  int64_t last_twin;
  {
    std::lock_guard lock(obs_.mutex);
    last_twin = obs_.twin.stamp_ns();  // nothing newer while it stands still
  }
  // Always continued, also when the pause ended early: a stopped child would hang the scenario's stop.
  ::kill(part->pid(), SIGCONT);
  const int64_t thawed = wall_clock_ns();
  say("continued flight-dynamics with SIGCONT");
  if (!paused) return;

  auto j = assess_twin_kill(relay_->log(), frozen, last_twin, bounds_, failures_);
  j["fault"] = "freeze_twin";
  j["frozen_for_s"] = static_cast<double>(thawed - frozen) * 1e-9;
  const bool resumed = wait_until(
      [&] {
        std::lock_guard lock(obs_.mutex);
        return obs_.twin.stamp_ns() > thawed;
      },
      kResumeTimeoutS, "the twin's states after SIGCONT");
  j["twin_resumed_after_s"] = nullptr;
  if (resumed) {
    std::lock_guard lock(obs_.mutex);
    j["twin_resumed_after_s"] = static_cast<double>(wall_clock_ns() - thawed) * 1e-9;
  } else {
    failures_.push_back("step " + st.name + ": no twin state within " + number(kResumeTimeoutS) + " s after SIGCONT");
  }
  // The gateway must wait for an ENGAGE: watch it for a while without asking.
  const auto watch_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kWatchAfterS));
  bool engaged_by_itself = false;
  while (Clock::now() < watch_end && !ctx_.stop().stop_requested()) {
    engaged_by_itself = engaged_by_itself || engagement() == msg::ENGAGEMENT_ENGAGED;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  j["engaged_without_engage"] = engaged_by_itself;
  if (engaged_by_itself)
    failures_.push_back("step " + st.name + ": the gateway took the aircraft back without an ENGAGE after the twin resumed");
  j["step"] = st.name;
  say("fault " + st.name + ": " + j.dump());
  faults_.push_back(j);
}

}  // namespace vdt::scenario
