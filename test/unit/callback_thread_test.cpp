// CallbackThread (the control path's own callback threads): where and when its callbacks run. No ROS master is
// needed: the callbacks go straight onto its roscpp queue, as a subscription's message or a timer's event does.
#include <gtest/gtest.h>
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <boost/make_shared.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fuzzy_walker/ros/callback_thread.h"

namespace fuzzy_walker {
namespace {

struct Call : ros::CallbackInterface {
  explicit Call(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }
  std::function<void()> f_;
};

void post(CallbackThread& t, std::function<void()> f) { t.queue()->addCallback(boost::make_shared<Call>(std::move(f)), 0); }

bool waitFor(const std::function<bool()>& done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(CallbackThread, RunsItsCallbacksInOrderOnOneNamedThreadOfItsOwn) {
  CallbackThread t;
  t.start("fw_test_callbacks");  // longer than a thread name may be: cut to 15 characters
  std::mutex m;
  std::vector<int> order;
  std::vector<std::thread::id> ids;
  std::vector<std::string> names;
  for (int i = 0; i < 200; ++i) {
    post(t, [&, i] {
      char name[16] = {0};
      pthread_getname_np(pthread_self(), name, sizeof name);
      std::lock_guard<std::mutex> lock(m);
      order.push_back(i);
      ids.push_back(std::this_thread::get_id());
      names.emplace_back(name);
    });
  }
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> lock(m); return order.size() == 200; }, 10.0));
  std::lock_guard<std::mutex> lock(m);
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(order[i], i);
    EXPECT_EQ(ids[i], ids[0]);
    EXPECT_EQ(names[i], "fw_test_callbac");
  }
  EXPECT_NE(ids[0], std::this_thread::get_id());
}

TEST(CallbackThread, StopWaitsForTheCallbackInProgressAndNothingRunsAfterIt) {
  CallbackThread t;
  t.start("fw_test");
  std::atomic<bool> started{false}, finished{false};
  std::atomic<int> after{0};
  post(t, [&] {
    started = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    finished = true;
  });
  ASSERT_TRUE(waitFor([&] { return started.load(); }, 10.0));
  t.stop();
  EXPECT_TRUE(finished) << "stop() returned while a callback was still running";
  EXPECT_FALSE(t.running());
  post(t, [&] { ++after; });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(after, 0) << "a callback queued after stop() ran";
  t.stop();  // again: nothing to do
}

TEST(CallbackThread, StopsWithoutWaitingForItsIdleTimeout) {
  // the owner's destructor calls stop() (a nodelet's unload): it must not hang, whether or not the thread ran
  CallbackThread never_started;
  never_started.stop();
  CallbackThread t;
  t.start("fw_test");
  std::atomic<int> ran{0};
  post(t, [&] { ++ran; });
  ASSERT_TRUE(waitFor([&] { return ran.load() == 1; }, 10.0));
  const auto t0 = std::chrono::steady_clock::now();
  t.stop();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}


