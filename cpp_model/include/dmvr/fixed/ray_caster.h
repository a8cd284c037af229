// The ray caster of the ray processing unit (DESIGN §2.1-§2.2 item 1, docs/interfaces.md §8.2):
// per pixel, from the frame registers, the ray's fixed-point origin, step vector and the range
// of lattice indices k whose samples lie in the closed box [0, n-1]. Integers only (int64_t
// intermediates); the datapath stages are exposed one by one so the RTL can be compared stage
// by stage.
//
// Formats (F = pos_frac, U = dir_frac, R = rsqrt_frac):
//   origin o, step, sample positions  s(pos_int+F).F  voxel space
//   direction d                       s(U+3).U        world space, unnormalised
//   q = d·d                           u(2U+6).2U      exact; below 3·2^2U with the host's scaling
//   unit direction u                  s(R+3).R        rsqrt may round up: |u_i| reaches 2^R + 1
//   STEP_SCALE                        u(F+5).F
//
// The ray's samples are k = k_first .. k_first + count - 1 at sample_position(ray, k) =
// origin + k·step (incrementally: p += step, exact). Later units steer the loop:
//   - a skip of m samples (space leaping) is exactly k += m (p += m·step, exact): no other
//     state changes, and the ray ends as soon as k >= k_first + count;
//   - stop (early ray termination) ends the ray after the current sample.
// Clipping guarantees 0 <= p_i <= (n_i - 1)·2^F for every k in the range, so sample addressing
// needs no clamp of the position itself.
#pragma once

#include <cstdint>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/formats.h"

namespace dmvr {

struct FixedRay {
  Vec3i origin{};  // o: the position of lattice index k = 0 (on the origin plane), s(pos_int).F
  Vec3i step{};    // the position change per sample, s(pos_int).F
  int64_t k_first = 0;  // first lattice index inside the box, >= 0 (0 when the ray misses)
  int64_t count = 0;    // number of samples; 0 = the ray misses the box
  bool operator==(const FixedRay&) const = default;
};

// The lattice range of a ray inside the box: k_first >= 0, count samples (0 = miss, then
// k_first = 0).
struct LatticeRange {
  int64_t k_first = 0;
  int64_t count = 0;
  bool operator==(const LatticeRange&) const = default;
};

// o = ORG_00 + px·ORG_DU + py·ORG_DV, exact.
Vec3i ray_origin(const FrameRegisters& regs, int px, int py);

// d = DIR_00 + px·DIR_DU + py·DIR_DV, exact.
Vec3i ray_direction(const FrameRegisters& regs, int px, int py);

// u_i = asr_rnd(d_i · y, k) with (y, k) = rsqrt(d·d); all zero when d = 0 (rsqrt needs q > 0).
// seed: the SEED table, 3·2^(S-2) entries.
Vec3i unit_direction(const Vec3i& d, const Formats& f, const std::vector<int64_t>& seed);

// step_i = asr_rnd(u_i · STEP_SCALE_i, R).
Vec3i ray_step(const Vec3i& u, const Vec3i& step_scale, const Formats& f);

// Exact clipping of the lattice o + k·step against [0, (n_i - 1)·2^F] per axis, by div_floor /
// div_ceil: step > 0: ceil(-o/step) <= k <= floor((lim - o)/step); step < 0:
// ceil((lim - o)/step) <= k <= floor(-o/step); step = 0: the axis keeps the ray iff
// 0 <= o <= lim. k_first = max(0, lower bounds), k_last = min(upper bounds); all three steps
// zero is a miss.
LatticeRange clip_lattice(const Vec3i& origin, const Vec3i& step, const Vec3i& vol_dim,
                          const Formats& f);

// The whole ray caster for pixel (px, py): §8.2. Throws dmvr::Error if regs.rsqrt_seed does not
// have 3·2^(S-2) entries.
FixedRay cast_ray(const FrameRegisters& regs, int px, int py);

// origin + k·step, exact (the value the incremental adder holds at lattice index k). Defined
// for k in [0, k_first + count] (and any k whose position fits in s(pos_int).F). Inline: once
// per sample.
inline Vec3i sample_position(const FixedRay& ray, int64_t k) {
  Vec3i p{};
  for (int a = 0; a < 3; ++a) p[a] = ray.origin[a] + k * ray.step[a];
  return p;
}

}  // namespace dmvr
