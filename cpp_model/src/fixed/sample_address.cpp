// Sample addressing, docs/interfaces.md §8.3. Datapath file: integers only
// (-mgeneral-regs-only).
#include "dmvr/fixed/sample_address.h"

#include <algorithm>

#include "dmvr/fixed_ops.h"

namespace dmvr {

SampleAddress address_sample(const Vec3i& position, const Formats& f) {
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

Vec3i neighbour(const Vec3i& base, int index, const Vec3i& dims) {
  Vec3i v{};
  for (int a = 0; a < 3; ++a) v[a] = std::min<int64_t>(base[a] + ((index >> a) & 1), dims[a] - 1);
  return v;
}

}  // namespace dmvr
