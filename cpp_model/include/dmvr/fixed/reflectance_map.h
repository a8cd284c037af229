// The reflectance-map variant of the illumination (docs/interfaces.md §8.6): the interpolated
// gradient selects a cube-map face and a position in it through one rsqrt (of the major
// component, not of |g|²), and a bilinear blend of four entries (read in one cycle from four
// interleaved memories) gives the two lighting factors. Integers only.
#pragma once

#include <cstdint>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/illuminate.h"

namespace dmvr {

// The factors at gradient g (s(G+W).W, g != 0): a = the axis of the largest |g_a| (ties to the
// lower), face 2a + (g_a > 0), (y, k) = rsqrt(g_a²); face coordinates u = asr_rnd(-g_b·y,
// R + k - NF), v likewise with g_c (b, c = a+1, a+2 mod 3); x = clamp((u + 2^NF)·2^(M-1), 0,
// 2^(M+NF)), i = min(x >> NF, 2^M - 1), fx = x - i·2^NF (y, j, fy from v); each factor
// asr_rnd(e00·(2^NF-fx)·(2^NF-fy) + e10·fx·(2^NF-fy) + e01·(2^NF-fx)·fy + e11·fx·fy, 2·NF) over
// the entries (face, i+di, j+dj), summed as two x stages and one y stage.
struct MapFactors {
  int64_t diffuse = 0;   // u.NF, ambient included
  int64_t specular = 0;  // u.NF
  bool operator==(const MapFactors&) const = default;
};
MapFactors reflectance_factors(const int64_t gradient[3], const FrameRegisters& regs);

// The sample colour: without SHADE the TF colour; g2 = 0 or g2 < GRAD_THRESH2 gives the ambient
// colour as in illuminate(); otherwise light_colour(c, diffuse, specular·2^NF).
Colour illuminate_mapped(const TfEntry& tf, const int64_t gradient[3], const FrameRegisters& regs);
// The same from g2 = Σ g_i² and the factors (which are not read in the first two cases).
Colour light_mapped(const TfEntry& tf, int64_t g2, const MapFactors& factors,
                    const FrameRegisters& regs);

}  // namespace dmvr
