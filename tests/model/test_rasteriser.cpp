// The second pass (rasteriser.h): coverage without gaps, the z-buffer, near-plane clipping,
// and bump mapping that leaves a flat map's image alone and shades a sloped one.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "dmvr/rasteriser.h"
#include "dmvr/surface_render.h"

namespace {

dmvr::ClipCamera front_camera(int size, double distance = 3.0) {
  dmvr::CameraSpec c;
  c.azimuth_deg = 0;
  c.elevation_deg = 0;
  c.distance = distance;
  c.width = c.height = size;
  return dmvr::make_clip_camera(dmvr::make_view(c, glm::dvec3(0.0), 1.0));
}

// A square in the plane z = `z` facing +z, two triangles sharing a diagonal.
dmvr::TriangleMesh square(double half, double z) {
  dmvr::TriangleMesh m;
  for (const glm::dvec2 p : {glm::dvec2(-half, -half), glm::dvec2(half, -half),
                             glm::dvec2(half, half), glm::dvec2(-half, half)}) {
    m.positions.push_back({p.x, p.y, z});
    m.normals.push_back({0.0, 0.0, 1.0});
    m.uv.push_back({(p.x / half + 1) / 2, (1 - p.y / half) / 2});
  }
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

int lit(const dmvr::Image& im) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += im.pixel(x, y)[0] > 0;
  return n;
}

TEST(Rasteriser, SharedEdgesLeaveNoGap) {
  const dmvr::ClipCamera cam = front_camera(64);
  dmvr::RasterOptions o;
  o.colour = {1.0, 1.0, 1.0};
  const dmvr::Image im = dmvr::rasterise(square(0.5, 0.0), cam, o);
  // A filled, convex region: every row between the first and last lit ones is one run.
  int rows = 0;
  for (int y = 0; y < 64; ++y) {
    int first = -1, last = -1, count = 0;
    for (int x = 0; x < 64; ++x)
      if (im.pixel(x, y)[0]) {
        if (first < 0) first = x;
        last = x;
        ++count;
      }
    if (count) {
      ++rows;
      EXPECT_EQ(count, last - first + 1) << "a gap in row " << y;
    }
  }
  EXPECT_GT(rows, 10);
}

TEST(Rasteriser, NearerSurfaceWinsAndTheNearPlaneClips) {
  const dmvr::ClipCamera cam = front_camera(32);
  dmvr::TriangleMesh both = square(0.8, -0.5);
  dmvr::TriangleMesh front = square(0.3, 0.5);
  for (auto t : front.triangles) {
    for (auto& i : t) i += 4;
    both.triangles.push_back(t);
  }
  both.positions.insert(both.positions.end(), front.positions.begin(), front.positions.end());
  both.normals.insert(both.normals.end(), front.normals.begin(), front.normals.end());
  both.uv.insert(both.uv.end(), front.uv.begin(), front.uv.end());
  dmvr::RasterOptions o;
  o.colour = {0.5, 0.5, 0.5};
  dmvr::Image far_first = dmvr::rasterise(both, cam, o);
  std::swap(both.triangles[0], both.triangles[2]);
  std::swap(both.triangles[1], both.triangles[3]);
  EXPECT_EQ(dmvr::rasterise(both, cam, o).rgb, far_first.rgb)
      << "the drawing order changed the image";
  // A square reaching behind the eye is clipped, not wrapped round.
  const dmvr::Image through = dmvr::rasterise(square(0.5, 3.2), cam, o);
  EXPECT_EQ(lit(through), 0);
  dmvr::TriangleMesh slanted = square(0.5, 0.0);
  slanted.positions[2].z = slanted.positions[3].z = 10.0;  // the top edge behind the eye
  EXPECT_GT(lit(dmvr::rasterise(slanted, cam, o)), 0);
}

TEST(Rasteriser, BumpMappingShadesSlopesOnly) {
  const dmvr::ClipCamera cam = front_camera(48);
  dmvr::RasterOptions o;
  o.shading.enabled = true;
  o.shading.light_dir = glm::dvec3(1.0, 0.0, 1.0);
  o.perspective = true;
  o.eye = {0.0, 0.0, 3.0};
  const dmvr::TriangleMesh m = square(0.6, 0.0);
  const dmvr::Image plain = dmvr::rasterise(m, cam, o);
  const dmvr::DisplacementMap flat = dmvr::synthetic_displacement_map("constant", 4);
  o.bump_map = &flat;
  o.bump_scale = 0.5;
  EXPECT_EQ(dmvr::rasterise(m, cam, o).rgb, plain.rgb);
  const dmvr::DisplacementMap step = dmvr::synthetic_displacement_map("step", 4);
  o.bump_map = &step;
  const dmvr::Image bumped = dmvr::rasterise(m, cam, o);
  // The ramp in the middle faces away from the light (+x): darker there, unchanged at the ends.
  EXPECT_LT(bumped.pixel(24, 24)[0], plain.pixel(24, 24)[0]);
  EXPECT_EQ(bumped.pixel(12, 24)[0], plain.pixel(12, 24)[0]);
}

}  // namespace
