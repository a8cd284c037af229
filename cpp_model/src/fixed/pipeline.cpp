#include "dmvr/fixed/pipeline.h"

#include <algorithm>
#include <optional>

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
  std::optional<SubcubeWalk> walk;
  if (leap && ray.count > 0) walk.emplace(ray, leap->grid, regs.formats);
  bool empty = walk && leap->empty(walk->subcube());  // the walk's current sub-cube
  for (int64_t k = ray.k_first; k <= last; ++k) {
    // Leaps over the samples of empty sub-cubes (space_leap.h's rule): from k to the sub-cube's
    // exit, never past k_last nor more than kLeapRunMax in a row; in interval mode not from the
    // sample entering the sub-cube.
    int64_t run = 0;
    while (walk && k < last && run < kLeapRunMax) {
      const bool entered = walk->seek(k);
      if (entered) empty = leap->empty(walk->subcube());
      if (!empty || (regs.intervals && (k == ray.k_first || entered))) break;
      const int64_t to = std::min({walk->exit(), last, k + kLeapRunMax - run});
      out.skipped += static_cast<uint64_t>(to - k);
      run += to - k;
      k = to;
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
