// One ray's result as every model hands it to the frame loop. Integers only (the fixed
// datapath returns it).
#pragma once

#include <array>
#include <cstdint>

namespace dmvr {

struct PixelResult {
  std::array<uint8_t, 3> rgb{};
  uint64_t samples = 0;     // composited (every lattice sample for MIP)
  bool terminated = false;  // stopped by early ray termination before its last sample
  uint64_t skipped = 0;     // leaped over (space leaping), not composited
};

}  // namespace dmvr
