#include "dmvr/fixed/pipeline.h"

#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/composite.h"
#include "dmvr/fixed/illuminate.h"
#include "dmvr/fixed/interpolate.h"
#include "dmvr/fixed/ray_caster.h"
#include "dmvr/fixed/sample_address.h"

namespace dmvr {
namespace {

InterpolatedSample fetch_and_interpolate(const FrameRegisters& regs, const VoxelMemory& memory,
                                         const Vec3i& position) {
  const SampleAddress address = address_sample(position, regs.formats);
  std::array<uint32_t, 8> words;
  for (int i = 0; i < 8; ++i) words[i] = memory.read(neighbour(address.base, i, regs.vol_dim));
  return interpolate(words, address.weight, regs.formats);
}

}  // namespace

PixelResult render_ray_fixed(const FrameRegisters& regs, const VoxelMemory& memory, int px,
                                int py) {
  PixelResult out;
  const FixedRay ray = cast_ray(regs, px, py);
  const int64_t last = ray.k_first + ray.count - 1;
  if (regs.mip) {
    int64_t largest = -1;
    for (int64_t k = ray.k_first; k <= last; ++k) {
      const int64_t d = fetch_and_interpolate(regs, memory, sample_position(ray, k)).density;
      if (d > largest) largest = d;
    }
    out.samples = static_cast<uint64_t>(ray.count);
    out.rgb = mip_pixel(largest, regs);
    return out;
  }
  Accumulator acc;
  for (int64_t k = ray.k_first; k <= last; ++k) {
    const InterpolatedSample s = fetch_and_interpolate(regs, memory, sample_position(ray, k));
    const TfEntry tf = classify(s.density, regs);
    ++out.samples;
    // A transparent sample leaves the accumulators as they are; it is not shaded.
    if (tf.a > 0 && composite(acc, combine(tf, illuminate(tf, s.gradient, regs)), regs)) {
      out.terminated = k < last;
      break;
    }
  }
  out.rgb = composite_pixel(acc, regs.formats);
  return out;
}

}  // namespace dmvr
