#pragma once
// ATI Net F/T / Ethernet Axia80 Raw Data Transfer (RDT) over UDP port 49152, big-endian. ROS-free.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fuzzy_walker {
namespace core {
namespace rdt {

constexpr uint16_t kPort = 49152;
constexpr uint16_t kHeader = 0x1234;
constexpr uint16_t kStop = 0x0000;
constexpr uint16_t kStartRealtime = 0x0002;  // one record per packet
constexpr uint16_t kStartBuffered = 0x0003;  // 1-40 records per packet
constexpr uint16_t kStartMultiUnit = 0x0004;
constexpr uint16_t kResetThreshold = 0x0041;
constexpr uint16_t kSetSoftwareBias = 0x0042;
constexpr std::size_t kRecordSize = 36;
constexpr std::size_t kMaxRecords = 40;

/// The 8-byte request: header, command, sample count (0 = infinite). All 32 bits of the count are sent
/// (the public ROS drivers write the low 16 bits twice).
std::array<uint8_t, 8> encodeRequest(uint16_t command, uint32_t sample_count = 0);
/// Parses a request (used by the simulated sensor). False unless it is 8 bytes with the 0x1234 header.
bool decodeRequest(const uint8_t* data, std::size_t len, uint16_t* command, uint32_t* sample_count);

struct Record {
  uint32_t rdt_sequence{0};  // position in the current stream, from 1; a gap is a lost packet
  uint32_t ft_sequence{0};   // the sensor's internal sample counter (ADC rate)
  uint32_t status{0};        // 0 = healthy
  std::array<int32_t, 6> counts{};  // Fx Fy Fz Tx Ty Tz
};

void encodeRecord(const Record& r, uint8_t* out36);

enum class Parse { Ok, BadLength };
/// A packet is 1..40 records back to back; any other length (0, truncated, oversized, not a multiple of 36)
/// is BadLength and nothing is decoded.
Parse decodePacket(const uint8_t* data, std::size_t len, std::vector<Record>* out);

/// Counts to N and N m: F = counts / cpf, T = counts / cpt (cpf, cpt from the sensor's netftcalapi.xml).
struct Wrench {
  std::array<double, 3> force{}, torque{};
};
Wrench scale(const Record& r, double counts_per_force, double counts_per_torque);

/// Status word bits (ATI manual 9610-05 4.8): name for each set bit.
std::vector<std::string> statusBitNames(uint32_t status);
/// True when a bit that means the data cannot be trusted is set (everything but busy and the latched monitor flag).
bool statusIsError(uint32_t status);

/// Classifies rdt_sequence numbers as they arrive (uint32 wrap-around handled). A 1 out of turn starts a new
/// stream (First), since the sensor numbers every stream from 1.
class SequenceTracker {
 public:
  enum class Kind { First, InOrder, Gap, Duplicate, Late };
  /// `lost` gets the number of records skipped for a Gap.
  Kind update(uint32_t rdt_sequence, uint32_t* lost = nullptr);
  void reset() { have_ = false; }
  unsigned long lost() const { return lost_; }
  unsigned long duplicates() const { return duplicates_; }
  unsigned long late() const { return late_; }
  unsigned long restarts() const { return restarts_; }
  uint32_t last() const { return last_; }

 private:
  bool have_{false};
  uint32_t last_{0};
  unsigned long lost_{0}, duplicates_{0}, late_{0}, restarts_{0};
};

/// Stamps records on the sensor's own sample clock instead of their jittery arrival: the time of ft_sequence
/// (counted at the ADC rate) plus the smallest receive delay seen recently. Times [s] on the caller's receive
/// clock.
///
/// On a receive clock that cannot stall (the host's wall clock), a smaller delay is followed at once: a record
/// cannot be received before it was sampled, so no stamp comes after its record's receipt. newest(), told the
/// newest record of a batch before the batch is stamped, lowers the offset first, so a batch's older records
/// stay on the sensor's spacing rather than bunch on its receipt.
///
/// On one that can stall (a simulated clock, delivered late), a smaller delay may be the clock lagging: it is
/// followed by at most half the sensor time that passed over the first records (learning the least delay), then
/// by at most 0.1 % of it, so the stamps keep the sensor's spacing. One that every record keeps for kPersist of
/// sensor time (a start-up on a loaded host learnt too large a delay) is followed by up to kCatchUpShare of the
/// sensor time, down to the largest of those records' offsets; a stall shorter than kPersist never qualifies. A
/// larger delay is followed at 0.1 % per record, and a jump of more than kJump re-anchors at once. This is the
/// estimate the simulated trials were made with, unchanged.
///
/// On the wall clock, a larger delay moves the offset only once every batch has kept it for kPersist (clock
/// drift; never a burst of late records, which would leave the stamps ahead of their receipt once delivery is
/// prompt again): then up to the least of those offsets, by up to kCatchUpShare of the sensor time. A jump of
/// more than kJump re-anchors (a sensor that restarted its counter, a receive clock that was set); one to a
/// larger offset that a silence as long could explain only once it holds for kJumpConfirm (a backlog read after
/// the receive thread was descheduled drains instead, and is stamped as late). Between re-anchors the stamps
/// strictly increase.
class SampleClock {
 public:
  explicit SampleClock(double ft_rate_hz = 7812.0, bool receive_clock_can_stall = false)
      : ft_rate_(ft_rate_hz > 0 ? ft_rate_hz : 7812.0), can_stall_(receive_clock_can_stall) {}
  double stamp(uint32_t ft_sequence, double received);
  /// The newest record (largest ft_sequence) of the batch about to be stamped, all read at `received`; used for
  /// the batch's records stamped with that same `received`, also across a restart().
  void newest(uint32_t ft_sequence, double received);
  /// A new stream (numbered from 1 again): anchor on its first record.
  void restart() { have_ = false; }

 private:
  void anchor(uint32_t ft_sequence, double received);
  double ft_rate_;
  bool can_stall_;
  static constexpr int kLearningRecords = 100;
  static constexpr double kPersist = 0.5;  // [s] of sensor time, shorter than a re-anchoring jump could build
  static constexpr double kCatchUpShare = 0.05;  // stamps then advance at >= 95 % of the sensor's pace
  void restartWindow() { below_ = 0; }
  bool have_{false};
  uint32_t base_{0};
  double offset_{0}, last_{-1e300}, last_sensor_{0};
  int learning_{0};
  // the records since the last one at or above the offset: how many, since when, their largest offset
  long below_{0};
  double below_since_{0}, below_max_{0};
  bool catching_up_{false};
  double catch_up_to_{0};  // the offset the catch-up ends at
  // the records since the last one below the offset: how many, since when, their least offset; and the rise
  long above_{0};
  double above_since_{0}, above_min_{0};
  bool rising_{false};
  double rise_to_{0};  // the offset the rise ends at
  // a jump to a larger offset awaiting confirmation: since when (sensor time), from which offset
  static constexpr double kJump = 0.5;          // [s] an offset change this large re-anchors
  static constexpr double kJumpConfirm = 0.05;  // [s] of sensor time a larger offset must hold to re-anchor
  static constexpr double kJumpSpread = 0.02;   // [s] a fall of the offset beyond this: a backlog draining
  bool jump_pending_{false};
  double pending_since_{0}, pending_offset_{0}, last_received_{0};
  static constexpr double kBatchSpan = 30.0;  // [s] of sensor time one batch can plausibly span
  bool have_newest_{false};
  uint32_t newest_sequence_{0};
  double newest_received_{0};
};

}  // namespace rdt
}  // namespace core
}  // namespace fuzzy_walker
