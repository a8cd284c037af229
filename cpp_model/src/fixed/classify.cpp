#include "dmvr/fixed/classify.h"

#include <algorithm>

#include "dmvr/fixed_ops.h"

namespace dmvr {
namespace {

int64_t lerp_field(int64_t a, int64_t b, int64_t f, int frac) {
  return a + asr_rnd((b - a) * f, static_cast<unsigned>(frac));
}

TfEntry classify_interval(int64_t lo, int64_t hi, const FrameRegisters& regs) {
  for (int i = 0; i < regs.interval_count; ++i) {
    const IntervalRegister& r = regs.interval[static_cast<std::size_t>(i)];
    if (lo <= r.hi && hi >= r.lo) return r.rgba;
  }
  return {};
}

}  // namespace

int64_t classify_index(int64_t density, const Formats& f) {
  return sat_u(asr_rnd(density, f.weight_bits), f.density_bits);
}

TfEntry classify(int64_t density, int64_t previous, const FrameRegisters& regs) {
  if (regs.intervals)
    return density < previous ? classify_interval(density, previous, regs)
                              : classify_interval(previous, density, regs);
  const Formats& f = regs.formats;
  const int T = f.tf_frac_bits, W = f.weight_bits;
  if (T == 0) return regs.tf[static_cast<std::size_t>(classify_index(density, f))];
  const std::size_t j = static_cast<std::size_t>(density >> W);
  const TfEntry& a = regs.tf[j];
  if (j + 1 == regs.tf.size()) return a;
  const TfEntry& b = regs.tf[j + 1];
  const int64_t frac = (density & ((int64_t{1} << W) - 1)) >> (W - T);
  return {lerp_field(a.r, b.r, frac, T), lerp_field(a.g, b.g, frac, T),
          lerp_field(a.b, b.b, frac, T), lerp_field(a.a, b.a, frac, T)};
}

int64_t modulate_opacity(int64_t alpha, int64_t magnitude, const FrameRegisters& regs) {
  if (!regs.gmod) return alpha;
  const unsigned NF = static_cast<unsigned>(regs.formats.normal_frac);
  const int64_t m = std::clamp<int64_t>(
      asr_rnd((magnitude - regs.gmod_lo) * regs.gmod_gain, static_cast<unsigned>(regs.gmod_shift)),
      0, int64_t{1} << NF);
  return asr_rnd(alpha * m, NF);
}

}  // namespace dmvr
