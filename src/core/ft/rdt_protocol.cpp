#include "fuzzy_walker/core/ft/rdt_protocol.h"

#include <cmath>

namespace fuzzy_walker {
namespace core {
namespace rdt {
namespace {
void put16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v);
}
void put32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v >> 24);
  p[1] = static_cast<uint8_t>(v >> 16);
  p[2] = static_cast<uint8_t>(v >> 8);
  p[3] = static_cast<uint8_t>(v);
}
uint32_t get32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) << 24 | static_cast<uint32_t>(p[1]) << 16 | static_cast<uint32_t>(p[2]) << 8 | p[3];
}
}  // namespace

std::array<uint8_t, 8> encodeRequest(uint16_t command, uint32_t sample_count) {
  std::array<uint8_t, 8> r{};
  put16(&r[0], kHeader);
  put16(&r[2], command);
  put32(&r[4], sample_count);
  return r;
}

bool decodeRequest(const uint8_t* d, std::size_t len, uint16_t* command, uint32_t* sample_count) {
  if (len != 8 || (d[0] << 8 | d[1]) != kHeader) return false;
  *command = static_cast<uint16_t>(d[2] << 8 | d[3]);
  *sample_count = get32(d + 4);
  return true;
}

void encodeRecord(const Record& r, uint8_t* out) {
  put32(out, r.rdt_sequence);
  put32(out + 4, r.ft_sequence);
  put32(out + 8, r.status);
  for (int i = 0; i < 6; ++i) put32(out + 12 + 4 * i, static_cast<uint32_t>(r.counts[i]));
}

Parse decodePacket(const uint8_t* d, std::size_t len, std::vector<Record>* out) {
  out->clear();
  if (len == 0 || len % kRecordSize != 0 || len / kRecordSize > kMaxRecords) return Parse::BadLength;
  for (std::size_t off = 0; off < len; off += kRecordSize) {
    Record r;
    r.rdt_sequence = get32(d + off);
    r.ft_sequence = get32(d + off + 4);
    r.status = get32(d + off + 8);
    for (int i = 0; i < 6; ++i) r.counts[i] = static_cast<int32_t>(get32(d + off + 12 + 4 * i));
    out->push_back(r);
  }
  return Parse::Ok;
}

Wrench scale(const Record& r, double cpf, double cpt) {
  Wrench w;
  for (int i = 0; i < 3; ++i) {
    w.force[i] = r.counts[i] / cpf;
    w.torque[i] = r.counts[3 + i] / cpt;
  }
  return w;
}

std::vector<std::string> statusBitNames(uint32_t status) {
  static const struct { int bit; const char* name; } kBits[] = {
      {0, "temperature out of range"}, {1, "supply voltage out of range"}, {2, "broken gage"}, {3, "busy"},
      {5, "other error"}, {16, "monitor condition latched"}, {27, "gage out of range"}, {28, "simulated error"},
      {29, "calibration checksum error"}, {30, "F/T out of range"}, {31, "error"}};
  std::vector<std::string> names;
  uint32_t known = 0;
  for (const auto& b : kBits) {
    known |= 1u << b.bit;
    if (status & (1u << b.bit)) names.push_back(b.name);
  }
  if (status & ~known) names.push_back("reserved bits set");
  return names;
}

bool statusIsError(uint32_t status) {
  const uint32_t informational = (1u << 3) | (1u << 16);
  return (status & ~informational) != 0;
}

SequenceTracker::Kind SequenceTracker::update(uint32_t seq, uint32_t* lost) {
  if (lost) *lost = 0;
  if (!have_) {
    have_ = true;
    last_ = seq;
    return Kind::First;
  }
  const int32_t d = static_cast<int32_t>(seq - last_);  // modular: survives the uint32 wrap
  // Every stream counts from 1: a 1 that is not the next number is a new stream (the driver restarted it, or
  // the sensor was power-cycled), not a record from the past; treating it as late would drop the whole stream.
  if (seq == 1 && d != 1) {
    ++restarts_;
    last_ = seq;
    return Kind::First;
  }
  if (d == 1) {
    last_ = seq;
    return Kind::InOrder;
  }
  if (d == 0) {
    ++duplicates_;
    return Kind::Duplicate;
  }
  if (d < 0) {
    ++late_;
    return Kind::Late;
  }
  lost_ += static_cast<unsigned long>(d - 1);
  if (lost) *lost = static_cast<uint32_t>(d - 1);
  last_ = seq;
  return Kind::Gap;
}

void SampleClock::anchor(uint32_t ft_sequence, double received) {
  have_ = true;
  base_ = ft_sequence;
  offset_ = received;
  last_sensor_ = 0.0;
  last_received_ = received;
  learning_ = kLearningRecords;
  restartWindow();
  catching_up_ = false;
  rising_ = false;
  above_ = 0;
  jump_pending_ = false;
}

void SampleClock::newest(uint32_t ft_sequence, double received) {
  have_newest_ = true;
  newest_sequence_ = ft_sequence;
  newest_received_ = received;
}

