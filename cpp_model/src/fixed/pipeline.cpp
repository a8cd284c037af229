#include "dmvr/fixed/pipeline.h"

#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/composite.h"
#include "dmvr/fixed/illuminate.h"
#include "dmvr/fixed/interpolate.h"
#include "dmvr/fixed/ray_caster.h"
#include "dmvr/fixed/reflectance_map.h"
#include "dmvr/fixed/sample_address.h"
#include "dmvr/fixed/space_leap.h"
#include "dmvr/fixed/surface_normal.h"

namespace dmvr {
namespace {

// A sample's eight neighbour words (one memory port read) and its interpolation weights.
struct Neighbourhood {
  std::array<uint32_t, 8> words;
  Vec3i weight;
};

Neighbourhood fetch(const FrameRegisters& regs, const VoxelMemory& memory, const Vec3i& position) {
  const SampleAddress address = address_sample(position, regs.formats);
  return {memory.read_neighbours(neighbour_box(address.base, regs.vol_dim)), address.weight};
}

// The samples the ray leaps over from lattice index k (space_leap.h's rule), 0 if none: up to
// the exit of an empty sub-cube, never past k_last.
int64_t leap_at(const FixedRay& ray, int64_t k, int64_t last, const OccupancyMap& map,
                const FrameRegisters& regs) {
  if (k >= last) return 0;
  const int F = regs.formats.pos_frac;
  const Vec3i p = sample_position(ray, k);
  const Vec3i c = map.subcube_of(p, F);
  if (!map.empty(c)) return 0;
  // Interval mode composites the sample that enters the sub-cube.
  if (regs.intervals && (k == ray.k_first || map.subcube_of(sample_position(ray, k - 1), F) != c))
    return 0;
  return std::min(leap_count(p, ray.step, map.grid.log2_size, regs.formats), last - k);
}

}  // namespace

PixelResult render_ray_fixed(const FrameRegisters& regs, const VoxelMemory& memory, int px,
                             int py, const OccupancyMap* leap) {
  PixelResult out;
  const FixedRay ray = cast_ray(regs, px, py);
  const int64_t last = ray.k_first + ray.count - 1;
  if (regs.mip) {
    int64_t largest = -1;
    for (int64_t k = ray.k_first; k <= last; ++k) {
      const Neighbourhood n = fetch(regs, memory, sample_position(ray, k));
      const int64_t d = interpolate_density(n.words, n.weight, regs.formats);
      if (d > largest) largest = d;
    }
    out.samples = static_cast<uint64_t>(ray.count);
    out.rgb = mip_pixel(largest, regs);
    return out;
  }
  Accumulator acc;
  int64_t previous = 0;
  for (int64_t k = ray.k_first; k <= last; ++k) {
    // Leaps until the sample at k is one the ray composites.
    for (int64_t skipped; leap && (skipped = leap_at(ray, k, last, *leap, regs)) > 0;) {
      out.skipped += static_cast<uint64_t>(skipped);
      k += skipped;
    }
    const Neighbourhood n = fetch(regs, memory, sample_position(ray, k));
    const int64_t density = interpolate_density(n.words, n.weight, regs.formats);
    TfEntry tf = classify(density, k == ray.k_first ? density : previous, regs);
    previous = density;
    ++out.samples;
    // A transparent sample leaves the accumulators as they are; it is not shaded (and the
    // model skips its gradient, which the hardware interpolates regardless).
    if (tf.a == 0) continue;
    InterpolatedSample full;
    SurfaceNormal normal;
    if (regs.shade || regs.gmod) {
      full = interpolate(n.words, n.weight, regs.formats);
      // The reflectance map needs no normal; modulation needs the magnitude.
      if (regs.gmod || !regs.refl_map) normal = surface_normal(full.gradient, regs);
      tf.a = modulate_opacity(tf.a, normal.magnitude, regs);
      if (tf.a == 0) continue;
    }
    const Colour colour = regs.refl_map ? illuminate_mapped(tf, full.gradient, regs)
                                        : illuminate(tf, normal, regs);
    if (composite(acc, combine(tf, colour), regs)) {
      out.terminated = k < last;
      break;
    }
  }
  out.rgb = composite_pixel(acc, regs.formats);
  return out;
}

}  // namespace dmvr
