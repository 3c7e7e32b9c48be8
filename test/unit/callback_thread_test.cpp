// CallbackThread (the control path's own callback threads): where and when its callbacks run. No ROS master is
// needed: the callbacks go straight onto its roscpp queue, as a subscription's message or a timer's event does.
#include <gtest/gtest.h>
#include <pthread.h>

#include <atomic>
#include <boost/make_shared.hpp>
#include <chrono>
#include <functional>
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

}  // namespace
}  // namespace fuzzy_walker
