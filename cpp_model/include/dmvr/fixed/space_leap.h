// Sub-cube space leaping (DESIGN §2.3, chapter 7; docs/interfaces.md §11). Integers only.
//
// The volume is cut into sub-cubes of S = 2^L voxels per axis: sub-cube c holds the samples
// whose base voxel lies in [c·S, c·S + S − 1] on every axis, i.e. whose position has
// p_a >> (F + L) = c_a. Such a sample reads voxels [c·S, min(c·S + S, n − 1)]: the sub-cube and
// the one-voxel border above it. When the volume is loaded, each sub-cube's smallest and
// largest density over those voxels is recorded (`subcube_ranges`); per frame the occupancy map
// marks a sub-cube empty when no density in its range can classify with non-zero opacity
// (`occupancy_map`), so every sample in an empty sub-cube is transparent. The skip calculator
// (`SubcubeWalk`) gives the exact lattice index at which a ray leaves its sub-cube.
//
// Which samples a ray leaps over (the architectural rule; k_last is never skipped so every
// ray keeps its last beat):
//   - table classification: sample k < k_last whose sub-cube is empty;
//   - interval classification: sample k_first < k < k_last whose sub-cube is empty and holds
//     sample k − 1 too. The sample entering an empty sub-cube is composited: its segment starts
//     at the density of a sample outside. Later samples there are leaped: a segment from any
//     density of the sub-cube's range touches an interval iff one from any other does (no
//     interval meets the range), so the next composited sample classifies as without leaping.
//   - in both, at most kLeapRunMax samples in a row: the next one is composited. A beat
//     carries the count of samples leaped before it to compositing (which counts those of the
//     beats it keeps), in LEAP_BITS bits (hdl/pkg/dmvr_rpu_pkg.sv, mirrored below).
// Every leaped sample is transparent and leaves the accumulators as they are, so the image and
// the ray's termination are those without leaping; composited + leaped samples are the
// samples without leaping.
#pragma once

#include <bit>
#include <cstdint>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/ray_caster.h"

namespace dmvr {

// The width of a beat's count of samples leaped before it (dmvr_rpu_pkg::LEAP_BITS, checked
// against the verilated package in sim/rpu), and so the longest run of leaped samples.
inline constexpr int kLeapBits = 8;
inline constexpr int64_t kLeapRunMax = (int64_t{1} << kLeapBits) - 1;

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

// The skip calculator: a ray's walk through the sub-cube grid. Per axis with step_a != 0 it
// keeps the sub-cube coordinate c_a of lattice index k and the first index outside it,
// exit_a = ceil(N_a / s_a) for s_a > 0 (N_a = (c_a + 1)·2^(F+L) − o_a) and floor(N_a / |s_a|) + 1
// for s_a < 0 (N_a = o_a − c_a·2^(F+L)), as N_a = q_a·|s_a| + r_a. Crossing into the next
// sub-cube adds 2^(F+L) to N_a: q_a += Q_a, r_a += R_a (with a carry) for the ray's
// Q_a, R_a = divmod(2^(F+L), |s_a|), so after the ray's set-up (two divisions per axis) a walk
// needs none. exit() = min_a exit_a is exact: the samples k .. exit() − 1 are the ones in k's
// sub-cube.
class SubcubeWalk {
 public:
  // At lattice index k_first of a ray with samples (count > 0).
  SubcubeWalk(const FixedRay& ray, const SubcubeGrid& grid, const Formats& f);
  // Moves to lattice index k, k at or after the last one (a leap may cross sub-cubes); true if
  // k lies in another sub-cube than the last index did.
  bool seek(int64_t k) {
    if (k < exit_) return false;  // once per sample: one compare while inside
    for (int a = 0; a < 3; ++a)
      while (axes_[a].moves && k >= axes_[a].exit()) axes_[a].advance(subcube_[a]);
    update_exit();
    return true;
  }
  const Vec3i& subcube() const { return subcube_; }
  int64_t exit() const { return exit_; }

 private:
  void update_exit() {
    exit_ = kNever;
    for (const Axis& x : axes_)
      if (x.moves && x.exit() < exit_) exit_ = x.exit();
  }
  static constexpr int64_t kNever = int64_t{1} << 62;
  struct Axis {
    bool moves = false, up = false;    // step_a != 0, step_a > 0
    int64_t q = 0, r = 0, s = 0;       // N = q·s + r, s = |step_a|
    int64_t whole_q = 0, whole_r = 0;  // divmod(2^(F+L), s)
    int64_t exit() const { return up ? q + (r != 0) : q + 1; }
    void advance(int64_t& c) {
      c += up ? 1 : -1;
      q += whole_q;
      r += whole_r;
      if (r >= s) {
        ++q;
        r -= s;
      }
    }
  };
  Vec3i subcube_{};
  Axis axes_[3];
  int64_t exit_ = kNever;  // min over the axes
};

}  // namespace dmvr
