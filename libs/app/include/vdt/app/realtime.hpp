// The real-time policy of a thread, as PX4 runs its modules: a service's deadline-bound thread (the twins'
// workers, the gateway's setpoint stream) asks for SCHED_FIFO so that observers, DDS threads and builds sharing
// its cores cannot make it late. Asking may be refused (no CAP_SYS_NICE, no RLIMIT_RTPRIO, a user namespace);
// the thread then keeps the default policy and the caller says so.
#pragma once

#include <string>

namespace vdt::app {

// Puts the calling thread under SCHED_FIFO at `priority` (1..99); 0 or less asks for nothing. Returns what the
// thread runs under: "SCHED_FIFO 20", "SCHED_OTHER", or "SCHED_OTHER (SCHED_FIFO 20 refused: <reason>)".
std::string enter_realtime(int priority);

// The same, asked at most once per thread: for a callback that runs on a thread the program does not own (a
// DDS listener's), where the first call is the only place to ask.
void enter_realtime_once(int priority);

// True if `scheduling` (as enter_realtime returned it) is the real-time policy asked for.
bool is_realtime(const std::string& scheduling);

}  // namespace vdt::app
