// ATI Axia80 / Net F/T driver over RDT (UDP 49152): a receive thread streams every record at the sensor's
// rate, with sequence tracking, calibration from the sensor's XML, tare, diagnostics and a healthy signal.
// With ~handle_stage the same thread also computes the handle quantities (HandleStage, named handle_stage as the
// HandleStage nodelet is), so a record reaches ft/handle without a hop through a callback queue; ft/raw is then
// built only while someone subscribes.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>


#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <thread>
#include <vector>

#include "fuzzy_walker/SampleReceipts.h"
#include "fuzzy_walker/core/ft/rdt_protocol.h"
#include "fuzzy_walker/core/ft/wrench_tare.h"
#include "fuzzy_walker/io/netft_calibration.h"
#include "fuzzy_walker/io/rdt_client.h"
#include "fuzzy_walker/io/realtime.h"
#include "fuzzy_walker/ros/conversions.h"
#include "fuzzy_walker/ros/watchdog_clock.h"
#include "fuzzy_walker/ros/handle_stage.h"

namespace fuzzy_walker {

namespace rdt = core::rdt;

class FtDriverNodelet : public nodelet::Nodelet {
 public:
  ~FtDriverNodelet() override {
    running_ = false;
    if (rx_.joinable()) rx_.join();
    if (client_.isOpen()) client_.send(rdt::kStop);  // leave the sensor quiet, unlike the public drivers
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string mode, tare_mode;
    pnh.param<std::string>("address", address_, "192.168.1.1");
    pnh.param("port", port_, static_cast<int>(rdt::kPort));
    pnh.param<std::string>("mode", mode, "realtime");
    pnh.param<std::string>("tare_mode", tare_mode, "software");
    pnh.param<std::string>("calibration_url", calibration_url_, "http://" + address_ + "/netftcalapi.xml");
    pnh.param("counts_per_force", cal_.counts_per_force, 0.0);
    pnh.param("counts_per_torque", cal_.counts_per_torque, 0.0);
    pnh.param<std::string>("frame_id", frame_id_, "ft_sensor");
    pnh.param("decimation", decimation_, 1);
    pnh.param("timeout", timeout_, 0.1);  // [s] silence this long is unhealthy: a few packets, not a stall of this host
    pnh.param("ft_rate", ft_rate_, 7812.0);
    pnh.param("realtime_priority", realtime_priority_, 0);  // SCHED_FIFO of the receive thread; 0: normal
    pnh.param("tare_samples", tare_samples_, 100);
    pnh.param("rcvbuf", rcvbuf_, 4 << 20);
    pnh.param("handle_stage", handle_stage_, false);
    pnh.param("coalesce", coalesce_, true);
    pnh.param("coalesce_margin", coalesce_margin_, 0.0015);
    if ((mode != "realtime" && mode != "buffered") || (tare_mode != "software" && tare_mode != "host") ||
        decimation_ < 1 || !(timeout_ > 0.0) || !(ft_rate_ > 0.0) || tare_samples_ < 1 || port_ <= 0 || port_ > 65535 ||
        !std::isfinite(cal_.counts_per_force) || !std::isfinite(cal_.counts_per_torque) || cal_.counts_per_force < 0 ||
        cal_.counts_per_torque < 0 || !(coalesce_margin_ >= 0.0005 && coalesce_margin_ <= 0.01)) {
      NODELET_FATAL("ft_driver: bad parameters (mode realtime|buffered, tare_mode software|host, decimation >= 1, "
                    "timeout > 0 s, ft_rate > 0 Hz, counts_per_* >= 0, coalesce_margin 0.0005-0.01 s); not starting: "
                    "ft/healthy stays false");
      return;
    }
    // The real sensor runs on real clocks: its silence watchdog and stamps on a simulated clock (a bag played with
    // --clock, a shared roscore after a simulation) could stand still with the clock while the sensor streams on.
    if (ros::Time::isSimTime() && !isLoopback(address_)) {
      NODELET_FATAL("ft_driver: /use_sim_time is true, but %s is a real sensor: refusing to start (walker.launch sets "
                    "/use_sim_time false; on a shared master, set it false and restart): ft/healthy stays false",
                    address_.c_str());
      return;
    }
    start_command_ = mode == "buffered" ? rdt::kStartBuffered : rdt::kStartRealtime;
    // a simulated clock can lag the sensor's records (delivered late), the wall clock cannot
    clock_ = rdt::SampleClock(ft_rate_, ros::Time::isSimTime());
    tare_.setSamples(static_cast<std::size_t>(tare_samples_));
    software_tare_ = tare_mode == "software";
    if (handle_stage_) {
      ros::NodeHandle stage_nh(nh, "handle_stage");  // the stage's name wherever it runs
      std::string why;
      stage_.reset(new HandleStage);
      if (!stage_->init(nh, stage_nh, &why)) {
        NODELET_FATAL("ft_driver: the handle stage (handle_stage): %s; not starting: ft/healthy stays false", why.c_str());
        stage_.reset();
        return;
      }
    }
    // Waking once per ft/handle window rather than once per datagram needs the samples' stamps on the clock this
    // thread sleeps by: the wall clock. Under a simulated clock, whose pace differs from the wall's, it is off.
    if (coalesce_ && (!stage_ || ros::Time::isSimTime())) {
      NODELET_INFO("ft_driver: ~coalesce off (%s)", stage_ ? "simulated clock" : "no handle stage in this thread");
      coalesce_ = false;
    }
    if (!openSocket()) return;
    pub_ = nh.advertise<geometry_msgs::WrenchStamped>("ft/raw", 200);
    healthy_pub_ = nh.advertise<std_msgs::Bool>("ft/healthy", 2, true);
    receipt_pub_ = nh.advertise<SampleReceipts>("ft/receipts", 20);
    tare_srv_ = nh.advertiseService("ft/sensor_tare", &FtDriverNodelet::tare, this);
    updater_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    updater_->setHardwareID("netft@" + address_);
    updater_->add("ft_sensor", this, &FtDriverNodelet::diagnose);
    running_ = true;
    rx_ = std::thread(&FtDriverNodelet::receiveLoop, this);  // calibration fetch and streaming never block onInit
    diag_timer_ = nh.createSteadyTimer(ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->update(); });
  }

