// A simulated ATI Axia80 on loopback: answers RDT requests on UDP (start real-time / buffered, stop, software
// bias), serves netftcalapi.xml over HTTP, and streams a wrench that is constant, played from a CSV file, or
// pushed on sim/ft_wrench (geometry_msgs/WrenchStamped). Faults are injected on sim/ft_fault: silence, loss:P,
// reorder, duplicate, status:0xHEX, truncated, oversized, garbage, restart (the stream counts from 1 again), none.
#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "fuzzy_walker/core/ft/rdt_protocol.h"

namespace rdt = fuzzy_walker::core::rdt;

namespace {

class SimFtSensor {
 public:
  explicit SimFtSensor(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param("port", port_, static_cast<int>(rdt::kPort));
    pnh.param("http_port", http_port_, 18080);
    pnh.param("rate", rate_, 1000.0);
    pnh.param("records_per_packet", records_per_packet_, 10);
    pnh.param("ft_rate", ft_rate_, 7812.0);
    pnh.param("counts_per_force", cpf_, 1e6);
    pnh.param("counts_per_torque", cpt_, 1e6);
    // clock: records at ~rate on the monotonic clock, each the latest wrench (a sensor on the wall clock);
    // wrench: one record per sim/ft_wrench message, on its stamp (a simulated trial: the sensor samples exactly
    // what the virtual user did, when it did it, however the simulated clock and this process are scheduled)
    std::string sampling;
    pnh.param<std::string>("sampling", sampling, "clock");
    if (sampling != "clock" && sampling != "wrench") {
      ROS_FATAL("sim_ft_sensor: ~sampling must be clock or wrench (got %s)", sampling.c_str());
      ros::shutdown();
      return;
    }
    sample_wrenches_ = sampling == "wrench";
    std::vector<double> w;
    if (pnh.getParam("wrench", w) && w.size() == 6)
      for (int i = 0; i < 6; ++i) wrench_[i] = w[i];
    std::string csv;
    if (pnh.getParam("csv", csv)) loadCsv(csv);
    // A synthetic source: announce it (a real base then refuses to move) and go silent for good if a real base
    // is on this master. Nothing streams for the first second, so the announcements cross either way first.
    source_pub_ = nh.advertise<std_msgs::String>("sim/synthetic_source", 1, true);
    std_msgs::String me;
    me.data = "sim_ft_sensor";
    source_pub_.publish(me);
    interface_sub_ = nh.subscribe("base/interface", 2, &SimFtSensor::interfaceCb, this);
    allowed_from_ = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    wrench_sub_ = nh.subscribe("sim/ft_wrench", 100, &SimFtSensor::wrenchCb, this, ros::TransportHints().tcpNoDelay());
    fault_sub_ = nh.subscribe("sim/ft_fault", 10, &SimFtSensor::faultCb, this);
    udp_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(static_cast<uint16_t>(port_));
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    int sndbuf = 4 << 20;
    ::setsockopt(udp_, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof(sndbuf));
    if (::bind(udp_, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) < 0) {
      ROS_FATAL("sim_ft_sensor: cannot bind UDP %d: %s", port_, std::strerror(errno));
      ros::shutdown();
      return;
    }
    running_ = true;
    threads_.emplace_back(&SimFtSensor::udpLoop, this);
    threads_.emplace_back(&SimFtSensor::httpLoop, this);
  }
  ~SimFtSensor() {
    running_ = false;
    for (auto& t : threads_) t.join();
    ::close(udp_);
  }

 private:
  void loadCsv(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      std::array<double, 6> row{};
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream s(line);
      if (s >> row[0] >> row[1] >> row[2] >> row[3] >> row[4] >> row[5]) csv_.push_back(row);
    }
    ROS_INFO("sim_ft_sensor: %zu wrench rows from %s", csv_.size(), path.c_str());
  }
  // The stamp says when the wrench was on the handle (a simulated time in a trial); zero: now.
  void wrenchCb(const geometry_msgs::WrenchStamped::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& f = m->wrench.force;
    const auto& t = m->wrench.torque;
    wrench_ = {f.x, f.y, f.z, t.x, t.y, t.z};
    csv_.clear();
    if (sample_wrenches_ && samples_.size() < 4096) {
      samples_.push_back({m->header.stamp.isZero() ? ros::Time::now().toSec() : m->header.stamp.toSec(), wrench_});
      sample_cv_.notify_one();
    }
  }
  void faultCb(const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    fault_ = m->data;
    ROS_INFO("sim_ft_sensor: fault '%s'", fault_.c_str());
  }

