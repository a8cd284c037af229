// dmvr::scan_displace: displacement mapping by scan conversion (DESIGN §5, thesis chapter 3),
// the float and fixed models. The unit scans each base triangle after its transformation to
// screen space and places one displaced point per pixel centre inside it, between the base
// point P and the maximally displaced point Q = P + scale·N: D = P + d(u, v)·(Q − P). Points on
// the triangle's edges sit where the edges cross the pixel rows and columns, computed from the
// edge alone (endpoints in a canonical order), so both triangles of an edge make the same
// points and the displaced mesh has no cracks. Two triangles per pixel step join consecutive
// rows (docs/interfaces.md §12).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "dmvr/displacement_map.h"
#include "dmvr/fixed/scan_displace.h"
#include "dmvr/mesh.h"
#include "dmvr/scan_control.h"
#include "dmvr/scene.h"

namespace dmvr {

// The transformation to the screen: clip = clip_from_world · (p, 1), screen x = (x/w + 1)/2 ·
// width, y = (1 − y/w)/2 · height (row 0 at the top), pixel centres at (i + 0.5, j + 0.5). The
// unit's geometry stage clips at the near plane and at a guard band around the screen.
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
  // Homogeneous screen coordinates (sx·w, sy·w, z, w) of clip coordinates, and back.
  glm::dvec4 homogeneous_screen(const glm::dvec4& clip) const {
    return {(clip.x + clip.w) * 0.5 * width, (clip.w - clip.y) * 0.5 * height, clip.z, clip.w};
  }
  glm::dvec4 clip(const glm::dvec4& h) const {
    return {2.0 * h.x / width - h.w, h.w - 2.0 * h.y / height, h.z, h.w};
  }
};

// Points are homogeneous screen coordinates H = (sx·w, sy·w, z·w, w), positive multiples of the
// displaced point's (sx, sy, z, 1) that interpolate linearly on the screen: the base point at a
// pixel is (sx, sy, z, 1), the maximal point Q its homogeneous screen coordinates over the base
// point's clip w. Shared points are shared indices.
using DisplacedMesh = ScanMesh<glm::dvec4>;

DisplacedMesh scan_displace(
    const TriangleMesh& base, const DisplacementMap& map, double scale, const ClipCamera& camera,
    ScanStats* stats = nullptr,
    TextureInterpolation texture_interpolation = TextureInterpolation::perspective);

// The fixed model (docs/interfaces.md §12.5): the same geometry stage in double, the vertices
// quantised to the unit's formats (dmvr/fixed/displace_formats.h), the unit in integers. Its
// points are the integer H, and `to_double` gives them as a DisplacedMesh, exactly.
// fixed_scan_input is its first half, the unit's input (the settings point into `map`).

// The fixed unit itself, given the input: the model's (scan_displace_unit) by default, or the
// RTL's (dmvr render --model rtl); its counts go into the stats.
using FixedScanUnit = std::function<FixedScanStream(const FixedScanInput&, ScanStats&)>;
FixedScanInput fixed_scan_input(
    const TriangleMesh& base, const DisplacementMap& map, double scale, const ClipCamera& camera,
    ScanStats* stats = nullptr,
    TextureInterpolation texture_interpolation = TextureInterpolation::perspective);
FixedDisplacedMesh scan_displace_fixed(
    const TriangleMesh& base, const DisplacementMap& map, double scale, const ClipCamera& camera,
    ScanStats* stats = nullptr,
    TextureInterpolation texture_interpolation = TextureInterpolation::perspective,
    const FixedScanUnit& unit = {});
DisplacedMesh to_double(const FixedDisplacedMesh& mesh);

// World positions of a displaced mesh's points (clip_from_world inverted), for the second pass.
std::vector<glm::dvec3> world_positions(const DisplacedMesh& mesh, const ClipCamera& camera);

}  // namespace dmvr
