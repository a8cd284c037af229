// Sub-cube space leaping, docs/interfaces.md §11. Datapath file: integers only
// (-mgeneral-regs-only).
#include "dmvr/fixed/space_leap.h"

#include <algorithm>

#include "dmvr/fixed/int_div.h"
#include "dmvr/fixed/voxel_word.h"

namespace dmvr {

SubcubeGrid subcube_grid(const Vec3i& vol_dim, int log2_size) {
  SubcubeGrid g;
  g.log2_size = log2_size;
  const int64_t size = int64_t{1} << log2_size;
  for (int a = 0; a < 3; ++a) g.counts[a] = (vol_dim[a] + size - 1) >> log2_size;
  return g;
}

std::vector<DensityRange> subcube_ranges(const std::vector<uint32_t>& words, const Vec3i& vol_dim,
                                         const SubcubeGrid& grid, const Formats& f) {
  // As the download path sees the words: each voxel updates the sub-cubes that read it, its
  // own and, on an axis where it is the first voxel of a sub-cube, the one below (whose border
  // it is): up to eight.
  const int64_t mask = (int64_t{1} << grid.log2_size) - 1;
  const int64_t max_density = (int64_t{1} << f.density_bits) - 1;
  std::vector<DensityRange> ranges(static_cast<std::size_t>(grid.size()),
                                   DensityRange{max_density, 0});
  std::size_t i = 0;
  Vec3i v{};
  for (v[2] = 0; v[2] < vol_dim[2]; ++v[2])
    for (v[1] = 0; v[1] < vol_dim[1]; ++v[1])
      for (v[0] = 0; v[0] < vol_dim[0]; ++v[0], ++i) {
        const int64_t d = unpack_voxel(words[i], f).density;
        Vec3i own{};
        int border = 0;  // the axes where the voxel is a sub-cube's first voxel, not 0
        for (int a = 0; a < 3; ++a) {
          own[a] = v[a] >> grid.log2_size;
          if ((v[a] & mask) == 0 && v[a] > 0) border |= 1 << a;
        }
        // Every subset of those axes once, as dmvr_subcube_ranges walks them: border, ..., 0.
        for (int corner = border;; corner = (corner - 1) & border) {
          Vec3i c = own;
          for (int a = 0; a < 3; ++a) c[a] -= (corner >> a) & 1;
          DensityRange& r = ranges[static_cast<std::size_t>(grid.index(c))];
          r.lo = std::min(r.lo, d);
          r.hi = std::max(r.hi, d);
          if (corner == 0) break;
        }
      }
  return ranges;
}

OccupancyMap occupancy_map(const std::vector<DensityRange>& ranges, const SubcubeGrid& grid,
                           const FrameRegisters& regs) {
  OccupancyMap map;
  map.grid = grid;
  map.occupied.resize(ranges.size());
  // Table mode, as the hardware builds it: NEXT[j], the first entry at or above j with opacity
  // != 0 (the table's size for none), tabulated from the top; [lo, hi] is occupied iff
  // NEXT[lo] <= hi.
  std::vector<int64_t> next(regs.tf.size() + 1, static_cast<int64_t>(regs.tf.size()));
  for (std::size_t j = regs.tf.size(); j-- > 0;)
    next[j] = regs.tf[j].a != 0 ? static_cast<int64_t>(j) : next[j + 1];
  const unsigned W = static_cast<unsigned>(regs.formats.weight_bits);
  auto classifies = [&](const DensityRange& r) {
    if (!regs.intervals) return next[static_cast<std::size_t>(r.lo)] <= r.hi;
    for (int n = 0; n < regs.interval_count; ++n) {
      const IntervalRegister& iv = regs.interval[static_cast<std::size_t>(n)];
      if ((r.lo << W) <= iv.hi && (r.hi << W) >= iv.lo) return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const bool occupied =
        (regs.occupancy_zero && ranges[i].hi != 0) || classifies(ranges[i]);
    map.occupied[i] = occupied;
    map.empty_subcubes += !occupied;
  }
  return map;
}

SubcubeWalk::SubcubeWalk(const FixedRay& ray, const SubcubeGrid& grid, const Formats& f) {
  const unsigned sh = static_cast<unsigned>(f.pos_frac + grid.log2_size);
  const int64_t whole = int64_t{1} << sh;
  const Vec3i p = sample_position(ray, ray.k_first);
  for (int a = 0; a < 3; ++a) {
    subcube_[a] = p[a] >> sh;
    Axis& x = axes_[a];
    if (ray.step[a] == 0) continue;
    x.moves = true;
    x.up = ray.step[a] > 0;
    x.s = x.up ? ray.step[a] : -ray.step[a];
    // N >= 0: p(k_first) lies in the sub-cube, and o = p(k_first) - k_first·step.
    const int64_t n =
        x.up ? (subcube_[a] + 1) * whole - ray.origin[a] : ray.origin[a] - subcube_[a] * whole;
    const UnsignedQuotient at = divide_magnitudes(n, x.s);
    const UnsignedQuotient per = divide_magnitudes(whole, x.s);
    x.q = static_cast<int64_t>(at.quotient);
    x.r = static_cast<int64_t>(at.remainder);
    x.whole_q = static_cast<int64_t>(per.quotient);
    x.whole_r = static_cast<int64_t>(per.remainder);
  }
  update_exit();
}

}  // namespace dmvr