  void udpLoop() {
    sockaddr_in client{};
    socklen_t client_len = sizeof(client);
    bool streaming = false;
    int per_packet = 1;
    uint32_t rdt_seq = 0, ft_seq = 0;
    uint64_t adc_records = 0;  // records since power-up: ft_sequence follows them at ft_rate
    std::array<int32_t, 6> bias{};
    std::size_t csv_row = 0;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<uint8_t> held;  // a packet held back to send after the next one (reorder)
    timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (running_ && ros::ok()) {
      // requests first: they may change the mode at any time
      uint8_t req[64];
      sockaddr_in from{};
      socklen_t from_len = sizeof(from);
      const ssize_t n = ::recvfrom(udp_, req, sizeof(req), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &from_len);
      uint16_t cmd;
      uint32_t count;
      if (n > 0 && rdt::decodeRequest(req, static_cast<std::size_t>(n), &cmd, &count)) {
        client = from;
        client_len = from_len;
        if (cmd == rdt::kStartRealtime || cmd == rdt::kStartBuffered) {
          streaming = true;
          per_packet = cmd == rdt::kStartBuffered ? std::max(1, std::min(40, records_per_packet_)) : 1;
          rdt_seq = 0;  // each stream counts from 1
          clock_gettime(CLOCK_MONOTONIC, &next);
        } else if (cmd == rdt::kStop) {
          streaming = false;
        } else if (cmd == rdt::kSetSoftwareBias) {
          bias = counts(csv_row, {});  // the current reading becomes zero
        }
      }
      if (!streaming || refused_ || std::chrono::steady_clock::now() < allowed_from_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        // a sensor that is not sending has no samples to catch up on: the schedule starts when it sends again,
        // not with a burst of the time it held off
        clock_gettime(CLOCK_MONOTONIC, &next);
        if (sample_wrenches_) {
          std::lock_guard<std::mutex> lock(mutex_);
          samples_.clear();  // not streaming: nothing is sampled
        }
        continue;
      }
      std::vector<Sample> batch;  // sampling on the wrench: the wrenches to send now
      if (sample_wrenches_) {
        std::unique_lock<std::mutex> lock(mutex_);
        sample_cv_.wait_for(lock, std::chrono::milliseconds(2), [this] { return !samples_.empty(); });
        while (!samples_.empty() && static_cast<int>(batch.size()) < per_packet) {
          batch.push_back(samples_.front());
          samples_.pop_front();
        }
        if (batch.empty()) continue;  // back to the requests
      }
      std::string fault;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        fault = fault_;
        if (fault_ == "restart") {  // as after a power cycle: the stream counts from 1 again
          rdt_seq = 0;
          adc_records = 0;
          fault_.clear();
        }
      }
      double loss = 0.0;
      uint32_t status = 0;
      try {
        if (fault.rfind("status:", 0) == 0) status = static_cast<uint32_t>(std::stoul(fault.substr(7), nullptr, 16));
        if (fault.rfind("loss:", 0) == 0) loss = std::stod(fault.substr(5));
      } catch (const std::exception&) {
        ROS_WARN_THROTTLE(1.0, "sim_ft_sensor: cannot parse fault '%s'; ignored", fault.c_str());
        fault.clear();
      }
      const int records = sample_wrenches_ ? static_cast<int>(batch.size()) : per_packet;
      std::vector<uint8_t> packet(records * rdt::kRecordSize);
      for (int i = 0; i < records; ++i) {
        rdt::Record r;
        r.rdt_sequence = ++rdt_seq;
        // the ADC sample this record is, so ft_sequence counts at ft_rate like the sensor's (not rounded per
        // step): from the records sent at `rate`, or from the wrench's own time
        ++adc_records;
        if (sample_wrenches_) {
          if (adc_records == 1) sample_zero_ = batch[i].time;
          ft_seq = 1 + static_cast<uint32_t>(std::llround(std::max(0.0, batch[i].time - sample_zero_) * ft_rate_));
          r.counts = countsOf(batch[i].wrench, bias);
        } else {
          ft_seq = static_cast<uint32_t>(std::llround(static_cast<double>(adc_records) * ft_rate_ / rate_));
          r.counts = counts(csv_row++, bias);
        }
        r.ft_sequence = ft_seq;
        r.status = status;
        rdt::encodeRecord(r, packet.data() + i * rdt::kRecordSize);
      }
      auto send = [&](const std::vector<uint8_t>& p) {
        ::sendto(udp_, p.data(), p.size(), 0, reinterpret_cast<sockaddr*>(&client), client_len);
      };
      if (fault == "silence") {
      } else if (fault.rfind("loss:", 0) == 0) {
        if (u(rng) >= loss) send(packet);
      } else if (fault == "duplicate") {
        send(packet);
        send(packet);
      } else if (fault == "reorder") {
        if (held.empty()) held = packet;
        else {
          send(packet);
          send(held);
          held.clear();
        }
      } else if (fault == "truncated") {
        packet.resize(20);
        send(packet);
      } else if (fault == "oversized") {
        packet.resize(41 * rdt::kRecordSize, 0);
        send(packet);
      } else if (fault == "garbage") {
        for (auto& b : packet) b = static_cast<uint8_t>(rng());
        packet.resize(50);
        send(packet);
      } else {
        send(packet);
      }
      if (sample_wrenches_) continue;  // paced by the wrenches, not the clock
      const long period_ns = static_cast<long>(1e9 * per_packet / rate_);
      next.tv_nsec += period_ns;
      while (next.tv_nsec >= 1000000000) {
        next.tv_nsec -= 1000000000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
  }

  std::array<int32_t, 6> counts(std::size_t row, const std::array<int32_t, 6>& bias) {
    std::array<double, 6> w;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      w = csv_.empty() ? wrench_ : csv_[row % csv_.size()];
    }
    return countsOf(w, bias);
  }

