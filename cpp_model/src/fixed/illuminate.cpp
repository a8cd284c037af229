#include "dmvr/fixed/illuminate.h"

#include <algorithm>

#include "dmvr/fixed_ops.h"

namespace dmvr {
namespace {


// asr_rnd(x, sh) for sh >= 0, an exact multiplication by 2^-sh for sh < 0.
int64_t shift_rnd(int64_t x, int sh) {
  return sh >= 0 ? asr_rnd(x, static_cast<unsigned>(sh)) : x * (int64_t{1} << -sh);
}

}  // namespace

Colour illuminate(const TfEntry& tf, const SurfaceNormal& normal, const FrameRegisters& regs) {
  const Colour tf_colour{{tf.r, tf.g, tf.b}};
  if (!regs.shade) return tf_colour;
  const Formats& fm = regs.formats;
  const int NF = fm.normal_frac, P = fm.spec_index_bits;

  if (normal.g2 == 0 || normal.g2 < regs.grad_thresh2)
    return light_colour(tf_colour, regs.ka, 0, fm);
  int64_t dot_l = 0, dot_h = 0;
  for (int a = 0; a < 3; ++a) {
    dot_l += normal.n[a] * regs.light[a];
    dot_h += normal.n[a] * regs.half[a];
  }
  const int64_t one = int64_t{1} << NF;
  const int64_t ndl = std::max<int64_t>(0, asr_rnd(dot_l, NF));
  const int64_t ndh = std::clamp<int64_t>(asr_rnd(dot_h, NF), 0, one);

  // Specular power: the table at i, linear towards i + 1 by the NF - P bits below the index.
  const int64_t i = ndh >> (NF - P);
  const int64_t frac = ndh & ((int64_t{1} << (NF - P)) - 1);
  const std::size_t si = static_cast<std::size_t>(i);
  int64_t spec = regs.spec[si];
  if (i < (int64_t{1} << P))
    spec += asr_rnd((regs.spec[si + 1] - regs.spec[si]) * frac, static_cast<unsigned>(NF - P));

  const int64_t diffuse = regs.ka + asr_rnd(regs.kd * ndl, NF);  // u.NF
  return light_colour(tf_colour, diffuse, regs.ks * spec, fm);
}

Colour light_colour(const Colour& c, int64_t diffuse, int64_t specular, const Formats& f) {
  const int NF = f.normal_frac, C = f.color_bits;
  const int64_t specular_c = shift_rnd(specular, 2 * NF - C);  // u.C
  Colour out;
  for (int i = 0; i < 3; ++i)
    out.c[i] = std::min(int64_t{1} << C, asr_rnd(c.c[i] * diffuse, NF) + specular_c);
  return out;
}

ShadedSample combine(const TfEntry& tf, const Colour& colour) { return {colour, tf.a}; }

}  // namespace dmvr
