// The host side of the fixed model (docs/interfaces.md §8.1, §8.4): scene and volume to the
// integer registers, tables and voxel words the ray processing unit receives. Floating point is
// allowed here (DESIGN §2.1); what leaves is integers.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/formats.h"
#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr {

// How stored values map into the voxel word (§8.4): density field = stored·(2^D - 1)/density_range
// (rounded half up), gradient field = gradient · 2^gradient_exponent (rounded, saturated).
struct VoxelMapping {
  int64_t density_range = 255;
  int gradient_exponent = 0;
};

// R_v of §8.4: 2^bitlen(largest stored value) - 1 (at least 1), the stored value that maps to
// the last table entry. The float model's table uses it too, so both models classify at the same
// densities.
int64_t density_range(const Volume& volume);

VoxelMapping voxel_mapping(const Volume& volume, const std::vector<glm::dvec3>& gradients,
                           const Formats& f);

// One 32-bit word per voxel, x fastest (the layout of Volume::voxels).
std::vector<uint32_t> make_voxel_words(const Volume& volume,
                                       const std::vector<glm::dvec3>& gradients,
                                       const VoxelMapping& mapping, const Formats& f);

// The SEED table of §8.2: 3 · 2^(S-2) entries.
std::vector<int64_t> make_rsqrt_seed(const Formats& f);

FrameRegisters make_frame_registers(const Scene& scene, const Volume& volume,
                                    const VoxelMapping& mapping, const Formats& f);
// The same, with the mapping of the scene's gradient filter (computes the gradients).
FrameRegisters make_frame_registers(const Scene& scene, const Volume& volume, const Formats& f);

}  // namespace dmvr
