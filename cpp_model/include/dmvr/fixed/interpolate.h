// Trilinear interpolation of the voxel word's fields (docs/interfaces.md §8.4). Per field: the x
// stage is exact, c = a·(2^W - w_x) + b·w_x (W fraction bits); the y and z stages round,
// c = asr_rnd(c0·(2^W - w) + c1·w, W). Integers only.
#pragma once

#include <array>
#include <cstdint>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/formats.h"

namespace dmvr {

// density u(D+W).W in [0, (2^D - 1)·2^W]; gradient s(G+W).W (field units, W fraction bits).
struct InterpolatedSample {
  int64_t density = 0;
  int64_t gradient[3] = {0, 0, 0};
  bool operator==(const InterpolatedSample&) const = default;
};

// words: the eight neighbours in the order dx + 2·dy + 4·dz (§8.3). weight: w_x, w_y, w_z,
// u(W).W; sample addressing gives [0, 2^W - 1], and 2^W (the upper neighbour exactly) is also
// accepted. The result stays within the range of the eight field values (each stage is a
// convex combination, rounding cannot leave the integer hull); |error| < 1 LSB (2^-W) against
// the exact real interpolation of the same field values (two roundings of at most 1/2 LSB).
InterpolatedSample interpolate(const std::array<uint32_t, 8>& words, const Vec3i& weight,
                               const Formats& f);

// The density of interpolate(words, weight, f) alone, for samples that need no gradient.
int64_t interpolate_density(const std::array<uint32_t, 8>& words, const Vec3i& weight,
                            const Formats& f);

}  // namespace dmvr
