#include "dmvr/fixed/voxel_word.h"

#include "dmvr/fixed_ops.h"

namespace dmvr {

uint32_t pack_voxel(const VoxelFields& fields, const Formats& f) {
  const int D = f.density_bits, G = f.gradient_bits;
  const uint64_t gmask = (uint64_t{1} << G) - 1;
  uint64_t word = static_cast<uint64_t>(sat_u(fields.density, D));
  for (int a = 0; a < 3; ++a) {
    // Two's complement of the saturated component, G bits (no shift of a negative value).
    const uint64_t g = static_cast<uint64_t>(sat_s(fields.gradient[a], G)) & gmask;
    word |= g << (D + a * G);
  }
  return static_cast<uint32_t>(word);
}

// unpack_voxel is inline in the header (eight words per sample).

}  // namespace dmvr
