// The volume a scene names: loaded from its file or made by the synthetic generator, then
// resampled when the scene asks.
#pragma once

#include <glm/vec3.hpp>

#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr {

Volume load_scene_volume(const Scene& scene);

// `volume` on a grid of `dims` (each >= 2) over the same box: voxel 0 and dims - 1 of each axis
// at the ends of the original's, the spacing scaled to match (an axis of one voxel keeps its
// spacing and repeats the voxel); values trilinear, rounded to nearest. The stored width carries
// over; the name says "resampled".
Volume resample_volume(const Volume& volume, glm::ivec3 dims);

}  // namespace dmvr
