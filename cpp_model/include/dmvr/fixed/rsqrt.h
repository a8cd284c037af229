// rsqrt by seed table and Newton steps (docs/interfaces.md §8.2), shared by the ray caster's
// direction normalisation and the illumination's normals. Integers only.
#pragma once

#include <cstdint>
#include <vector>

#include "dmvr/formats.h"

namespace dmvr {

// 1/sqrt(q) ≈ y · 2^-(rsqrt_frac + k), y in (2^(R-1), 2^R] up to the iteration's error.
struct RsqrtResult {
  int64_t y = 0;
  int k = 0;
};

// q > 0. seed: the SEED table of §8.1 (3 * 2^(S-2) entries).
RsqrtResult rsqrt(uint64_t q, const Formats& f, const std::vector<int64_t>& seed);

}  // namespace dmvr
