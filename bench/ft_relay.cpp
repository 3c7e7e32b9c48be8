// The benchmark's floor (bench/stack_bench.py, column "floor"): the stack's irreducible work on its F/T-to-CAN
// path, with the stack's thread structure and no ROS, so that the stack's figures can be judged as ratios to what
// this machine does at all in the same run.
//
// - relay_rx, the receive thread, as FtDriver's: reads the simulated sensor's RDT datagrams (io::RdtClient,
//   recvmmsg), stamps each record on the sensor's sample clock (rdt::SampleClock) and adds it to the window mean
//   (core::HandleAverager). When a record closes a window (core::OutputGate, 100 Hz by default, as walker.launch's
//   ft_handle_rate) it hands the mean to the control thread. Between reads it sleeps as FtDriver ~coalesce does
//   (core::coalesceSleep, the same margin), unless --no-coalesce.
// - relay_ctl, the control thread, as the shared fw_control: waits for the hand-off on a mutex and a condition
//   variable (roscpp's CallbackQueue, which CallbackThread serves, is a boost::mutex and boost::condition_variable:
//   a futex wait and wake either way). On every --command-every'th window (2: the controllers' 50 Hz on 100 Hz
//   ft/handle) it turns the mean into a 0x111 (core::encodeMotionCommand) and writes it onto the unix wire
//   (io::UnixWireBus, host end) to the simulated base: one frame per command, written at once.
//
// What it measures, per command, on the clocks the stack uses (CLOCK_REALTIME as ros::Time::now, so the
// quantities are the ones bench/stack_bench.py takes from the stack; doc/performance.md says how they correspond):
//   stamp    [s] the RDT sample time of the window's closing record (SampleClock, as FtDriver's stamp);
//   read     [s] when its datagram was read (after recvmmsg, as FtDriver's ft/receipts);
//   ready    [s] when the command was ready for the wire, just before the write (as ranger_base's cmdCb);
//   written  [s] after the frame's write returned (as ranger_base's base/command_timing frame_age);
//   mono     [s] `written` on CLOCK_MONOTONIC, so the benchmark can pick the commands of its windows.
// Records are kept in memory and written to --out as text, one line per command, when SIGINT or SIGTERM ends the
// run (the main thread waits for them in sigwait, so it never wakes before).
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fuzzy_walker/core/ft/handle_average.h"
#include "fuzzy_walker/core/base/ranger_protocol.h"
#include "fuzzy_walker/core/ft/rdt_protocol.h"
#include "fuzzy_walker/io/can_bus.h"
#include "fuzzy_walker/io/netft_calibration.h"
#include "fuzzy_walker/io/rdt_client.h"

namespace fw = fuzzy_walker;
namespace rdt = fuzzy_walker::core::rdt;

namespace {

struct Options {
  std::string address{"127.0.0.1"}, calibration_url, wire{"ranger"}, out;
  double calibration_wait = 120.0;  // [s, monotonic] for the sensor's calibration page to answer at start
  int port{rdt::kPort};
  double ft_rate{7812.0};      // [Hz] the sensor's sample rate, for the sample clock (FtDriver ~ft_rate)
  double window_rate{100.0};   // [Hz] hand-offs per second (walker.launch ft_handle_rate)
  double coalesce_margin{0.0015};  // [s] FtDriver ~coalesce_margin
  bool coalesce{true};
  int command_every{2};        // windows per command
};

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double monoNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Window {
  fw::core::HandleSample mean;
  double stamp{0}, read{0};  // [s] wall clock
};

struct CommandRecord {
  double stamp, read, ready, written, mono;  // [s]
};

// The hand-off: what a callback queue does for one subscription, a queue under a mutex and a condition variable
// the publisher notifies; at most kDepth windows wait (ranger_base's and the controllers' queue_size is 5).
class Mailbox {
 public:
  void put(const Window& w) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.size() >= kDepth) queue_.pop_front();
      queue_.push_back(w);
    }
    cv_.notify_one();
  }
  /// Waits up to `timeout` [s] for a window; false on a timeout or after close().
  bool take(double timeout, Window* w) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout), [this] { return closed_ || !queue_.empty(); });
    if (queue_.empty()) return false;
    *w = queue_.front();
    queue_.pop_front();
    return true;
  }
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }

 private:
  static constexpr std::size_t kDepth = 5;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Window> queue_;
  bool closed_{false};
};

