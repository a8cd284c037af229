// The fixed model's ray processing unit, one ray at a time: ray caster -> sample addressing ->
// (voxel memory) -> interpolation -> classification -> illumination -> combiner ->
// compositing or MIP -> pixel (DESIGN §2.2, docs/interfaces.md §8). Integers only.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/sample_address.h"
#include "dmvr/fixed/space_leap.h"
#include "dmvr/pixel_result.h"

namespace dmvr {

// The voxel memory as the pipeline reads it: one 32-bit word per voxel, x fastest.
struct VoxelMemory {
  Vec3i dims{};
  const std::vector<uint32_t>* words = nullptr;
  uint32_t read(const Vec3i& v) const {
    return (*words)[static_cast<std::size_t>((v[2] * dims[1] + v[1]) * dims[0] + v[0])];
  }
  // The eight neighbours of a sample, in the order dx + 2·dy + 4·dz (§8.3): the same words as
  // read() at each corner of the box, with the x, y and z address terms formed once per axis.
  std::array<uint32_t, 8> read_neighbours(const NeighbourBox& box) const {
    const uint32_t* data = words->data();
    const int64_t row = dims[0], slice = dims[0] * dims[1];
    const int64_t x[2] = {box.lo[0], box.hi[0]};
    const int64_t y[2] = {box.lo[1] * row, box.hi[1] * row};
    const int64_t z[2] = {box.lo[2] * slice, box.hi[2] * slice};
    std::array<uint32_t, 8> out;
    for (int i = 0; i < 8; ++i) out[i] = data[z[i >> 2] + y[(i >> 1) & 1] + x[i & 1]];
    return out;
  }
};

// With `leap` (composite mode only), the ray leaps over the samples of empty sub-cubes
// (fixed/space_leap.h); the image is the same.
PixelResult render_ray_fixed(const FrameRegisters& regs, const VoxelMemory& memory, int px,
                             int py, const OccupancyMap* leap = nullptr);

}  // namespace dmvr
