// The ray caster, docs/interfaces.md §8.2. Datapath file: integers only (-mgeneral-regs-only).
#include "dmvr/fixed/ray_caster.h"

#include <algorithm>
#include <string>

#include "dmvr/error.h"
#include "dmvr/fixed/int_div.h"
#include "dmvr/fixed/rsqrt.h"
#include "dmvr/fixed_ops.h"

namespace dmvr {

Vec3i ray_origin(const FrameRegisters& regs, int px, int py) {
  Vec3i o{};
  for (int a = 0; a < 3; ++a)
    o[a] = regs.org_00[a] + int64_t{px} * regs.org_du[a] + int64_t{py} * regs.org_dv[a];
  return o;
}

Vec3i ray_direction(const FrameRegisters& regs, int px, int py) {
  Vec3i d{};
  for (int a = 0; a < 3; ++a)
    d[a] = regs.dir_00[a] + int64_t{px} * regs.dir_du[a] + int64_t{py} * regs.dir_dv[a];
  return d;
}

Vec3i unit_direction(const Vec3i& d, const Formats& f, const std::vector<int64_t>& seed) {
  // q = d·d, exact: |d_i| < 2^(U+2) (s3.U), so q < 3·2^(2U+4) < 2^58.
  const uint64_t q = static_cast<uint64_t>(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  Vec3i u{};
  if (q == 0) return u;
  const RsqrtResult r = rsqrt(q, f, seed);
  // |d_i · y| < 2^(U+2) · 2^(R+1) <= 2^59: in asr_rnd's range.
  for (int a = 0; a < 3; ++a) u[a] = asr_rnd(d[a] * r.y, static_cast<unsigned>(r.k));
  return u;
}

Vec3i ray_step(const Vec3i& u, const Vec3i& step_scale, const Formats& f) {
  // |u_i| <= 2^R (+ ulps), STEP_SCALE < 2^(F+5): the product stays below 2^(R+F+5) <= 2^61.
  Vec3i s{};
  for (int a = 0; a < 3; ++a)
    s[a] = asr_rnd(u[a] * step_scale[a], static_cast<unsigned>(f.rsqrt_frac));
  return s;
}

LatticeRange clip_lattice(const Vec3i& origin, const Vec3i& step, const Vec3i& vol_dim,
                          const Formats& f) {
  const int64_t one = int64_t{1} << f.pos_frac;
  int64_t k_lo = 0, k_hi = 0;
  bool bounded = false;  // some axis has a non-zero step (an upper bound exists)
  for (int a = 0; a < 3; ++a) {
    const int64_t o = origin[a], s = step[a];
    const int64_t lim = (vol_dim[a] - 1) * one;
    if (s == 0) {
      // Parallel to this slab: inside it for every k, or outside for every k.
      if (o < 0 || o > lim) return {};
      continue;
    }
    int64_t lower, upper;
    if (s > 0) {
      lower = div_ceil(-o, s);
      upper = div_floor(lim - o, s);
    } else {
      lower = div_ceil(lim - o, s);
      upper = div_floor(-o, s);
    }
    k_lo = std::max(k_lo, lower);
    k_hi = bounded ? std::min(k_hi, upper) : upper;
    bounded = true;
  }
  if (!bounded || k_hi < k_lo) return {};
  return {k_lo, k_hi - k_lo + 1};
}

FixedRay cast_ray(const FrameRegisters& regs, int px, int py) {
  const Formats& f = regs.formats;
  const std::size_t seed_entries = std::size_t{3} << (f.rsqrt_seed_bits - 2);
  if (regs.rsqrt_seed.size() != seed_entries)
    throw Error("cast_ray: the rsqrt seed table has " + std::to_string(regs.rsqrt_seed.size()) +
                " entries, rsqrt_seed_bits = " + std::to_string(f.rsqrt_seed_bits) + " needs " +
                std::to_string(seed_entries));
  FixedRay ray;
  ray.origin = ray_origin(regs, px, py);
  const Vec3i u = unit_direction(ray_direction(regs, px, py), f, regs.rsqrt_seed);
  ray.step = ray_step(u, regs.step_scale, f);
  const LatticeRange range = clip_lattice(ray.origin, ray.step, regs.vol_dim, f);
  ray.k_first = range.k_first;
  ray.count = range.count;
  return ray;
}

// sample_position is inline in the header (once per sample).

}  // namespace dmvr
