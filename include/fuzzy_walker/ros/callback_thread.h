#pragma once
// A callback queue served by a thread of its own, for the control path (ft/handle -> controller -> cmd/vel ->
// supervisor -> cmd/safe -> ranger_base and their watchdog ticks).
//
// Why: in nodelet's manager a message for a nodelet goes to the manager's queue thread, which hands it to one of
// the worker threads: two thread wake-ups per hop, and the workers are shared with everything else in the
// manager (the skeleton chain, the viz, diagnostics, reconfigure). On a callback queue with its own thread the
// publisher's enqueue wakes the one thread that runs the callback. The control path has three hops, so it wakes
// three threads per command instead of six, and no other nodelet's callback can hold it up.
//
// Callbacks on one CallbackThread run one at a time and in order, as on a nodelet's single-threaded queue. A
// nodelet that also keeps callbacks on its ordinary queue must guard what both touch (the nodelets here take
// their config mutex in every callback).
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace fuzzy_walker {

class CallbackThread {
 public:
  CallbackThread() = default;
  CallbackThread(const CallbackThread&) = delete;
  CallbackThread& operator=(const CallbackThread&) = delete;
  ~CallbackThread() { stop(); }

  /// Starts the thread; `name` (at most 15 characters) is what top -H and /proc/<pid>/task/*/comm show.
  void start(const std::string& name);
  /// `nh` with its subscriptions, timers and services served by this thread.
  ros::NodeHandle handle(const ros::NodeHandle& nh) {
    ros::NodeHandle h(nh);
    h.setCallbackQueue(&queue_);
    return h;
  }
  /// No callback of this queue runs after this returns: the thread finishes the callbacks it has already taken
  /// (the one in progress and those queued with it), then ends, and what is queued later never runs.
  /// Idempotent. Call it before anything a callback touches is destroyed; the queue itself lives until the
  /// destructor, so the subscriptions and timers on it can still be shut down after stop().
  void stop();
  bool running() const { return running_; }
  ros::CallbackQueue* queue() { return &queue_; }

  /// `tick(lateness)` every `period` [s] on this thread, on the monotonic clock, the first one period from now;
  /// replaces a previous one. `lateness` is how long after its scheduled instant the tick runs [s, >= 0]. A tick
  /// that falls a whole period behind (a stall, a long callback) runs once, and the schedule starts again one
  /// period after it: missed ticks are not made up in a burst.
  /// Why not a ros::SteadyTimer: roscpp's timer thread wakes about three times per event and then hands the
  /// callback to this thread; here the thread that runs the tick is the one that waits for it.
  /// A tick that throws is logged and the schedule goes on; what is queued meanwhile runs between two ticks.
  /// False, and nothing changed, for a period that is not finite or outside [0.1 ms, 1 h], or no tick.
  bool startPeriodic(double period, std::function<void(double)> tick);
  /// The next tick `delay` [s] from now, then every `delay` (a tick that sets its own phase calls it each time).
  /// False, and the schedule unchanged, for a delay outside the same range.
  bool rearmPeriodic(double delay);
  /// No tick starts after this returns (one in progress may still be running). Safe from a tick or any thread.
  void stopPeriodic();

 private:
  using Clock = std::chrono::steady_clock;
  void loop();
  void wake();  // an empty callback, so a waiting thread looks at the schedule again

  ros::CallbackQueue queue_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::mutex periodic_mutex_;  // the schedule below: set from any thread, read by this one
  std::function<void(double)> tick_;
  Clock::duration period_{};
  Clock::time_point due_{};
};

}  // namespace fuzzy_walker
