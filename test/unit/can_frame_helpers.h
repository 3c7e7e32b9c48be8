#pragma once
// Test helper: a CAN frame from an id and its bytes (the DLC is the number of bytes).
#include <initializer_list>

#include "fuzzy_walker/core/base/ranger_protocol.h"

inline fuzzy_walker::io::CanFrame frame(uint32_t id, std::initializer_list<uint8_t> bytes) {
  fuzzy_walker::io::CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(bytes.size());
  int i = 0;
  for (uint8_t b : bytes) f.data[i++] = b;
  return f;
}
