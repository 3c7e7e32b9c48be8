#include <gtest/gtest.h>
#include <thread>

#include "fuzzy_walker/io/realtime.h"

using namespace fuzzy_walker;

TEST(Realtime, RefusesPrioritiesOutsideFifosRange) {
  std::string why;
  EXPECT_FALSE(io::setRealtimePriority(0, &why));
  EXPECT_NE(why.find("outside"), std::string::npos) << why;
  EXPECT_FALSE(io::setRealtimePriority(100, &why));
  EXPECT_EQ(io::currentScheduling(), "SCHED_OTHER");
}

// On a thread of its own, so the test runner stays at normal priority. Whether the process may use SCHED_FIFO
// depends on the machine (root, CAP_SYS_NICE, RLIMIT_RTPRIO): the call must say which, and do what it says.
TEST(Realtime, DoesWhatItReports) {
  bool ok = false;
  std::string why, after;
  std::thread t([&] {
    ok = io::setRealtimePriority(10, &why);
    after = io::currentScheduling();
  });
  t.join();
  if (ok) {
    EXPECT_EQ(after, "SCHED_FIFO 10");
  } else {
    EXPECT_EQ(after, "SCHED_OTHER");
    EXPECT_NE(why.find("CAP_SYS_NICE"), std::string::npos) << why;
  }
}
