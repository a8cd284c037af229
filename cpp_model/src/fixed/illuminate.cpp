#include "dmvr/fixed/illuminate.h"

#include "dmvr/fixed_ops.h"

namespace dmvr {
namespace {

int64_t max0(int64_t x) { return x > 0 ? x : 0; }
int64_t min_of(int64_t a, int64_t b) { return a < b ? a : b; }

// asr_rnd(x, sh) for sh >= 0, an exact multiplication by 2^-sh for sh < 0.
int64_t shift_rnd(int64_t x, int sh) {
  return sh >= 0 ? asr_rnd(x, static_cast<unsigned>(sh)) : x * (int64_t{1} << -sh);
}

}  // namespace

Colour illuminate(const TfEntry& tf, const SurfaceNormal& normal, const FrameRegisters& regs) {
  const Colour tf_colour{{tf.r, tf.g, tf.b}};
  if (!regs.shade) return tf_colour;
  const Formats& fm = regs.formats;
  const int NF = fm.normal_frac, C = fm.color_bits, P = fm.spec_index_bits;

  Colour out;
  if (normal.g2 == 0 || normal.g2 < regs.grad_thresh2) {
    for (int i = 0; i < 3; ++i) out.c[i] = asr_rnd(tf_colour.c[i] * regs.ka, NF);
    return out;
  }
  int64_t dot_l = 0, dot_h = 0;
  for (int a = 0; a < 3; ++a) {
    dot_l += normal.n[a] * regs.light[a];
    dot_h += normal.n[a] * regs.half[a];
  }
  const int64_t one = int64_t{1} << NF;
  const int64_t ndl = max0(asr_rnd(dot_l, NF));
  const int64_t ndh = min_of(one, max0(asr_rnd(dot_h, NF)));

  // Specular power: the table at i, linear towards i + 1 by the NF - P bits below the index.
  const int64_t i = ndh >> (NF - P);
  const int64_t frac = ndh & ((int64_t{1} << (NF - P)) - 1);
  const std::size_t si = static_cast<std::size_t>(i);
  int64_t spec = regs.spec[si];
  if (i < (int64_t{1} << P))
    spec += asr_rnd((regs.spec[si + 1] - regs.spec[si]) * frac, static_cast<unsigned>(NF - P));

  const int64_t diffuse = regs.ka + asr_rnd(regs.kd * ndl, NF);  // u.NF
  const int64_t specular = shift_rnd(regs.ks * spec, 2 * NF - C);  // u.C
  for (int c = 0; c < 3; ++c)
    out.c[c] = min_of(int64_t{1} << C, asr_rnd(tf_colour.c[c] * diffuse, NF) + specular);
  return out;
}

ShadedSample combine(const TfEntry& tf, const Colour& colour) { return {colour, tf.a}; }

}  // namespace dmvr