  std::array<int32_t, 6> countsOf(const std::array<double, 6>& w, const std::array<int32_t, 6>& bias) const {
    std::array<int32_t, 6> c{};
    for (int i = 0; i < 6; ++i) c[i] = static_cast<int32_t>(std::lround(w[i] * (i < 3 ? cpf_ : cpt_))) - bias[i];
    return c;
  }

  // A tiny HTTP/1.0 responder for the calibration file (the driver side uses libcurl).
  void httpLoop() {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(static_cast<uint16_t>(http_port_));
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(s, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) < 0 || ::listen(s, 4) < 0) {
      ROS_ERROR("sim_ft_sensor: cannot serve HTTP on %d: %s", http_port_, std::strerror(errno));
      ::close(s);
      return;
    }
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<netftCalibration><calsn>SIM-AXIA80</calsn>"
        << "<calpartnum>SI-150-8</calpartnum><calfamily>Axia</calfamily><calcpf>" << cpf_ << "</calcpf><calcpt>" << cpt_
        << "</calcpt><scfgfu>2</scfgfu><scfgtu>3</scfgtu></netftCalibration>\n";
    while (running_ && ros::ok()) {
      pollfd p{s, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      const int c = ::accept(s, nullptr, nullptr);
      if (c < 0) continue;
      char buf[1024];
      const ssize_t n = ::recv(c, buf, sizeof(buf) - 1, 0);
      const std::string request = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
      std::string reply;
      if (request.rfind("GET /netftcalapi.xml", 0) == 0)
        reply = "HTTP/1.0 200 OK\r\nContent-Type: text/xml\r\nContent-Length: " + std::to_string(xml.str().size()) +
                "\r\n\r\n" + xml.str();
      else
        reply = "HTTP/1.0 404 Not Found\r\nContent-Length: 0\r\n\r\n";
      ::send(c, reply.data(), reply.size(), MSG_NOSIGNAL);
      ::close(c);
    }
    ::close(s);
  }

  int port_{rdt::kPort}, http_port_{18080}, records_per_packet_{10}, udp_{-1};
  double rate_{1000}, ft_rate_{7812}, cpf_{1e6}, cpt_{1e6};
  struct Sample {
    double time;  // [s] when it was on the handle (ROS time: simulated in a trial)
    std::array<double, 6> wrench;
  };
  bool sample_wrenches_{false};
  std::deque<Sample> samples_;  // sampling on the wrench: received, not yet sent
  std::condition_variable sample_cv_;
  double sample_zero_{0.0};  // [s] the time ft_sequence counts from
  std::array<double, 6> wrench_{};
  std::vector<std::array<double, 6>> csv_;
  std::string fault_;
  std::mutex mutex_;
  std::atomic<bool> running_{false};
  std::vector<std::thread> threads_;
  void interfaceCb(const std_msgs::String::ConstPtr& m) {
    if (m->data.rfind("socketcan", 0) != 0 || refused_.exchange(true)) return;
    ROS_FATAL("sim_ft_sensor: REFUSED: a real base (%s) is on this ROS master; the simulated sensor never feeds "
              "the real walker. Stopping.", m->data.c_str());
    ros::shutdown();
  }

  std::atomic<bool> refused_{false};
  std::chrono::steady_clock::time_point allowed_from_;
  ros::Publisher source_pub_;
  ros::Subscriber wrench_sub_, fault_sub_, interface_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_ft_sensor");
  ros::NodeHandle nh, pnh("~");
  SimFtSensor sim(nh, pnh);
  ros::spin();
  return 0;
}
