// libFuzzer target: arbitrary UDP payloads into the RDT packet decoder, sequence tracker and status decoding.
// Build and run: scripts/fuzz.sh rdt (clang, ASan + UBSan, 1,000,000 runs).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzzy_walker/core/ft/rdt_protocol.h"

using namespace fuzzy_walker::core;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static rdt::SequenceTracker tracker;
  std::vector<rdt::Record> records;
  if (rdt::decodePacket(data, size, &records) != rdt::Parse::Ok) return 0;
  for (const rdt::Record& r : records) {
    tracker.update(r.rdt_sequence);
    rdt::statusBitNames(r.status);
    const rdt::Wrench w = rdt::scale(r, 1e6, 1e6);
    for (double x : w.force)
      if (!std::isfinite(x)) __builtin_trap();  // finite counts must give finite forces
  }
  uint16_t cmd;
  uint32_t n;
  rdt::decodeRequest(data, size, &cmd, &n);
  return 0;
}
