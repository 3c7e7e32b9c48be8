#pragma once
// One classic CAN 2.0 data frame with a standard (11-bit) id, as every bus (io/can_bus.h) and every protocol
// codec (core/base/ranger_protocol.h) exchanges it. Plain data: no OS, no ROS.
#include <array>
#include <cstdint>

namespace fuzzy_walker {
namespace io {

struct CanFrame {
  uint32_t id{0};                // standard id, 0x000-0x7FF
  uint8_t dlc{0};                // data length, 0-8
  std::array<uint8_t, 8> data{};  // bytes beyond dlc are zero
};

}  // namespace io
}  // namespace fuzzy_walker
