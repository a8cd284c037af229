#include "dmvr/fixed/interpolate.h"

#include "dmvr/fixed/voxel_word.h"
#include "dmvr/fixed_ops.h"

namespace dmvr {
namespace {

// c0·(2^W - w) + c1·w, computed as c0·2^W + (c1 - c0)·w: the same integer (exact
// arithmetic), one multiplication instead of two.
int64_t blend(int64_t c0, int64_t c1, int64_t w, int W) {
  return c0 * (int64_t{1} << W) + (c1 - c0) * w;
}

// One field of the eight neighbours through the three stages. Inlined, so that the four fields'
// independent chains of multiplications overlap.
[[gnu::always_inline]] inline int64_t trilinear(const int64_t (&v)[8], const Vec3i& w, int W) {
  const unsigned sh = static_cast<unsigned>(W);
  // x stage, exact: W fraction bits. Pairs (dx = 0, 1) at (dy, dz) = (0,0), (1,0), (0,1), (1,1).
  int64_t x[4];
  for (int i = 0; i < 4; ++i) x[i] = blend(v[2 * i], v[2 * i + 1], w[0], W);
  // y stage: (0,0)-(1,0) at dz = 0 and (0,1)-(1,1) at dz = 1; rounded back to W fraction bits.
  const int64_t y0 = asr_rnd(blend(x[0], x[1], w[1], W), sh);
  const int64_t y1 = asr_rnd(blend(x[2], x[3], w[1], W), sh);
  // z stage.
  return asr_rnd(blend(y0, y1, w[2], W), sh);
}

}  // namespace

InterpolatedSample interpolate(const std::array<uint32_t, 8>& words, const Vec3i& weight,
                               const Formats& f) {
  int64_t density[8], gradient[3][8];
  for (int i = 0; i < 8; ++i) {
    const VoxelFields v = unpack_voxel(words[static_cast<std::size_t>(i)], f);
    density[i] = v.density;
    for (int a = 0; a < 3; ++a) gradient[a][i] = v.gradient[a];
  }
  InterpolatedSample s;
  s.density = trilinear(density, weight, f.weight_bits);
  for (int a = 0; a < 3; ++a) s.gradient[a] = trilinear(gradient[a], weight, f.weight_bits);
  return s;
}

int64_t interpolate_density(const std::array<uint32_t, 8>& words, const Vec3i& weight,
                            const Formats& f) {
  int64_t density[8];
  for (int i = 0; i < 8; ++i)
    density[i] = unpack_voxel(words[static_cast<std::size_t>(i)], f).density;
  return trilinear(density, weight, f.weight_bits);
}

}  // namespace dmvr
