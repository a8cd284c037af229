#include "dmvr/fixed/composite.h"

#include <algorithm>

#include "dmvr/fixed/classify.h"
#include "dmvr/fixed_ops.h"

namespace dmvr {
bool composite(Accumulator& acc, const ShadedSample& sample, const FrameRegisters& regs) {
  const Formats& f = regs.formats;
  const int64_t one = int64_t{1} << f.accum_bits;
  const int64_t wgt = asr_rnd((one - acc.opacity) * sample.alpha, f.alpha_bits);
  for (int i = 0; i < 3; ++i)
    acc.colour[i] = std::min(one, acc.colour[i] + asr_rnd(wgt * sample.colour.c[i], f.color_bits));
  acc.opacity = std::min(one, acc.opacity + wgt);
  return acc.opacity >= regs.ert;
}

std::array<uint8_t, 3> composite_pixel(const Accumulator& acc, const Formats& f) {
  std::array<uint8_t, 3> px{};
  for (int i = 0; i < 3; ++i)
    px[i] = static_cast<uint8_t>(asr_rnd(acc.colour[i] * 255, f.accum_bits));
  return px;
}

std::array<uint8_t, 3> mip_pixel(int64_t largest_density, const FrameRegisters& regs) {
  std::array<uint8_t, 3> px{};
  if (largest_density < 0) return px;
  const Formats& f = regs.formats;
  const TfEntry e = classify(largest_density, largest_density, regs);
  const int64_t c[3] = {e.r, e.g, e.b};
  for (int i = 0; i < 3; ++i)
    px[i] = static_cast<uint8_t>(
        asr_rnd(c[i] * e.a * 255, static_cast<unsigned>(f.color_bits + f.alpha_bits)));
  return px;
}

}  // namespace dmvr
