// dmvr::rasterise: the ordinary raster pipeline of displacement mapping's second pass (DESIGN
// §5), in C++ only: near-plane clipping, a z-buffer, perspective-correct interpolation and Phong
// shading per pixel, optionally with Blinn's bump-mapped normals. Pixels whose centre lies on
// or inside a triangle are drawn (edges shared by two triangles may be drawn twice; never a gap).
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "dmvr/displacement_map.h"
#include "dmvr/image.h"
#include "dmvr/mesh.h"
#include "dmvr/scan_displace.h"
#include "dmvr/scene.h"

namespace dmvr {

struct RasterOptions {
  ShadingSpec shading;              // disabled: the colour unshaded
  glm::dvec3 colour{0.8, 0.8, 0.8};
  bool perspective = true;
  glm::dvec3 eye{0.0};              // perspective: the view vector points at the eye ...
  glm::dvec3 forward{0.0, 0.0, -1.0};  // ... parallel: against the view direction
  // Bump mapping: normals perturbed by the gradient of bump_scale·d(u, v) (Blinn 1978).
  const DisplacementMap* bump_map = nullptr;
  double bump_scale = 0.0;
};

// Lit on both sides; the background is black. The mesh's normals must be set.
Image rasterise(const TriangleMesh& mesh, const ClipCamera& camera, const RasterOptions& options);

// Vertex normals of a mesh whose shared vertices are shared indices: the area-weighted mean of
// the normals of the triangles around each vertex (zero-area triangles add nothing).
std::vector<glm::dvec3> vertex_normals(const std::vector<glm::dvec3>& positions,
                                       const std::vector<std::array<std::uint32_t, 3>>& triangles);

}  // namespace dmvr
