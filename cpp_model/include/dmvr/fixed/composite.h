// Front-to-back compositing with early ray termination, and maximum intensity projection
// (docs/interfaces.md §8.7). Integers only.
#pragma once

#include <array>
#include <cstdint>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/illuminate.h"

namespace dmvr {

// The ray's accumulators, u(Q+1).Q in [0, 2^Q]: premultiplied colour and opacity.
struct Accumulator {
  int64_t colour[3] = {0, 0, 0};
  int64_t opacity = 0;
  bool operator==(const Accumulator&) const = default;
};

// One sample, colour u(C+1).C, alpha u(A+1).A: wgt = asr_rnd((2^Q - Acc)·a, A);
// Col_i = min(2^Q, Col_i + asr_rnd(wgt·c_i, C)); Acc = min(2^Q, Acc + wgt).
// Returns true when the ray must stop: Acc >= ERT after this sample.
bool composite(Accumulator& acc, const ShadedSample& sample, const FrameRegisters& regs);

// Pixel channel asr_rnd(Col_i·255, Q).
std::array<uint8_t, 3> composite_pixel(const Accumulator& acc, const Formats& f);

// MIP: the largest interpolated density of the ray (u(D+W).W; -1 when the ray had no sample,
// giving black) is classified (§8.5, the table holding uncorrected opacity) and each pixel
// channel is asr_rnd(c_i·a·255, C + A).
std::array<uint8_t, 3> mip_pixel(int64_t largest_density, const FrameRegisters& regs);

}  // namespace dmvr