std::atomic<bool> running{true};

void receiveLoop(const Options& o, double counts_per_force, double counts_per_torque, Mailbox* mailbox) {
  pthread_setname_np(pthread_self(), "relay_rx");
  fw::io::RdtClient client;
  std::string error;
  // a receive buffer as FtDriver's default (~rcvbuf)
  if (!client.open(o.address, o.port, 4 << 20, &error)) {
    std::fprintf(stderr, "ft_relay: %s\n", error.c_str());
    std::exit(2);
  }
  rdt::SampleClock clock(o.ft_rate, false);
  rdt::SequenceTracker tracker;
  fw::core::HandleAverager averager;
  fw::core::OutputGate gate;
  gate.configure(o.window_rate);
  std::vector<rdt::Record> records;
  double last_record = -1e9, last_start = -1e9;
  while (running) {
    const double now = monoNow();
    if (now - last_record > 0.5 && now - last_start > 0.5) {  // (re)start the stream: at start and after silence
      client.send(rdt::kStartRealtime);
      last_start = now;
    }
    records.clear();
    unsigned long malformed = 0;
    int got = client.receive(100, &records, &malformed);
    for (int more = got; more >= fw::io::RdtClient::kBatch && records.size() < 8192;) {
      more = client.receive(0, &records, &malformed);
      got += more;
    }
    if (got <= 0) continue;
    const double read = wallNow();
    last_record = monoNow();
    if (!records.empty()) {
      uint32_t newest = records.front().ft_sequence;
      for (const rdt::Record& r : records)
        if (static_cast<int32_t>(r.ft_sequence - newest) > 0) newest = r.ft_sequence;
      clock.newest(newest, read);
    }
    for (const rdt::Record& r : records) {
      const auto kind = tracker.update(r.rdt_sequence);
      if (kind == rdt::SequenceTracker::Kind::Duplicate || kind == rdt::SequenceTracker::Kind::Late) continue;
      if (kind == rdt::SequenceTracker::Kind::First && r.rdt_sequence == 1) clock.restart();
      const rdt::Wrench w = rdt::scale(r, counts_per_force, counts_per_torque);
      const double stamp = clock.stamp(r.ft_sequence, read);
      if (rdt::statusIsError(r.status)) continue;
      fw::core::HandleSample s;
      s.push = w.force[0];
      s.vertical_load = -w.force[2];
      s.yaw_torque = w.torque[2];
      s.effort = std::fabs(w.force[0]);
      s.contact = fw::core::Contact::Held;
      averager.add(s);
      Window win;
      if (!gate.due(stamp) || !averager.take(&win.mean)) continue;
      win.stamp = stamp;
      win.read = read;
      mailbox->put(win);
    }
    if (o.coalesce) {
      // as FtDriver: at most one window (and 10 ms) until the margin before the window's closing sample
      const double sleep = fw::core::coalesceSleep(gate.nextDue(), wallNow(), o.coalesce_margin, 0.010);
      if (sleep > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(sleep));
    }
  }
}

