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

#include <algorithm>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed_ops.h"
#include "dmvr/formats.h"

namespace dmvr {

struct SampleAddress {
  Vec3i base{};    // base voxel, u(dim_bits) per axis
  Vec3i weight{};  // w_x, w_y, w_z, u(W).W
  bool operator==(const SampleAddress&) const = default;
};

// position: 0 <= p_i (the clipping's guarantee; a negative p_i is outside the unit's contract).
// Defined here, inline: it runs once per sample.
inline SampleAddress address_sample(const Vec3i& position, const Formats& f) {
  const unsigned F = static_cast<unsigned>(f.pos_frac);
  const unsigned drop = static_cast<unsigned>(f.pos_frac - f.weight_bits);  // W <= F (§8)
  const int64_t fraction_mask = (int64_t{1} << F) - 1;
  SampleAddress s;
  for (int a = 0; a < 3; ++a) {
    s.base[a] = asr_trn(position[a], F);
    s.weight[a] = asr_trn(position[a] & fraction_mask, drop);
  }
  return s;
}

// The eight neighbours are the corners of the box lo..hi, per axis lo_i = min(base_i, dims_i - 1)
// and hi_i = min(base_i + 1, dims_i - 1); neighbour `index` takes hi_i where bit i of the index
// is set. The clamps are done once per axis and sample, not once per neighbour (the memory port
// reads the corners, pipeline.h).
struct NeighbourBox {
  Vec3i lo{}, hi{};
};

inline NeighbourBox neighbour_box(const Vec3i& base, const Vec3i& dims) {
  NeighbourBox box;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = std::min<int64_t>(base[a], dims[a] - 1);
    box.hi[a] = std::min<int64_t>(base[a] + 1, dims[a] - 1);
  }
  return box;
}

// Neighbour `index` (0..7, = dx + 2·dy + 4·dz) of `base`, each coordinate clamped to dims_i - 1:
// the corner of neighbour_box(base, dims) that the index selects.
Vec3i neighbour(const Vec3i& base, int index, const Vec3i& dims);

}  // namespace dmvr