  bool openSocket() {
    std::string error;
    if (!client_.open(address_, port_, rcvbuf_, &error)) {
      NODELET_FATAL("ft_driver: %s; not starting", error.c_str());
      return false;
    }
    return true;
  }

  bool sendCommand(uint16_t command) { return client_.send(command); }

  // A simulated sensor answers on loopback (127.0.0.0/8, localhost); anything else is a real one.
  static bool isLoopback(const std::string& address) {
    return address == "localhost" || address.rfind("127.", 0) == 0 || address == "::1";
  }

  // Silence is judged on the watchdog clock (watchdog_clock.h): monotonic on the walker, so a wall-clock step cannot
  // make a silent sensor look alive; the simulated clock in a simulation, where the simulated sensor's records
  // follow it, so a stall of the simulation (its clock stands still too) is no silence. The stamps of the records
  // are ROS time (the wall clock on the walker), placed on the sensor's sample clock.
  static double monoNow() { return watchdogNow(); }
  static double wallNow() { return ros::Time::now().toSec(); }

  void receiveLoop() {
    if (realtime_priority_ > 0) {
      std::string why;
      if (io::setRealtimePriority(realtime_priority_, &why)) NODELET_INFO("ft_driver: receive thread at %s", io::currentScheduling().c_str());
      else NODELET_WARN("ft_driver: receive thread stays at normal priority: %s", why.c_str());
    }
    if (cal_.counts_per_force <= 0 || cal_.counts_per_torque <= 0) {
      std::string error;
      io::NetFtCalibration fetched;
      while (running_ && !io::fetchNetFtCalibration(calibration_url_, 1.0, &fetched, &error)) {
        NODELET_ERROR_THROTTLE(5.0, "ft_driver: calibration unavailable (%s); set ~counts_per_force and "
                               "~counts_per_torque to override. Retrying.", error.c_str());
        for (int i = 0; i < 20 && running_; ++i) {
          healthTick();  // unhealthy, said at the heartbeat's rate
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      }
      if (!running_) return;
      if (cal_.counts_per_force <= 0) cal_.counts_per_force = fetched.counts_per_force;
      if (cal_.counts_per_torque <= 0) cal_.counts_per_torque = fetched.counts_per_torque;
      NODELET_INFO("ft_driver: calibration from %s: %g counts/N, %g counts/N m", calibration_url_.c_str(),
                   cal_.counts_per_force, cal_.counts_per_torque);
    }
    calibrated_ = true;
    client_.drain();  // old datagrams would only add latency
    std::vector<rdt::Record> records;
    double last_start = -1e9;
    while (running_) {
      const double now = monoNow();
      // (re)start streaming: at start-up and whenever the sensor went silent (power cycle, cable)
      if (now - last_record_.load() > timeout_ * 4 && now - last_start > 0.5) {
        client_.send(start_command_);
        last_start = now;
      }
      records.clear();
      unsigned long malformed = 0;
      // The health is judged here, at most every kHealthPeriod, not on a timer of the callback queue: a 200 Hz
      // timer cost three thread wake-ups per tick; this thread is awake for every packet anyway, and the short
      // poll keeps judging a silent sensor at the same rate.
      int got = client_.receive(static_cast<int>(kHealthPeriod * 1000), &records, &malformed);
      // A full read means more may be waiting (a backlog after this thread was descheduled): read it all before
      // stamping, so the clock sees the newest sample first and places the older ones behind it.
      for (int more = got; more >= io::RdtClient::kBatch && records.size() < kMaxBacklog;) {
        more = client_.receive(0, &records, &malformed);
        got += more;
      }
      if (got > 0) {
        const double received = wallNow(), arrived = monoNow();
        malformed_ += malformed;
        // the batch's newest sample first: on the wall clock it bounds the receive delay of all of them
        if (!records.empty()) {
          uint32_t newest = records.front().ft_sequence;
          for (const rdt::Record& r : records) {
            if (static_cast<int32_t>(r.ft_sequence - newest) > 0) newest = r.ft_sequence;
          }
          clock_.newest(newest, received);
        }
        for (const rdt::Record& r : records) handle(r, received, arrived);
        ++reads_;
      }
      const double now_health = monoNow();
      if (now_health - last_health_ >= kHealthPeriod || now_health < last_health_) {
        last_health_ = now_health;
        healthTick();
      }
      if (got > 0 && coalesce_) coalesce();
    }
  }

  // ~coalesce: after a read, sleep until coalesce_margin before the sample that closes the current ft/handle
  // window is due, at most one window (and 10 ms, so the silence watchdog still judges within timeout + 10 ms).
  // The datagrams in between wait in the socket (rcvbuf) and are read in one recvmmsg; the closing sample is
  // then read as it arrives, by the poll, so a command's data is no older. At 1 kHz and 100 Hz this is about
  // four reads a window instead of ten (ft_driver_handle.test: 800 for 2,000 records).
  void coalesce() {
    // the due stamp is at most one window past the newest sample, so the sleep is at most a window
    const double sleep = core::coalesceSleep(stage_->nextDue(), wallNow(), coalesce_margin_, kMaxCoalesceSleep);
    if (sleep <= 0.0) return;
    ++coalesced_;
    std::this_thread::sleep_for(std::chrono::duration<double>(sleep));
  }

  // received: ROS time (for the stamp); arrived: the monotonic clock (for the silence watchdog)
  void handle(const rdt::Record& r, double received, double arrived) {
    uint32_t lost = 0;
    rdt::SequenceTracker::Kind kind;
    {
      std::lock_guard<std::mutex> lock(tracker_mutex_);  // diagnostics read the counters from another thread
      kind = tracker_.update(r.rdt_sequence, &lost);
    }
    if (kind == rdt::SequenceTracker::Kind::Duplicate || kind == rdt::SequenceTracker::Kind::Late) return;
    if (kind == rdt::SequenceTracker::Kind::First && r.rdt_sequence == 1) clock_.restart();
    // a new stream (the sensor power-cycled or the stream was started again) may carry another bias
    if (kind == rdt::SequenceTracker::Kind::First && stage_) stage_->streamRestarted("a new RDT stream");
    status_ = r.status;
    last_record_ = arrived;
    ++records_;
    const rdt::Wrench w = rdt::scale(r, cal_.counts_per_force, cal_.counts_per_torque);
    core::Wrench6 v;
    {
      std::lock_guard<std::mutex> lock(tare_mutex_);  // the tare service runs on another thread
      if (!tare_.apply({w.force[0], w.force[1], w.force[2], w.torque[0], w.torque[1], w.torque[2]}, &v)) return;
    }
    // On the sensor's sample clock, also under a simulated clock: a simulated sensor then counts its samples on
    // that clock (sim_ft_sensor ~sampling wrench), so its records keep their spacing however late they arrive.
    const ros::Time stamp(clock_.stamp(r.ft_sequence, received));
    if (rdt::statusIsError(r.status) || ++decimation_count_ % decimation_ != 0) return;  // never publish suspect data
    ++published_;
    const bool handle_out = stage_ && stage_->process(v, stamp, frame_id_);
    // HandleStage subscribes when it does the handle stage; otherwise ft/raw is for tools and recordings only
    if (pub_.getNumSubscribers() > 0) pub_.publish(wrenchMsg(v, stamp, frame_id_));
    // Monitoring only: when the stack had the samples whose stamps a command can carry (with the stage, those
    // that closed an ft/handle message; without it, every published one). After the control path's publish.
    if (!handle_out && stage_) return;
    if (receipt_pub_.getNumSubscribers() > 0) addReceipt(stamp, received, arrived);
    else receipts_.reset();  // a later subscriber gets no entries from before it came
  }

  // Batched: one message per kReceiptBatch receipts, or kReceiptAge after the oldest, so a benchmark's probe
  // wakes its subscriber a few times a second instead of with every pass of the control path.
  void addReceipt(const ros::Time& stamp, double received, double arrived) {
    if (!receipts_) {
      receipts_.reset(new SampleReceipts);
      receipts_->stamps.reserve(kReceiptBatch);
      receipts_->received.reserve(kReceiptBatch);
      receipts_first_ = arrived;
    }
    receipts_->stamps.push_back(stamp);
    receipts_->received.push_back(ros::Time(received));
    if (receipts_->stamps.size() < kReceiptBatch && arrived - receipts_first_ < kReceiptAge) return;
    receipts_->header.stamp = stamp;
    receipts_->header.frame_id = frame_id_;
    SampleReceipts::ConstPtr out = receipts_;
    receipts_.reset();
    receipt_pub_.publish(out);
  }

  bool tare(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    if (software_tare_) {
      res.success = sendCommand(rdt::kSetSoftwareBias);
      res.message = res.success ? "software bias (0x0042) sent to the sensor" : "could not send 0x0042";
      return true;
    }
    std::lock_guard<std::mutex> lock(tare_mutex_);
    std::string why;
    res.success = tare_.tare(&why);
    res.message = res.success ? "host bias set from " + std::to_string(tare_.samples()) + " samples" : why;
    return true;
  }

  // On the receive thread only (the state below is that thread's).
  void healthTick() {
    const double silence = monoNow() - last_record_.load();
    const bool healthy = calibrated_ && silence <= timeout_ && !rdt::statusIsError(status_.load());
    // The heartbeat period is in ROS time, the clock the safety supervisor judges freshness by: under a
    // simulated clock running faster than the wall, a wall-time heartbeat would look stale.
    const double t = ros::Time::now().toSec();
    if (healthy != last_healthy_ || !have_healthy_ || t - last_heartbeat_ >= 0.1 || t < last_heartbeat_) {
      last_heartbeat_ = t;
      std_msgs::Bool::Ptr b(new std_msgs::Bool);
      b->data = healthy;
      healthy_pub_.publish(std_msgs::Bool::ConstPtr(b));
      if (have_healthy_ && healthy != last_healthy_) {
        if (healthy) NODELET_INFO("ft_driver: streaming");
        else NODELET_WARN("ft_driver: unhealthy (%s)", silence > timeout_ ? "silent" : "status error");
      }
    }
    have_healthy_ = true;
    last_healthy_ = healthy;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    const double now = monoNow();
    const uint32_t status = status_.load();
    const double since = now - last_record_.load();
    const unsigned long records = records_.load();
    const double rate = now > last_diag_ ? (records - last_records_) / (now - last_diag_) : 0.0;
    last_diag_ = now;
    last_records_ = records;
    if (!calibrated_) d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no calibration (" + calibration_url_ + ")");
    else if (since > timeout_) d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no data");
    else if (rdt::statusIsError(status)) d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "sensor status error");
    else d.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming");
    d.addf("rate_hz", "%.1f", rate);
    d.add("records", records);
    d.add("passed_on", published_.load());  // to ft/raw or the handle stage
    {
      std::lock_guard<std::mutex> lock(tracker_mutex_);
      d.add("lost", tracker_.lost());
      d.add("duplicates", tracker_.duplicates());
      d.add("out_of_order", tracker_.late());
      d.add("stream_restarts", tracker_.restarts());
    }
    d.add("malformed_packets", malformed_.load());
    d.add("socket_reads", reads_.load());  // wake-ups that read data; with ~coalesce about 4 per ft/handle message
    d.add("coalesced_sleeps", coalesced_.load());
    d.addf("status_word", "0x%08x", status);
    std::string bits;
    for (const std::string& b : rdt::statusBitNames(status)) bits += (bits.empty() ? "" : ", ") + b;
    d.add("status_bits", bits.empty() ? "none" : bits);
    d.addf("time_since_last_sample_s", "%.4f", since > 1e8 ? -1.0 : since);
  }