double SampleClock::stamp(uint32_t ft_sequence, double received) {
  // A record of the batch newest() named (read at the same instant, that record following it in one stream):
  // on the wall clock, that newest record bounds this one's delay too, and is the evidence the offset follows.
  // The older records of a batch are no evidence of a larger delay: they were only waiting to be read.
  // A named newest record that would move the offset by more than a re-anchoring jump is no evidence either (a
  // counter that restarted within the batch, a corrupt ft_sequence): the record's own offset is used instead.
  const int32_t behind = static_cast<int32_t>(newest_sequence_ - ft_sequence);
  bool in_batch = !can_stall_ && have_newest_ && received == newest_received_ && behind >= 0 &&
                  behind / ft_rate_ <= kBatchSpan;
  if (!have_) anchor(in_batch ? newest_sequence_ : ft_sequence, received);
  const double sensor_time = static_cast<int32_t>(ft_sequence - base_) / ft_rate_;
  const double newest_offset = received - (sensor_time + behind / ft_rate_);
  in_batch = in_batch && std::fabs(newest_offset - offset_) <= kJump;
  const double offset = in_batch ? newest_offset : received - sensor_time;
  const double jump = offset - offset_;
  const double gap = received - last_received_;  // since the previous record's receipt
  last_received_ = received;
  // A record later than a re-anchoring jump, after a silence at least that long, is what a receive thread
  // descheduled for that long reads first (the rest of its backlog follows in the same batch, each record less
  // late), as well as the first after a receive clock set forward. Re-anchoring on it would stamp the backlog
  // after its receipt (by up to half the silence while the new delay is learnt), so it waits: a backlog drains
  // (the offsets fall back), a clock that was set keeps the new offset for kJumpConfirm.
  if (!can_stall_ && jump > kJump && (jump_pending_ || jump <= gap + kJump)) {
    if (!jump_pending_ || pending_offset_ - offset > kJumpSpread) {
      jump_pending_ = true;  // the first such record, or one of a backlog still draining
      pending_since_ = sensor_time;
      pending_offset_ = offset;
    }
  } else {
    jump_pending_ = false;
  }
  if (jump_pending_ && jump > kJump && sensor_time - pending_since_ < kJumpConfirm) {
    // late until shown otherwise: on the old timeline, which puts it before its receipt; the offset is untouched
    double stamp = sensor_time + offset_;
    if (stamp <= last_) stamp = last_ + 1e-6;
    last_ = stamp;
    last_sensor_ = sensor_time;
    return stamp;
  }
  if (std::fabs(jump) > kJump) {
    // the sensor restarted its counter, or the receive clock stepped (a wall clock set back, or set forward and
    // confirmed above): re-anchor on this record; the stamps jump with it, backwards too
    anchor(ft_sequence, received);
    last_ = received;
    return received;
  }
  // a smaller delay that every record has kept for kPersist: the learnt one is too large, follow it down quickly
  if (offset < offset_) {
    above_ = 0;
    rising_ = false;  // a record this early: the least delay is not larger after all
    if (below_ == 0) {
      below_since_ = sensor_time;
      below_max_ = offset;
    }
    below_max_ = std::max(below_max_, offset);
    ++below_;
    if (sensor_time - below_since_ >= kPersist && below_ >= 10) {
      catching_up_ = true;
      catch_up_to_ = below_max_;
      restartWindow();
    }
  } else if (!can_stall_) {
    restartWindow();
    // a larger delay that every record has kept for kPersist (drift, a receive clock slewed forward by less than
    // a re-anchoring jump): rise to the least of those records' offsets
    if (above_ == 0) {
      above_since_ = sensor_time;
      above_min_ = offset;
    }
    above_min_ = std::min(above_min_, offset);
    ++above_;
    if (sensor_time - above_since_ >= kPersist && above_ >= 10) {
      rising_ = above_min_ > offset_;
      rise_to_ = above_min_;
      above_ = 0;
    }
  }
  if (catching_up_ && offset_ <= catch_up_to_) catching_up_ = false;
  if (offset < offset_) {
    // A smaller delay: the stamps may close up by at most half the sensor time since the last record while the
    // stream's least delay is being learnt (its first records), and by 0.1 % after that (clock drift, as for a
    // larger delay), so a receive clock that stalls (a host clock that stops, a simulated clock delivered late)
    // cannot pull the stamps together: they keep the sensor's spacing.
    // a catch-up after a persistently smaller delay closes up by 5 %: the stamps' rate (what the contact test
    // differentiates against) stays within 5 % of the sensor's, and 0.35 s is corrected in 7 s
    // On a receive clock that cannot stall, a record received this early proves the delay is at most this:
    // followed at once, so no stamp comes after its receipt.
    const double share = !can_stall_ ? 1e300 : learning_ > 0 ? 0.5 : catching_up_ ? kCatchUpShare : 0.001;
    const double max_step = share * std::max(0.0, sensor_time - last_sensor_);
    offset_ = std::max(offset, offset_ - max_step);
  } else if (can_stall_) {
    // on a simulated clock: a larger delay followed slowly (a late packet is not a slower clock)
    restartWindow();
    offset_ += 0.001 * (offset - offset_);
  } else if (rising_) {
    // Only a persistent larger delay, never a late record, moves the offset up: a burst of late records (the
    // receive thread descheduled on a loaded host) would otherwise leave the stamps ahead of their receipt once
    // delivery is prompt again, and the data would look fresher than it is. At kCatchUpShare, like a catch-up.
    offset_ = std::min(rise_to_, offset_ + kCatchUpShare * std::max(0.0, sensor_time - last_sensor_));
    if (offset_ >= rise_to_) rising_ = false;
  }
  if (learning_ > 0) --learning_;
  const double spacing = std::max(0.0, sensor_time - last_sensor_);
  last_sensor_ = sensor_time;
  double stamp = sensor_time + offset_;
  if (!can_stall_ && stamp < last_ + 0.5 * spacing) {
    // the offset fell by more than the sensor's spacing (the last batch's newest record was late, this one is
    // not): close up on the sensor's timeline at half its pace, never past this record's receipt
    stamp = std::min(last_ + 0.5 * spacing, received);
  }
  if (stamp <= last_) {
    // records read in one batch can both lower the offset and land on the same instant; keep the order
    stamp = last_ + 1e-6;
  }
  last_ = stamp;
  return stamp;
}

}  // namespace rdt
}  // namespace core
}  // namespace fuzzy_walker
