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
//
// Shared: the controllers, the supervisor and the base's command input in one manager run on one such thread,
// `fw_control` (shared(), the nodelets' ~control_thread). A command published from a callback on it is queued
// on the same queue and runs as soon as that callback returns, so the whole path from ft/handle to the base's
// command wakes one thread instead of three. The base's send tick keeps a thread of its own: its command
// timeout stops the base even if the shared thread hangs (doc/safety.md).
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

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
  ros::NodeHandle nodeHandle(const ros::NodeHandle& nh) {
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

  /// The process's thread called `name` (its thread name, cut to 15 characters), started by the first caller;
  /// every caller with the same name gets the same one. It ends when the last holder lets go.
  static std::shared_ptr<CallbackThread> shared(const std::string& name);

  using TickId = int;  // 0: none
  /// `tick(lateness)` every `period` [s] on this thread, on the monotonic clock, the first one period from now,
  /// or sooner: a tick whose period another tick on this thread already has takes that tick's phase, so the two
  /// run back to back in one wake-up of the thread instead of one each (the controllers' and the supervisor's
  /// watchdogs on fw_control). Several ticks may run on one thread (one per nodelet on a shared thread), one at
  /// a time, the earliest due first. `lateness` is how long after its scheduled instant the tick runs [s, >= 0]. A tick that falls a whole
  /// period behind (a stall, a long callback) runs once, and its schedule starts again one period after it:
  /// missed ticks are not made up in a burst.
  /// Why not a ros::SteadyTimer: roscpp's timer thread wakes about three times per event and then hands the
  /// callback to this thread; here the thread that runs the tick is the one that waits for it.
  /// A tick that throws is logged and the schedule goes on; what is queued meanwhile runs between two ticks.
  /// 0, and nothing changed, for a period that is not finite or outside [0.1 ms, 1 h], or no tick.
  TickId addPeriodic(double period, std::function<void(double)> tick);
  /// Tick `id` next `delay` [s] from now, then every `delay` (a tick that sets its own phase calls it each time).
  /// False, and the schedule unchanged, for a delay outside the same range or an id that is not ticking.
  bool rearmPeriodic(TickId id, double delay);
  /// Tick `id` does not start again after this returns, and one in progress has finished (unless this is called
  /// from a callback on this thread, which the thread is running). Safe from any thread; an unknown id is a no-op.
  void removePeriodic(TickId id);

 private:
  using Clock = std::chrono::steady_clock;
  void loop();
  void wake();  // an empty callback, so a waiting thread looks at the schedule again
  // The due time of another tick (not `id`) of the same period within (now, now + period], or `otherwise`.
  // Called with periodic_mutex_ held.
  Clock::time_point alignedDue(int id, Clock::duration period, Clock::time_point now, Clock::time_point otherwise) const;

  ros::CallbackQueue queue_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  struct Periodic {
    TickId id;
    std::function<void(double)> tick;
    Clock::duration period;
    Clock::time_point due;
  };
  std::thread::id thread_id_;
  std::mutex periodic_mutex_;  // the schedules below: set from any thread, read by this one
  std::condition_variable tick_done_;  // ticking_ went back to 0
  std::vector<Periodic> periodic_;
  TickId next_id_{1};
  TickId ticking_{0};  // the tick running now
};

/// ~control_thread's default: the one control thread of a manager.
constexpr const char* kSharedControlThread = "fw_control";

/// The thread a nodelet's control callbacks run on, from its ~control_thread: the process's shared thread of
/// that name, or, for an empty name, a new thread of the nodelet's own called `own_name` (as in separate
/// processes, where nothing is shared either way).
std::shared_ptr<CallbackThread> controlThread(const std::string& shared_name, const std::string& own_name);

}  // namespace fuzzy_walker
