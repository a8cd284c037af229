// The 32-bit voxel word (docs/interfaces.md §8.4): bits [D-1:0] the density (unsigned), then the
// gradient components gx, gy, gz (signed, G bits each) at [D+G-1:D], [D+2G-1:D+G],
// [D+3G-1:D+2G]; the bits above D + 3G are zero. D = density_bits, G = gradient_bits.
// Integers only.
#pragma once

#include <cstdint>

#include "dmvr/formats.h"

namespace dmvr {

// The word's fields as integers: density in [0, 2^D - 1], gradient in [-2^(G-1), 2^(G-1) - 1].
struct VoxelFields {
  int64_t density = 0;
  int64_t gradient[3] = {0, 0, 0};
  bool operator==(const VoxelFields&) const = default;
};

// Packs the fields; a field outside its range saturates (sat_u / sat_s of §7) instead of
// wrapping into its neighbour, so the host's sat_u/sat_s of §8.4 may be done here or before.
uint32_t pack_voxel(const VoxelFields& fields, const Formats& f);

// Unpacks a word; the gradient fields are sign-extended. Bits above D + 3G are ignored.
// Defined here, inline: interpolation unpacks eight words per sample.
inline VoxelFields unpack_voxel(uint32_t word, const Formats& f) {
  const int D = f.density_bits, G = f.gradient_bits;
  const uint64_t gmask = (uint64_t{1} << G) - 1;
  const int64_t half = int64_t{1} << (G - 1);
  VoxelFields v;
  v.density = static_cast<int64_t>(word & ((uint64_t{1} << D) - 1));
  for (int a = 0; a < 3; ++a) {
    const int64_t raw = static_cast<int64_t>((uint64_t{word} >> (D + a * G)) & gmask);
    v.gradient[a] = (raw ^ half) - half;  // sign extension of the G-bit field, without a branch
  }
  return v;
}

}  // namespace dmvr