// The periodic tick: counted over a long enough span that a busy machine's late ticks cannot change the count by
// much (a late tick still runs, and the schedule keeps its phase unless a whole period is lost).
TEST(CallbackThread, TicksAtItsPeriodOnItsOwnThreadWithTheirLateness) {
  CallbackThread t;
  t.start("fw_test");
  std::mutex m;
  std::vector<double> lateness;
  std::vector<std::thread::id> ids;
  const auto t0 = std::chrono::steady_clock::now();
  const CallbackThread::TickId id = t.addPeriodic(0.02, [&](double late) {
    std::lock_guard<std::mutex> lock(m);
    lateness.push_back(late);
    ids.push_back(std::this_thread::get_id());
  });
  ASSERT_NE(id, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  t.removePeriodic(id);
  const double span = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(m);
  const size_t n = lateness.size();
  // 50 in the first second at most (the first one period after the start), fewer only if whole periods were lost
  EXPECT_LE(static_cast<double>(n), span / 0.02 + 1.0);
  EXPECT_GE(n, 35u) << "ticks lost on a 20 ms period";
  for (size_t i = 0; i < n; ++i) {
    EXPECT_GE(lateness[i], 0.0);
    EXPECT_NE(ids[i], std::this_thread::get_id());
    EXPECT_EQ(ids[i], ids[0]);
  }
}

// Two ticks of one period on one thread (the controller's and the supervisor's watchdogs on fw_control) share a
// phase, so they cost the thread one wake-up per period, not two: the second one added 7 ms after the first runs
// right after it every period. Judged on the median gap, so a stalled period on a busy machine does not decide.
TEST(CallbackThread, TicksOfOnePeriodShareOnePhase) {
  CallbackThread t;
  t.start("fw_test");
  using Clock = std::chrono::steady_clock;
  std::mutex m;
  std::vector<Clock::time_point> a, b;
  const CallbackThread::TickId ia = t.addPeriodic(0.02, [&](double) {
    std::lock_guard<std::mutex> lock(m);
    a.push_back(Clock::now());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(7));
  const CallbackThread::TickId ib = t.addPeriodic(0.02, [&](double) {
    std::lock_guard<std::mutex> lock(m);
    b.push_back(Clock::now());
  });
  // a third one of another period keeps its own phase (10 ms after it was added, not on the 20 ms ticks')
  std::vector<Clock::time_point> c;
  const Clock::time_point c_added = Clock::now();
  const CallbackThread::TickId ic = t.addPeriodic(0.03, [&](double) {
    std::lock_guard<std::mutex> lock(m);
    c.push_back(Clock::now());
  });
  ASSERT_TRUE(ia != 0 && ib != 0 && ic != 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  t.removePeriodic(ia);
  t.removePeriodic(ib);
  t.removePeriodic(ic);
  std::lock_guard<std::mutex> lock(m);
  ASSERT_GE(b.size(), 10u);
  ASSERT_FALSE(c.empty());
  std::vector<double> gaps;  // [s] from each of b's ticks to the nearest of a's
  for (const Clock::time_point& tb : b) {
    double best = 1.0;
    for (const Clock::time_point& ta : a) best = std::min(best, std::fabs(std::chrono::duration<double>(tb - ta).count()));
    gaps.push_back(best);
  }
  std::sort(gaps.begin(), gaps.end());
  EXPECT_LT(gaps[gaps.size() / 2], 0.002) << "the second tick of the same period kept a phase of its own";
  EXPECT_GE(std::chrono::duration<double>(c.front() - c_added).count(), 0.029) << "a tick of another period moved";
}

TEST(CallbackThread, NoTickAfterRemovePeriodicAndCallbacksStillRunBesideIt) {
  CallbackThread t;
  t.start("fw_test");
  std::atomic<int> ticks{0}, calls{0};
  const CallbackThread::TickId id = t.addPeriodic(0.01, [&](double) { ++ticks; });
  for (int i = 0; i < 20; ++i) {
    post(t, [&] { ++calls; });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(waitFor([&] { return calls.load() == 20 && ticks.load() >= 3; }, 10.0));
  t.removePeriodic(id);  // waits for a tick in progress
  const int stopped_at = ticks;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(ticks, stopped_at) << "ticked after removePeriodic()";
}

TEST(CallbackThread, RearmMovesTheNextTickAndTheTickMayRearmItself) {
  CallbackThread t;
  t.start("fw_test");
  std::atomic<int> ticks{0};
  std::atomic<bool> long_wait{false};
  // a 10 s period: without the rearm no tick would come within the test
  CallbackThread::TickId id = 0;
  std::mutex m;  // id is set after addPeriodic returns; the tick may come first
  {
    std::lock_guard<std::mutex> lock(m);
    id = t.addPeriodic(10.0, [&](double) {
      ++ticks;
      std::lock_guard<std::mutex> lock(m);
      if (long_wait) {
        EXPECT_TRUE(t.rearmPeriodic(id, 10.0));  // from the tick itself, as RangerBase's phase lock does
      }
    });
    ASSERT_NE(id, 0);
  }
  ASSERT_TRUE(t.rearmPeriodic(id, 0.01));
  EXPECT_FALSE(t.rearmPeriodic(id + 1, 0.01)) << "rearmed a tick that does not exist";
  ASSERT_TRUE(waitFor([&] { return ticks.load() >= 5; }, 10.0)) << "rearm did not bring the next tick forward";
  long_wait = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the tick that sees long_wait
  const int n = ticks;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(ticks, n) << "a tick's own rearm to 10 s was not kept";
}

TEST(CallbackThread, ALostPeriodIsNotMadeUpInABurst) {
  CallbackThread t;
  t.start("fw_test");
  std::mutex m;
  std::vector<std::chrono::steady_clock::time_point> at;
  std::atomic<bool> stall{true};
  const CallbackThread::TickId id = t.addPeriodic(0.01, [&](double) {
    {
      std::lock_guard<std::mutex> lock(m);
      at.push_back(std::chrono::steady_clock::now());
    }
    if (stall.exchange(false)) std::this_thread::sleep_for(std::chrono::milliseconds(100));  // ten periods lost
  });
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> lock(m); return at.size() >= 6; }, 10.0));
  t.removePeriodic(id);
  std::lock_guard<std::mutex> lock(m);
  // After the 100 ms stall the next tick comes at once (late), then the schedule restarts a period later: not
  // the nine missed ones back to back. (One short interval can be an ordinary late tick keeping its phase on a
  // busy machine; two in a row cannot.)
  int run = 0, longest = 0;
  for (size_t i = 1; i < at.size(); ++i) {
    run = std::chrono::duration<double>(at[i] - at[i - 1]).count() < 0.002 ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  EXPECT_LE(longest, 1) << "missed ticks made up back to back";
}

TEST(CallbackThread, RefusesAbsurdPeriodsAndKeepsItsSchedule) {
  CallbackThread t;
  t.start("fw_test");
  std::atomic<int> ticks{0};
  for (double bad : {0.0, -0.02, 1e-6, std::nan(""), std::numeric_limits<double>::infinity(), 1e6})
    EXPECT_EQ(t.addPeriodic(bad, [&](double) { ++ticks; }), 0) << bad;
  EXPECT_EQ(t.addPeriodic(0.02, nullptr), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(ticks, 0) << "a refused schedule ticked";
  const CallbackThread::TickId id = t.addPeriodic(0.01, [&](double) { ++ticks; });
  ASSERT_NE(id, 0);
  ASSERT_TRUE(waitFor([&] { return ticks.load() >= 3; }, 10.0));
  for (double bad : {0.0, -1.0, std::nan("")}) EXPECT_FALSE(t.rearmPeriodic(id, bad)) << bad;
  const int before = ticks;
  ASSERT_TRUE(waitFor([&] { return ticks.load() >= before + 3; }, 10.0)) << "a refused rearm stopped the ticks";
}

TEST(CallbackThread, AThrowingOrOverlongTickNeitherEndsTheThreadNorStarvesItsQueue) {
  ros::Time::init();  // the error log's throttle reads ros::Time, which a node has and this test must set up
  CallbackThread t;
  t.start("fw_test");
  std::atomic<int> ticks{0}, calls{0};
  // every tick throws, and takes longer than its 5 ms period
  const CallbackThread::TickId id = t.addPeriodic(0.005, [&](double) {
    ++ticks;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    throw std::runtime_error("tick failed");
  });
  for (int i = 0; i < 10; ++i) {
    post(t, [&] { ++calls; });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(waitFor([&] { return calls.load() == 10; }, 10.0)) << "callbacks starved: " << calls;
  const int n = ticks;
  EXPECT_TRUE(waitFor([&] { return ticks.load() > n + 3; }, 10.0)) << "the ticks stopped after a throw";
  t.removePeriodic(id);
}

// A shared thread (the control thread in one manager): several nodelets' ticks, each at its own period, one at a
// time on the one thread; one leaves without stopping the others.
TEST(CallbackThread, SeveralTicksShareTheThreadAndOneLeavesAlone) {
  CallbackThread t;
  t.start("fw_test");
  std::mutex m;
  std::vector<std::thread::id> ids;
  std::atomic<int> fast{0}, slow{0}, inside{0}, overlap{0};
  auto body = [&](std::atomic<int>* n) {
    if (++inside > 1) ++overlap;
    {
      std::lock_guard<std::mutex> lock(m);
      ids.push_back(std::this_thread::get_id());
    }
    ++*n;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    --inside;
  };
  const CallbackThread::TickId a = t.addPeriodic(0.01, [&](double) { body(&fast); });
  const CallbackThread::TickId b = t.addPeriodic(0.04, [&](double) { body(&slow); });
  ASSERT_NE(a, 0);
  ASSERT_NE(b, 0);
  ASSERT_NE(a, b);
  ASSERT_TRUE(waitFor([&] { return slow.load() >= 10; }, 20.0)) << "the second tick starved: " << slow;
  // four fast ticks to one slow over the same span; lost periods on a busy machine only lower either count
  EXPECT_GT(fast.load(), 2 * slow.load()) << fast << " against " << slow;
  EXPECT_EQ(overlap, 0) << "two ticks ran at once";
  t.removePeriodic(a);
  const int fast_left = fast, slow_left = slow;
  ASSERT_TRUE(waitFor([&] { return slow.load() >= slow_left + 5; }, 20.0)) << "removing one tick stopped the other";
  EXPECT_EQ(fast, fast_left) << "a removed tick ran";
  t.removePeriodic(b);
  std::lock_guard<std::mutex> lock(m);
  for (const std::thread::id& id : ids) EXPECT_EQ(id, ids[0]);
}

// A nodelet leaving a shared thread frees its members right after removePeriodic returns: its tick in progress
// must have finished by then.
TEST(CallbackThread, RemovePeriodicWaitsForItsTickInProgress) {
  CallbackThread t;
  t.start("fw_test");
  std::atomic<bool> in_tick{false}, finished{false};
  const CallbackThread::TickId id = t.addPeriodic(0.01, [&](double) {
    in_tick = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    finished = true;
  });
  ASSERT_TRUE(waitFor([&] { return in_tick.load(); }, 10.0));
  t.removePeriodic(id);
  EXPECT_TRUE(finished) << "removePeriodic returned while its tick was running";
  // from a callback on the thread itself it cannot wait for the thread: it returns, and the tick is gone
  std::atomic<int> ticks{0};
  std::atomic<bool> removed{false};
  CallbackThread::TickId self = 0;
  std::mutex m;
  {
    std::lock_guard<std::mutex> lock(m);
    self = t.addPeriodic(0.01, [&](double) {
      ++ticks;
      std::lock_guard<std::mutex> lock(m);
      t.removePeriodic(self);
      removed = true;
    });
  }
  ASSERT_TRUE(waitFor([&] { return removed.load(); }, 10.0)) << "a tick removing itself hung";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(ticks, 1);
}

// A message published from a callback on the thread, to a subscriber on the same thread (the controller's command
// to the supervisor), runs right after that callback on the same thread, whatever else comes meanwhile.
TEST(CallbackThread, ACallbackQueuedFromOneOnTheThreadRunsNextOnIt) {
  CallbackThread t;
  t.start("fw_test");
  std::mutex m;
  std::vector<int> order;
  std::vector<std::thread::id> ids;
  auto note = [&](int i) {
    std::lock_guard<std::mutex> lock(m);
    order.push_back(i);
    ids.push_back(std::this_thread::get_id());
  };
  post(t, [&] {
    note(1);
    post(t, [&] {
      note(2);
      post(t, [&] { note(3); });
    });
  });
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> lock(m); return order.size() == 3; }, 10.0));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(ids[1], ids[0]);
  EXPECT_EQ(ids[2], ids[0]);
}

TEST(CallbackThread, SharedByNameIsOneThreadUntilTheLastHolderLetsGo) {
  std::shared_ptr<CallbackThread> a = CallbackThread::shared("fw_test_shared");
  std::shared_ptr<CallbackThread> b = CallbackThread::shared("fw_test_shared");
  std::shared_ptr<CallbackThread> other = CallbackThread::shared("fw_test_other");
  ASSERT_TRUE(a && b && other);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  EXPECT_TRUE(a->running());
  std::atomic<int> calls{0};
  post(*a, [&] { ++calls; });
  ASSERT_TRUE(waitFor([&] { return calls.load() == 1; }, 10.0));
  std::weak_ptr<CallbackThread> gone = a;
  a.reset();
  EXPECT_FALSE(gone.expired()) << "ended while another holder had it";
  b.reset();
  EXPECT_TRUE(gone.expired()) << "outlived its last holder";
  std::shared_ptr<CallbackThread> again = CallbackThread::shared("fw_test_shared");
  EXPECT_TRUE(again->running());
  post(*again, [&] { ++calls; });
  EXPECT_TRUE(waitFor([&] { return calls.load() == 2; }, 10.0)) << "a shared thread asked for again does not run";
  // an empty ~control_thread: a thread of the caller's own each time
  std::shared_ptr<CallbackThread> own1 = controlThread("", "fw_own"), own2 = controlThread("", "fw_own");
  EXPECT_NE(own1, own2);
  EXPECT_TRUE(own1->running() && own2->running());
  EXPECT_EQ(controlThread("fw_test_shared", "fw_own"), again);
}

}  // namespace
}  // namespace fuzzy_walker
