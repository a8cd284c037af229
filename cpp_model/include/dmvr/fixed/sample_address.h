// Sample addressing of the ray processing unit (DESIGN §2.2 item 2, docs/interfaces.md §8.3):
// a sample position to its base voxel and trilinear weights, and the eight neighbours the memory
// port returns. Integers only.
//
//   position p   s(pos_int).F, voxel space; the ray caster's clipping guarantees
//                0 <= p_i <= (n_i - 1)·2^F
//   base_i       p_i >> F                         (the integer part)
//   weight_i     (p_i mod 2^F) >> (F - W)         u(W).W, in [0, 2^W - 1] (truncated fraction)
// Neighbour index = dx + 2·dy + 4·dz; neighbour coordinate base_i + d_i clamped to n_i - 1
// (at p_i = (n_i - 1)·2^F the weight is 0 and the upper neighbour is the base voxel itself).
#pragma once

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/formats.h"

namespace dmvr {

struct SampleAddress {
  Vec3i base{};    // base voxel, u(dim_bits) per axis
  Vec3i weight{};  // w_x, w_y, w_z, u(W).W
  bool operator==(const SampleAddress&) const = default;
};

// position: 0 <= p_i (the clipping's guarantee; a negative p_i is outside the unit's contract).
SampleAddress address_sample(const Vec3i& position, const Formats& f);

// Neighbour `index` (0..7, = dx + 2·dy + 4·dz) of `base`, each coordinate clamped to dims_i - 1.
Vec3i neighbour(const Vec3i& base, int index, const Vec3i& dims);

}  // namespace dmvr
