// The surface normal unit (docs/interfaces.md §8.6): from the interpolated gradient, the unit
// normal against it and the gradient magnitude, both through the rsqrt of §8.2. Illumination
// uses the normal, classification's gradient-magnitude modulation the magnitude. Integers only.
#pragma once

#include <cstdint>

#include "dmvr/fixed/frame_registers.h"

namespace dmvr {

struct SurfaceNormal {
  int64_t g2 = 0;            // Σ g_i², exact (2W fraction bits)
  int64_t n[3] = {0, 0, 0};  // s(NF+2).NF; zero when g2 = 0
  int64_t magnitude = 0;     // |g|, u.W like the gradient
  bool operator==(const SurfaceNormal&) const = default;
};

// gradient: s(G+W).W from interpolation. g2 = 0 gives n = 0 and magnitude 0; otherwise, with
// (y, k) = rsqrt(g2), n_i = -asr_rnd(g_i·y, R + k - NF) and magnitude = asr_rnd(-Σ g_i·n_i, NF).
SurfaceNormal surface_normal(const int64_t gradient[3], const FrameRegisters& regs);

}  // namespace dmvr
