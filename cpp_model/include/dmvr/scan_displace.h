// dmvr::scan_displace: displacement mapping by scan conversion (DESIGN §5, thesis chapter 3), the
// float model. The unit scans each base triangle after its transformation to screen space and
// places one displaced point per pixel centre inside it, between the base point P and the
// maximally displaced point Q = P + scale·N: D = P + d(u, v)·(Q − P). Points on the triangle's
// edges sit where the edges cross the pixel rows, computed from the edge alone (endpoints in a
// canonical order), so both triangles of an edge make the same points and the displaced mesh
// has no cracks. Two triangles per pixel step join consecutive rows (docs/interfaces.md §12).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "dmvr/displacement_map.h"
#include "dmvr/mesh.h"
#include "dmvr/scene.h"

namespace dmvr {

// The transformation to the screen: clip = clip_from_world · (p, 1), screen x = (x/w + 1)/2 ·
// width, y = (1 − y/w)/2 · height (row 0 at the top), pixel centres at (i + 0.5, j + 0.5).
struct ClipCamera {
  glm::dmat4 clip_from_world{1.0};
  int width = 0, height = 0;
  // Base points with clip w below this lie in front of the near plane and are clipped away
  // before the scan (perspective); parallel projections have w = 1.
  double near_w = 0.0;

  glm::dvec2 screen(const glm::dvec4& clip) const {
    const double q = 1.0 / clip.w;
    return {(clip.x * q + 1.0) * 0.5 * width, (1.0 - clip.y * q) * 0.5 * height};
  }
};

// Points are homogeneous clip coordinates, each the displaced point's times 1/w of its base
// point (so positive multiples of the true ones: the same screen position and depth). Shared
// points are shared indices: the emitter joins bit-identical points.
struct DisplacedMesh {
  std::vector<glm::dvec4> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise as the base's
};

struct ScanStats {
  std::uint64_t base_triangles = 0;     // triangles given
  std::uint64_t clipped_triangles = 0;  // of which the near plane cut off a part
  std::uint64_t culled_triangles = 0;   // of which all lies nearer than the near plane
  std::uint64_t scanned_triangles = 0;  // triangles scanned (clipping makes one or two)
  std::uint64_t rows = 0;               // pixel rows crossed, summed over scanned triangles
  std::uint64_t emitted_triangles = 0;  // in the displaced mesh
};

DisplacedMesh scan_displace(
    const TriangleMesh& base, const DisplacementMap& map, double scale, const ClipCamera& camera,
    ScanStats* stats = nullptr,
    TextureInterpolation texture_interpolation = TextureInterpolation::perspective);

// World positions of a displaced mesh's points (clip_from_world inverted), for the second pass.
std::vector<glm::dvec3> world_positions(const DisplacedMesh& mesh, const ClipCamera& camera);

}  // namespace dmvr