  std::string address_, calibration_url_, frame_id_;
  int port_{rdt::kPort}, decimation_{1}, tare_samples_{100}, rcvbuf_{4 << 20}, realtime_priority_{0};
  double timeout_{0.1}, ft_rate_{7812.0};
  uint16_t start_command_{rdt::kStartRealtime};
  bool software_tare_{true};
  io::NetFtCalibration cal_;
  std::atomic<bool> running_{false}, calibrated_{false};
  std::thread rx_;
  rdt::SequenceTracker tracker_;
  std::mutex tracker_mutex_;
  std::atomic<uint32_t> status_{0};
  std::atomic<double> last_record_{-1e9};
  std::atomic<unsigned long> records_{0}, published_{0}, malformed_{0}, reads_{0}, coalesced_{0};
  bool coalesce_{true};
  double coalesce_margin_{0.0015};  // [s]
  static constexpr double kMaxCoalesceSleep = 0.01;  // [s]
  unsigned long decimation_count_{0}, last_records_{0};
  bool have_healthy_{false}, last_healthy_{false};
  double last_diag_{0}, last_heartbeat_{-1e9};
  io::RdtClient client_;
  rdt::SampleClock clock_;
  std::mutex tare_mutex_;
  core::WrenchTare tare_;
  bool handle_stage_{false};
  std::unique_ptr<HandleStage> stage_;  // ~handle_stage: the handle quantities in the receive thread
  ros::Publisher pub_, healthy_pub_, receipt_pub_;
  SampleReceipts::Ptr receipts_;  // the batch being filled (receive thread only)
  double receipts_first_{0.0};    // [s] monotonic arrival of its oldest entry
  static constexpr std::size_t kReceiptBatch = 50;
  static constexpr double kReceiptAge = 0.5;  // [s]
  static constexpr std::size_t kMaxBacklog = 8192;  // records read before stamping, about 1 s at 7812 Hz
  ros::ServiceServer tare_srv_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::SteadyTimer diag_timer_;
  static constexpr double kHealthPeriod = 0.005;  // [s] how often the receive thread judges the health
  double last_health_{-1e9};
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::FtDriverNodelet, nodelet::Nodelet)
