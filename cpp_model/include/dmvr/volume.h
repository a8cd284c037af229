// dmvr::Volume: a scalar volume as stored (8 or 16 bit), x fastest, then y, then z.
// World space is voxel index space scaled by spacing (DESIGN §6).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace dmvr {

struct Volume {
  glm::ivec3 dims{0, 0, 0};
  glm::dvec3 spacing{1.0, 1.0, 1.0};
  int bits = 8;                  // 8 or 16: the width of the stored values
  std::vector<uint16_t> voxels;  // dims.x * dims.y * dims.z values
  std::string name;              // file name or synthetic description, for messages

  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims.y + y) * dims.x + x;
  }
  uint16_t at(int x, int y, int z) const { return voxels[index(x, y, z)]; }
  std::size_t count() const {
    return static_cast<std::size_t>(dims.x) * dims.y * dims.z;
  }
  // Largest value the stored width can hold: 255 or 65535.
  uint32_t max_stored() const { return bits == 8 ? 0xffu : 0xffffu; }
};

}  // namespace dmvr
