// Volume loaders: NRRD (detached .nhdr and attached .nrrd), MetaImage (.mhd/.mha) and VTK legacy
// structured points (.vtk, BINARY), raw 8- and 16-bit integer samples only (DESIGN §6).
// Every problem with the input is a dmvr::Error whose message starts with the file's path and
// names the problem; a volume is returned only when it is complete.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <glm/vec3.hpp>

#include "dmvr/volume.h"

namespace dmvr {

// The most voxels dmvr loads or makes (2^31: 4 GiB of 16-bit samples).
inline constexpr std::uint64_t kMaxVolumeVoxels = std::uint64_t{1} << 31;

// Loads a volume, choosing the format by the file's extension (.nhdr, .nrrd, .mhd, .mha, .vtk).
// Signed sample types are accepted only when no sample is negative. Volume::name is the file name.
Volume load_volume(const std::filesystem::path& path);

// dims.x * dims.y * dims.z after checking that every size is at least 1 and that the product
// does not exceed kMaxVolumeVoxels; otherwise a dmvr::Error "<context> 0x66x66: ...".
// context names the caller and the field, e.g. "neghip.nhdr: sizes" or "make_sphere: dims".
std::size_t checked_voxel_count(glm::ivec3 dims, const std::string& context);

// "66x66x66", the way messages print sizes.
std::string dims_text(glm::ivec3 dims);

}  // namespace dmvr
