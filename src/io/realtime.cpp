#include "fuzzy_walker/io/realtime.h"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace fuzzy_walker {
namespace io {

bool setRealtimePriority(int priority, std::string* why) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    if (why) *why = "priority " + std::to_string(priority) + " is outside SCHED_FIFO's " + std::to_string(lo) + "-" +
                    std::to_string(hi);
    return false;
  }
  sched_param p;
  std::memset(&p, 0, sizeof(p));
  p.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (err != 0) {
    if (why) {
      *why = std::string("SCHED_FIFO ") + std::to_string(priority) + ": " + std::strerror(err);
      if (err == EPERM) *why += " (needs CAP_SYS_NICE or an rtprio limit of at least this; README, Real-time scheduling)";
    }
    return false;
  }
  return true;
}

std::string currentScheduling() {
  int policy = 0;
  sched_param p;
  std::memset(&p, 0, sizeof(p));
  if (pthread_getschedparam(pthread_self(), &policy, &p) != 0) return "unknown";
  switch (policy) {
    case SCHED_FIFO: return "SCHED_FIFO " + std::to_string(p.sched_priority);
    case SCHED_RR: return "SCHED_RR " + std::to_string(p.sched_priority);
    default: return "SCHED_OTHER";
  }
}

}  // namespace io
}  // namespace fuzzy_walker
