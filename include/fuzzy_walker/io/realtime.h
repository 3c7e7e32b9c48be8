#pragma once
// Real-time scheduling for a thread that must not wait behind the rest of the machine (the F/T receive thread).
// Off unless asked for. ROS-free.
#include <string>

namespace fuzzy_walker {
namespace io {

/// Puts the calling thread under SCHED_FIFO at `priority` (1-99). False, the thread unchanged, with *why when
/// the priority is out of range or the process may not (no CAP_SYS_NICE and RLIMIT_RTPRIO below `priority`:
/// README, "Real-time scheduling").
bool setRealtimePriority(int priority, std::string* why);

/// The calling thread's policy and priority, as "SCHED_FIFO 40" or "SCHED_OTHER".
std::string currentScheduling();

}  // namespace io
}  // namespace fuzzy_walker
