// Sub-cube space leaping (DESIGN §2.3, chapter 7; docs/interfaces.md §11). Integers only.
//
// The volume is cut into sub-cubes of S = 2^L voxels per axis: sub-cube c holds the samples
// whose base voxel lies in [c·S, c·S + S − 1] on every axis, i.e. whose position has
// p_a >> (F + L) = c_a. Such a sample reads voxels [c·S, min(c·S + S, n − 1)]: the sub-cube and
// the one-voxel border above it. When the volume is loaded, each sub-cube's smallest and
// largest density over those voxels is recorded (`subcube_ranges`); per frame the occupancy map
// marks a sub-cube empty when no density in its range can classify with non-zero opacity
// (`occupancy_map`), so every sample in an empty sub-cube is transparent. The skip calculator
// (`leap_count`) gives the exact number of lattice samples from a position to the exit of its
// sub-cube.
//
// Which samples a ray leaps over (the architectural rule; k_last is never skipped so every
// ray keeps its last beat):
//   - table classification: sample k < k_last whose sub-cube is empty;
//   - interval classification: sample k_first < k < k_last whose sub-cube is empty and holds
//     sample k − 1 too. The sample entering an empty sub-cube is composited: its segment starts
//     at the density of a sample outside. Later samples there are leaped: a segment from any
//     density of the sub-cube's range touches an interval iff one from any other does (no
//     interval meets the range), so the next composited sample classifies as without leaping.
// Every leaped sample is transparent and leaves the accumulators as they are, so the image and
// the ray's termination are those without leaping; composited + leaped samples are the
// samples without leaping.
#pragma once

#include <bit>
#include <cstdint>
#include <vector>

#include "dmvr/fixed/frame_registers.h"

namespace dmvr {

// The sub-cube grid of a volume: ceil(n_a / S) sub-cubes per axis, x fastest.
struct SubcubeGrid {
  int log2_size = 0;  // L
  Vec3i counts{};
  int64_t size() const { return counts[0] * counts[1] * counts[2]; }
  int64_t index(const Vec3i& c) const { return (c[2] * counts[1] + c[1]) * counts[0] + c[0]; }
  // The hardware's entry of a sub-cube in its RAMs (hdl/pkg/dmvr_skip_pkg.sv): the coordinates
  // packed, x in the low bits, each field bitlen(counts_a - 1) bits wide.
  int field_bits(int a) const {
    return static_cast<int>(std::bit_width(static_cast<uint64_t>(counts[a] - 1)));
  }
  int entry_bits() const { return field_bits(0) + field_bits(1) + field_bits(2); }
  int64_t entry(const Vec3i& c) const {
    return c[0] | c[1] << field_bits(0) | c[2] << (field_bits(0) + field_bits(1));
  }
};
SubcubeGrid subcube_grid(const Vec3i& vol_dim, int log2_size);

// Stored densities (D bits) of the voxels a sub-cube's samples read: lo <= hi.
struct DensityRange {
  int64_t lo = 0, hi = 0;
  bool operator==(const DensityRange&) const = default;
};

// Per sub-cube (grid order) the range of the density fields of the words, x fastest.
std::vector<DensityRange> subcube_ranges(const std::vector<uint32_t>& words, const Vec3i& vol_dim,
                                         const SubcubeGrid& grid, const Formats& f);

// The occupancy map of a frame: one bit per sub-cube, 1 = may hold a non-transparent sample.
struct OccupancyMap {
  SubcubeGrid grid;
  std::vector<uint8_t> occupied;  // grid order
  int64_t empty_subcubes = 0;
  // The sub-cube of a sample position u(PX).F (clipping keeps it in the box).
  Vec3i subcube_of(const Vec3i& p, int pos_frac) const {
    const unsigned sh = static_cast<unsigned>(pos_frac + grid.log2_size);
    return {p[0] >> sh, p[1] >> sh, p[2] >> sh};
  }
  bool empty(const Vec3i& c) const {
    return occupied[static_cast<std::size_t>(grid.index(c))] == 0;
  }
};

// Table mode: sub-cube [lo, hi] is occupied iff some TF[j], lo <= j <= hi, has opacity != 0
// (table lookup, nearest or interpolated, reads only entries in [lo, hi] for interpolated
// densities in [lo·2^W, hi·2^W]); interval mode: iff some INTERVAL i < INTERVAL_COUNT has
// LO_i <= hi·2^W and HI_i >= lo·2^W. Gradient-magnitude modulation only scales opacity. With
// OCCUPANCY_ZERO (the "empty voxels only" map of chapter 7) a sub-cube is empty only if every
// voxel it reads is 0 and density 0 classifies transparent.
OccupancyMap occupancy_map(const std::vector<DensityRange>& ranges, const SubcubeGrid& grid,
                           const FrameRegisters& regs);

// The number of lattice samples p, p + step, p + 2·step, ... in p's sub-cube (>= 1):
// 1 + min over axes with step_a != 0 of floor(d_a / |step_a|), d_a the distance from p_a to
// the sub-cube's last position on the side the ray moves to (hi_a − p_a or p_a − lo_a, with
// lo_a = c_a·2^(F+L), hi_a = lo_a + 2^(F+L) − 1); 2^62 when every step is 0.
int64_t leap_count(const Vec3i& p, const Vec3i& step, int log2_size, const Formats& f);

}  // namespace dmvr
