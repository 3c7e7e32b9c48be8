#include "fuzzy_walker/ros/callback_thread.h"

#include <pthread.h>

namespace fuzzy_walker {

void CallbackThread::start(const std::string& name) {
  if (running_) return;
  running_ = true;
  thread_ = std::thread([this] {
    // The timeout only bounds how long stop() waits: an enqueue wakes the thread at once.
    while (running_) queue_.callAvailable(ros::WallDuration(0.1));
  });
  pthread_setname_np(thread_.native_handle(), name.substr(0, 15).c_str());
}

void CallbackThread::stop() {
  running_ = false;
  queue_.disable();  // nothing queued from here on runs, and a waiting callAvailable returns
  if (thread_.joinable()) {
    if (thread_.get_id() == std::this_thread::get_id()) thread_.detach();  // from one of its own callbacks
    else thread_.join();
  }
  queue_.clear();
}

}  // namespace fuzzy_walker
