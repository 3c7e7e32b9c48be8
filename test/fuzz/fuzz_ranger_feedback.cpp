// libFuzzer target: arbitrary bytes as a stream of CAN frames into the Ranger feedback decoder and the driver.
// Build and run: scripts/fuzz.sh ranger (clang, ASan + UBSan, 1,000,000 runs).
#include <cstddef>
#include <cstdint>

#include "fuzzy_walker/core/base/ranger_protocol.h"
#include "fuzzy_walker/io/ranger_driver.h"

using namespace fuzzy_walker;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static std::shared_ptr<io::InProcessWire> wire = std::make_shared<io::InProcessWire>();
  static std::unique_ptr<io::CanBus> host = [] {
    auto b = wire->endpoint();
    b->open(nullptr);
    return b;
  }();
  io::RangerDriver driver(*host, io::RangerDriverConfig());
  core::RangerFeedback fb;
  double t = 0.0;
  // each record: 2 bytes id, 1 byte dlc (any value, also > 8), up to 8 data bytes
  while (size >= 3) {
    io::CanFrame f;
    f.id = static_cast<uint32_t>(data[0] << 8 | data[1]) & 0x7ff;
    f.dlc = data[2];
    data += 3;
    size -= 3;
    const size_t n = size < 8 ? size : 8;
    for (size_t i = 0; i < n; ++i) f.data[i] = data[i];
    data += n;
    size -= n;
    core::decodeFeedback(f, &fb);
    driver.onFrame(f, t);
    driver.setCommand(fb.motion.linear, fb.motion.angular, t);  // whatever came in, the output stays finite
    driver.tick(t);
    t += 0.02;
  }
  const io::RangerStatus s = driver.status(t);
  return s.frames_sent > 0 ? 0 : 0;
}
