#include "vdt/app/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace vdt::app {

std::string enter_realtime(int priority) {
  if (priority <= 0) return "SCHED_OTHER";
  sched_param p{};
  p.sched_priority = priority;
  if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); e != 0)
    return "SCHED_OTHER (SCHED_FIFO " + std::to_string(priority) + " refused: " + std::strerror(e) + ")";
  return "SCHED_FIFO " + std::to_string(priority);
}

void enter_realtime_once(int priority) {
  thread_local const bool asked = (enter_realtime(priority), true);
  (void)asked;
}

bool is_realtime(const std::string& scheduling) { return scheduling.rfind("SCHED_FIFO", 0) == 0; }

}  // namespace vdt::app
