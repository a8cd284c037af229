// The fixed model's ray processing unit, one ray at a time: ray caster -> sample addressing ->
// (voxel memory) -> interpolation -> classification -> illumination -> combiner ->
// compositing or MIP -> pixel (DESIGN §2.2, docs/interfaces.md §8). Integers only.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/pixel_result.h"

namespace dmvr {

// The voxel memory as the pipeline reads it: one 32-bit word per voxel, x fastest.
struct VoxelMemory {
  Vec3i dims{};
  const std::vector<uint32_t>* words = nullptr;
  uint32_t read(const Vec3i& v) const {
    return (*words)[static_cast<std::size_t>((v[2] * dims[1] + v[1]) * dims[0] + v[0])];
  }
};

PixelResult render_ray_fixed(const FrameRegisters& regs, const VoxelMemory& memory, int px,
                                int py);

}  // namespace dmvr
