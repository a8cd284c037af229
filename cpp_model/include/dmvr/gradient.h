// Per-voxel gradients, precomputed as the VIZARD II voxel word stores them (DESIGN §2): in
// stored units per world unit, neighbour indices clamped to the box.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr {

// central: (v(i+1) - v(i-1)) / (2 s) per axis.
// sobel:   the same difference smoothed by [1 2 1] x [1 2 1] / 16 across the other two axes,
//          which makes the gradient magnitude less orientation-dependent.
std::vector<glm::dvec3> voxel_gradients(const Volume& volume, GradientFilter filter);

}  // namespace dmvr
