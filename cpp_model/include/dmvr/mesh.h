// dmvr::TriangleMesh: the base surfaces of displacement mapping (DESIGN §5) and their PLY files.
// Every vertex carries a unit normal and texture coordinates; shared vertices are shared
// indices, so an edge is the same two vertices in both of its triangles.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace dmvr {

struct TriangleMesh {
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec3> normals;  // unit length, one per position
  std::vector<glm::dvec2> uv;       // one per position
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
};

// The unit icosphere: an icosahedron with vertices at the poles (0, ±1, 0), each triangle split
// into four `level` times, new vertices pushed onto the sphere. u = longitude / 2π in [0, 1)
// (0 on +z, growing towards +x), v = colatitude / π (0 at +y); the poles have u = 0. u wraps:
// a map on it must be periodic in u and constant along its first and last rows.
TriangleMesh make_icosphere(int level);

// A plane at y = 0 facing +y, `divisions` squares per side split into two triangles each. Its
// longer side spans [-1, 1] and its sides have the ratio `aspect` (x over z); u runs with x,
// v with z (v = 0 at z = -extent, the far side seen from the default camera).
TriangleMesh make_plane(int divisions, double aspect);

// Bicubic Bézier patches (the Newell teapot, ../shared/data/meshes/newell_teapot.txt: 'vertices
// N', N lines 'x y z', 'patches M', M lines of 16 control-point indices row by row), each
// evaluated on a grid of `divisions` squares per side, two triangles each. u runs along a
// patch's rows, v down its columns, both 0..1 per patch. The data's z is turned to +y, the
// whole centred on its bounding box and scaled to a bounding radius of 1. Positions are rounded
// to multiples of 2^-20 so that the points where patches meet are bit-identical; texture
// coordinates stay per patch, so a map must be 0 along its borders to displace the patches
// without cracks. Where a patch collapses to a point, the normal comes from just beside it.
TriangleMesh load_bezier_patches(const std::filesystem::path& file, int divisions);

// Binary little-endian PLY: double x y z (and nx ny nz when the mesh has normals), int32 faces,
// written beside the target and renamed, so a failed write leaves no partial file.
void write_ply(const TriangleMesh& mesh, const std::filesystem::path& file);

}  // namespace dmvr
