#include "dmvr/fixed/rsqrt.h"

#include <bit>

#include "dmvr/fixed_ops.h"

namespace dmvr {

RsqrtResult rsqrt(uint64_t q, const Formats& f, const std::vector<int64_t>& seed) {
  const int R = f.rsqrt_frac, S = f.rsqrt_seed_bits;
  const int k = (static_cast<int>(std::bit_width(q)) - 1) >> 1;
  // m = q · 2^R / 4^k in [2^R, 2^(R+2)), truncated when the shift is to the right.
  const int shift = 2 * k - R;
  const int64_t m = shift >= 0 ? static_cast<int64_t>(q >> shift)
                               : static_cast<int64_t>(q << -shift);
  int64_t y = seed[static_cast<std::size_t>((m >> (R + 2 - S)) - (int64_t{1} << (S - 2)))];
  const int64_t three = int64_t{3} << R;
  for (int i = 0; i < f.newton_steps; ++i)
    y = asr_trn(y * (three - asr_trn(m * asr_trn(y * y, R), R)), R + 1);
  return {y, k};
}

}  // namespace dmvr