void controlLoop(const Options& o, Mailbox* mailbox, std::vector<CommandRecord>* out) {
  pthread_setname_np(pthread_self(), "relay_ctl");
  fw::io::UnixWireBus bus(o.wire, fw::io::UnixWireBus::End::Host);
  std::string error;
  if (!bus.open(&error)) {
    std::fprintf(stderr, "ft_relay: %s\n", error.c_str());
    std::exit(2);
  }
  bool can_mode = false;
  long windows = 0;
  Window w;
  while (running) {
    // the longest wait as CallbackThread's idle wait (0.1 s), so a stop is seen within it
    if (!mailbox->take(0.1, &w)) continue;
    if (++windows % o.command_every != 0) continue;
    if (!can_mode) can_mode = bus.send(fw::core::encodeControlMode(fw::core::ranger::CONTROL_CAN));
    // an admittance-like law, so the frame carries the window's data: 1 m/s per 100 N of push, at most 0.5 m/s
    fw::core::MotionCommand cmd;
    cmd.linear = std::max(-0.5, std::min(0.5, 0.01 * w.mean.push));
    cmd.angular = std::max(-0.5, std::min(0.5, 0.5 * w.mean.yaw_torque));
    fw::io::CanFrame frame;
    fw::core::encodeMotionCommand(cmd, &frame);
    const double ready = wallNow();
    bus.send(frame);
    const double written = wallNow();
    out->push_back(CommandRecord{w.stamp, w.read, ready, written, monoNow()});
  }
}

bool parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--no-coalesce") {
      o->coalesce = false;
      continue;
    }
    if (!(v = value())) return false;
    if (a == "--address") o->address = v;
    else if (a == "--port") o->port = std::atoi(v);
    else if (a == "--calibration-url") o->calibration_url = v;
    else if (a == "--calibration-wait") o->calibration_wait = std::atof(v);
    else if (a == "--wire") o->wire = v;
    else if (a == "--out") o->out = v;
    else if (a == "--ft-rate") o->ft_rate = std::atof(v);
    else if (a == "--window-rate") o->window_rate = std::atof(v);
    else if (a == "--coalesce-margin") o->coalesce_margin = std::atof(v);
    else if (a == "--command-every") o->command_every = std::atoi(v);
    else return false;
  }
  return !o->out.empty() && !o->calibration_url.empty() && o->calibration_wait > 0 && o->port > 0 &&
         o->ft_rate > 0 && o->window_rate > 0 &&
         o->command_every >= 1 && o->coalesce_margin >= 0.0005 && o->coalesce_margin <= 0.01;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, &o)) {
    std::fprintf(stderr,
                 "usage: ft_relay --calibration-url URL --out FILE [--calibration-wait S (default 120)] "
                 "[--address A] [--port P] [--wire NAME] "
                 "[--ft-rate HZ] [--window-rate HZ] [--coalesce-margin S (0.0005-0.01)] [--no-coalesce] "
                 "[--command-every N]\n");
    return 2;
  }
  // SIGINT and SIGTERM end the run; blocked here, so the threads started below inherit the mask and only sigwait
  // takes them
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);

  fw::io::NetFtCalibration cal;
  std::string error;
  // The simulated sensor comes up with the bench's roslaunch, which on a busy host takes many seconds: a refused
  // connection fails at once, so the wait is a time, not a count of tries.
  const auto give_up = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(o.calibration_wait));
  while (!fw::io::fetchNetFtCalibration(o.calibration_url, 1.0, &cal, &error)) {
    if (std::chrono::steady_clock::now() >= give_up) {
      std::fprintf(stderr, "ft_relay: calibration unavailable after %.0f s: %s\n", o.calibration_wait, error.c_str());
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::vector<CommandRecord> commands;
  commands.reserve(1 << 16);
  Mailbox mailbox;
  std::thread rx(receiveLoop, std::cref(o), cal.counts_per_force, cal.counts_per_torque, &mailbox);
  std::thread ctl(controlLoop, std::cref(o), &mailbox, &commands);
  int sig = 0;
  sigwait(&stop, &sig);
  running = false;
  mailbox.close();
  rx.join();
  ctl.join();
  FILE* f = std::fopen(o.out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "ft_relay: cannot write %s: %s\n", o.out.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(f, "# stamp read ready written mono [s]\n");
  for (const CommandRecord& c : commands)
    std::fprintf(f, "%.9f %.9f %.9f %.9f %.9f\n", c.stamp, c.read, c.ready, c.written, c.mono);
  std::fclose(f);
  return 0;
}
