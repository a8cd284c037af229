#include "dmvr/fixed/reflectance_map.h"

#include <algorithm>
#include <cstdlib>

#include "dmvr/fixed/rsqrt.h"
#include "dmvr/fixed_ops.h"

namespace dmvr {
namespace {

// Cell index and fraction (u.NF) of a face coordinate u (s.NF, about [-1, 1]).
struct Cell {
  int64_t index, frac;
};
Cell cell(int64_t u, int NF, int M) {
  const int64_t x =
      std::clamp<int64_t>((u + (int64_t{1} << NF)) * (int64_t{1} << (M - 1)), 0,
                          int64_t{1} << (M + NF));
  const int64_t i = std::min(x >> NF, (int64_t{1} << M) - 1);
  return {i, x - (i << NF)};
}

}  // namespace

MapFactors reflectance_factors(const int64_t gradient[3], const FrameRegisters& regs) {
  const Formats& f = regs.formats;
  const int NF = f.normal_frac, M = f.refl_face_bits;
  int a = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(gradient[k]) > std::abs(gradient[a])) a = k;
  const int b = a == 2 ? 0 : a + 1, c = b == 2 ? 0 : b + 1;  // the next two axes, cyclically
  const int64_t major = gradient[a];
  const RsqrtResult r = rsqrt(static_cast<uint64_t>(major * major), f, regs.rsqrt_seed);
  const unsigned sh = static_cast<unsigned>(f.rsqrt_frac + r.k - NF);
  const Cell cu = cell(asr_rnd(-gradient[b] * r.y, sh), NF, M);
  const Cell cv = cell(asr_rnd(-gradient[c] * r.y, sh), NF, M);
  const int64_t side = (int64_t{1} << M) + 1, face = 2 * a + (major > 0 ? 1 : 0);
  const int64_t one = int64_t{1} << NF;
  auto blend = [&](const std::vector<int64_t>& e) {
    auto at = [&](int64_t di, int64_t dj) {
      return e[static_cast<std::size_t>((face * side + cv.index + dj) * side + cu.index + di)];
    };
    const int64_t row0 = at(0, 0) * (one - cu.frac) + at(1, 0) * cu.frac;
    const int64_t row1 = at(0, 1) * (one - cu.frac) + at(1, 1) * cu.frac;
    return asr_rnd(row0 * (one - cv.frac) + row1 * cv.frac, static_cast<unsigned>(2 * NF));
  };
  return {blend(regs.refl_diffuse), blend(regs.refl_specular)};
}

Colour light_mapped(const TfEntry& tf, int64_t g2, const MapFactors& factors,
                    const FrameRegisters& regs) {
  const Colour tf_colour{{tf.r, tf.g, tf.b}};
  if (!regs.shade) return tf_colour;
  if (g2 == 0 || g2 < regs.grad_thresh2) return light_colour(tf_colour, regs.ka, 0, regs.formats);
  return light_colour(tf_colour, factors.diffuse,
                      factors.specular * (int64_t{1} << regs.formats.normal_frac), regs.formats);
}

Colour illuminate_mapped(const TfEntry& tf, const int64_t gradient[3], const FrameRegisters& regs) {
  int64_t g2 = 0;
  for (int a = 0; a < 3; ++a) g2 += gradient[a] * gradient[a];
  const bool lit = regs.shade && g2 != 0 && g2 >= regs.grad_thresh2;
  return light_mapped(tf, g2, lit ? reflectance_factors(gradient, regs) : MapFactors{}, regs);
}

}  // namespace dmvr
