// Sample addressing, docs/interfaces.md §8.3. Datapath file: integers only
// (-mgeneral-regs-only).
#include "dmvr/fixed/sample_address.h"

namespace dmvr {

// address_sample and neighbour_box are inline in the header (once per sample).

Vec3i neighbour(const Vec3i& base, int index, const Vec3i& dims) {
  const NeighbourBox box = neighbour_box(base, dims);
  Vec3i v{};
  for (int a = 0; a < 3; ++a) v[a] = (index >> a) & 1 ? box.hi[a] : box.lo[a];
  return v;
}

}  // namespace dmvr
