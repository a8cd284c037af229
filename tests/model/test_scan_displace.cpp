// The scan displacement models (scan_displace.h), float and fixed alike: closed surfaces stay
// closed, zero displacement gives the base surface, the triangles of one base triangle cover it
// exactly once, and the extremes (slivers, off-screen parts, the near plane and the guard band,
// maximal displacement, a one-texel map, a map with a step) behave. The fixed model's
// tolerances come from its formats (displace_formats.h); the float model's are rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <utility>

#include <glm/geometric.hpp>

#include "dmvr/displacement_map.h"
#include "dmvr/error.h"
#include "dmvr/fixed/displace_formats.h"
#include "dmvr/mesh.h"
#include "dmvr/metrics.h"
#include "dmvr/scan_displace.h"
#include "dmvr/scene.h"
#include "dmvr/surface_render.h"

namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

enum class Model { floating, fixed };

dmvr::DisplacedMesh scan(Model model, const dmvr::TriangleMesh& base,
                         const dmvr::DisplacementMap& map, double scale,
                         const dmvr::ClipCamera& cam, dmvr::ScanStats* stats = nullptr,
                         dmvr::TextureInterpolation interpolation =
                             dmvr::TextureInterpolation::perspective) {
  if (model == Model::floating)
    return dmvr::scan_displace(base, map, scale, cam, stats, interpolation);
  return dmvr::to_double(dmvr::scan_displace_fixed(base, map, scale, cam, stats, interpolation));
}

class ScanDisplace : public ::testing::TestWithParam<Model> {
 protected:
  Model model() const { return GetParam(); }
  bool fixed() const { return GetParam() == Model::fixed; }
  // Distance, in world units, within which a point lies on its surface: rounding, or the fixed
  // unit's quantisation (1/4096 pixel on the screen and 2^-24 in depth, and a texel's 2^-16).
  double world_tolerance() const { return fixed() ? 2e-4 : 1e-9; }
  // Screen area, in square pixels per pixel of perimeter, by which the pieces may miss their
  // triangle: the fixed edge points lie within 1/256 pixel of the edge.
  double area_tolerance() const { return fixed() ? 2.0 / 256 : 1e-9; }
};

INSTANTIATE_TEST_SUITE_P(Models, ScanDisplace,
                         ::testing::Values(Model::floating, Model::fixed),
                         [](const auto& info) {
                           return info.param == Model::fixed ? "fixed" : "float";
                         });

// Each directed edge's count: a closed oriented surface has every edge once each way.
std::map<Edge, int> directed_edges(const dmvr::DisplacedMesh& m) {
  std::map<Edge, int> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  return edges;
}

// Edges that do not have exactly one of each direction (empty for a closed surface).
int open_edges(const dmvr::DisplacedMesh& m) {
  const std::map<Edge, int> edges = directed_edges(m);
  int open = 0;
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    open += n != 1 || back == edges.end() || back->second != 1;
  }
  return open;
}

dmvr::ClipCamera orbit_camera(double azimuth, double elevation, double distance, int width,
                              int height, dmvr::Projection projection, double radius) {
  dmvr::CameraSpec c;
  c.projection = projection;
  c.azimuth_deg = azimuth;
  c.elevation_deg = elevation;
  c.distance = distance;
  c.width = width;
  c.height = height;
  return dmvr::make_clip_camera(dmvr::make_view(c, glm::dvec3(0.0), radius));
}

// Twice the signed screen area of a triangle of homogeneous screen points, y down (the
// emitter's triangles are clockwise on the screen, so a ccw base seen from the front gives
// negative areas here).
double screen_area2(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c) {
  const glm::dvec2 p = glm::dvec2(a) / a.w, q = glm::dvec2(b) / b.w, r = glm::dvec2(c) / c.w;
  return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
}

double screen_perimeter(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c) {
  const glm::dvec2 p = glm::dvec2(a) / a.w, q = glm::dvec2(b) / b.w, r = glm::dvec2(c) / c.w;
  return glm::length(q - p) + glm::length(r - q) + glm::length(p - r);
}

TEST_P(ScanDisplace, ClosedSurfaceStaysClosed) {
  const dmvr::TriangleMesh sphere = dmvr::make_icosphere(2);
  dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("waves", 64);
  map.wrap_u = true;
  struct View {
    double azimuth, elevation, distance;
    int width, height;
    dmvr::Projection projection;
  };
  // Front, pole-on, grazing, odd sizes, parallel, and close enough to leave the screen.
  for (const View v : {View{20, 25, 3, 64, 64, dmvr::Projection::perspective},
                       View{0, 89.9, 3, 48, 80, dmvr::Projection::perspective},
                       View{-140, -60, 4, 97, 61, dmvr::Projection::parallel},
                       View{75, 5, 1.25, 64, 64, dmvr::Projection::perspective}}) {
    SCOPED_TRACE(std::to_string(v.azimuth) + "/" + std::to_string(v.elevation));
    const dmvr::ClipCamera cam =
        orbit_camera(v.azimuth, v.elevation, v.distance, v.width, v.height, v.projection, 1.2);
    std::vector<dmvr::DisplacedMesh> meshes;
    for (const auto interpolation :
         {dmvr::TextureInterpolation::perspective, dmvr::TextureInterpolation::screen}) {
      dmvr::ScanStats stats;
      const dmvr::DisplacedMesh m =
          scan(model(), sphere, map, 0.2, cam, &stats, interpolation);
      EXPECT_EQ(stats.base_triangles, sphere.triangles.size());
      EXPECT_EQ(stats.clipped_triangles + stats.culled_triangles, 0u);
      EXPECT_GT(m.triangles.size(), 4 * sphere.triangles.size()) << "hardly displaced";
      EXPECT_EQ(open_edges(m), 0);
      // Euler characteristic of a sphere: V - E + F = 2.
      const long e = static_cast<long>(directed_edges(m).size()) / 2;
      EXPECT_EQ(static_cast<long>(m.points.size()) - e + static_cast<long>(m.triangles.size()), 2);
      for (const glm::dvec4& p : m.points) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z + p.w));
      meshes.push_back(m);
    }
    // Screen-space texture coordinates are exact in parallel projection (w = 1) only.
    const bool same = meshes[0].points == meshes[1].points;
    EXPECT_EQ(same, v.projection == dmvr::Projection::parallel);
  }
}

// Random views, sizes, scales and interpolations: the displaced sphere stays closed. Views close
// to the sphere make large and sliver triangles, rows through vertices and grazing edges.
TEST_P(ScanDisplace, ClosedFromRandomViews) {
  const dmvr::TriangleMesh sphere = dmvr::make_icosphere(2);
  dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("waves", 32);
  map.wrap_u = true;
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> azimuth(-180, 180), elevation(-89, 89), unit(0, 1);
  for (int view = 0; view < 100; ++view) {
    const int width = 8 + static_cast<int>(unit(rng) * 160);
    const int height = 8 + static_cast<int>(unit(rng) * 160);
    const double distance = 1.6 + 3 * unit(rng), scale = 0.3 * unit(rng);
    const auto projection = unit(rng) < 0.3 ? dmvr::Projection::parallel
                                            : dmvr::Projection::perspective;
    const auto interpolation = unit(rng) < 0.5 ? dmvr::TextureInterpolation::perspective
                                               : dmvr::TextureInterpolation::screen;
    SCOPED_TRACE("view " + std::to_string(view));
    const dmvr::ClipCamera cam = orbit_camera(azimuth(rng), elevation(rng), distance, width,
                                              height, projection, 1.0 + scale);
    dmvr::ScanStats stats;
    const dmvr::DisplacedMesh m = scan(model(), sphere, map, scale, cam, &stats, interpolation);
    ASSERT_EQ(stats.clipped_triangles + stats.culled_triangles, 0u);
    ASSERT_EQ(open_edges(m), 0);
    const long e = static_cast<long>(directed_edges(m).size()) / 2;
    ASSERT_EQ(static_cast<long>(m.points.size()) - e + static_cast<long>(m.triangles.size()), 2);
  }
}

TEST_P(ScanDisplace, ZeroDisplacementGivesTheBaseSurface) {
  const dmvr::TriangleMesh plane = dmvr::make_plane(4, 1.5);
  const dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("text", 32);
  const dmvr::ClipCamera cam =
      orbit_camera(30, 50, 2.5, 80, 64, dmvr::Projection::perspective, 1.3);
  const dmvr::DisplacedMesh m = scan(model(), plane, map, 0.0, cam);
  ASSERT_GT(m.points.size(), 1000u);
  const double tolerance = world_tolerance();
  for (const glm::dvec3& p : dmvr::world_positions(m, cam)) {
    EXPECT_NEAR(p.y, 0.0, tolerance);
    EXPECT_LE(std::abs(p.x), 1.0 + tolerance);
    EXPECT_LE(std::abs(p.z), 1.0 / 1.5 + tolerance);
  }
  // The pieces cover the base's screen area, none reversed.
  double base_area = 0.0, pieces = 0.0, perimeter = 0.0;
  for (const auto& t : plane.triangles) {
    glm::dvec4 c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = cam.homogeneous_screen(cam.clip_from_world * glm::dvec4(plane.positions[t[k]], 1.0));
    base_area += screen_area2(c[0], c[1], c[2]);
    perimeter += screen_perimeter(c[0], c[1], c[2]);
  }
  double reversed = 0.0;
  for (const auto& t : m.triangles) {
    const double a = screen_area2(m.points[t[0]], m.points[t[1]], m.points[t[2]]);
    reversed += std::max(a, 0.0);
    pieces += a;
  }
  EXPECT_LE(reversed, fixed() ? area_tolerance() * perimeter : 1e-9) << "reversed pieces";
  EXPECT_NEAR(pieces, base_area, fixed() ? area_tolerance() * perimeter
                                         : 1e-9 * std::abs(base_area));
}

// One triangle in clip space (clip_from_world the identity or a projective map), zero
// displacement: its pieces tile it exactly, however it meets the pixel grid.
TEST_P(ScanDisplace, PiecesTileTheirTriangle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1.6, 1.6);
  const dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("constant", 1);
  dmvr::ClipCamera flat;
  flat.width = 24;
  flat.height = 16;
  dmvr::ClipCamera projective = flat;
  projective.clip_from_world[2][3] = 0.4;  // w = 1 + 0.4 z
  std::vector<std::array<glm::dvec3, 3>> triangles;
  for (int i = 0; i < 300; ++i)
    triangles.push_back({glm::dvec3(coord(rng), coord(rng), coord(rng)),
                         glm::dvec3(coord(rng), coord(rng), coord(rng)),
                         glm::dvec3(coord(rng), coord(rng), coord(rng))});
  // Slivers, vertices on pixel rows and centres, flat tops and bottoms, a triangle between
  // pixel centres, one wholly off screen, a collinear one.
  const double row = 2.0 / 16, col = 2.0 / 24;  // one pixel in clip units
  triangles.push_back({glm::dvec3(-1, 1 - 3.5 * row, 0), glm::dvec3(1, 1 - 3.5 * row, 0),
                       glm::dvec3(0.1, 1 - 9.5 * row, 0)});
  triangles.push_back({glm::dvec3(-0.9, 0.3, 0), glm::dvec3(0.9, 0.3001, 0),
                       glm::dvec3(0.95, 0.2, 0)});
  triangles.push_back({glm::dvec3(0.5 * col, 0.1 * row, 0), glm::dvec3(0.9 * col, 0.2 * row, 0),
                       glm::dvec3(0.6 * col, 0.45 * row, 0)});
  triangles.push_back({glm::dvec3(-1 + 2.5 * col, 1 - 0.5 * row, 0),
                       glm::dvec3(-1 + 2.5 * col, 1 - 6.5 * row, 0),
                       glm::dvec3(-1 + 8.5 * col, 1 - 6.5 * row, 0)});
  triangles.push_back({glm::dvec3(3, 3, 0), glm::dvec3(4, 3, 0), glm::dvec3(3, 5, 0)});
  triangles.push_back({glm::dvec3(-1, -1, 0), glm::dvec3(0, 0, 0), glm::dvec3(1, 1, 0)});
  for (const dmvr::ClipCamera* cam : {&flat, &projective}) {
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      SCOPED_TRACE(i);
      dmvr::TriangleMesh base;
      for (const glm::dvec3& p : triangles[i]) {
        base.positions.push_back(p);
        base.normals.push_back({0.0, 0.0, 1.0});
        base.uv.push_back({0.5, 0.5});
      }
      base.triangles.push_back({0, 1, 2});
      const dmvr::DisplacedMesh m = scan(model(), base, map, 0.0, *cam);
      glm::dvec4 c[3];
      for (int k = 0; k < 3; ++k)
        c[k] = cam->homogeneous_screen(cam->clip_from_world * glm::dvec4(triangles[i][k], 1.0));
      const double area = screen_area2(c[0], c[1], c[2]);
      const double tolerance = fixed() ? area_tolerance() * screen_perimeter(c[0], c[1], c[2])
                                       : 1e-9 * (1.0 + std::abs(area));
      // Reversed pieces: none in float; in fixed, slivers folded by the rounding of the edge
      // points (within 1/512 pixel of their edge), so thinner than that along the perimeter.
      double pieces = 0.0, reversed = 0.0;
      for (const auto& t : m.triangles) {
        const double a = screen_area2(m.points[t[0]], m.points[t[1]], m.points[t[2]]);
        reversed += std::max(0.0, -a * (area < 0 ? -1.0 : 1.0));
        pieces += a;
      }
      EXPECT_LE(reversed, fixed() ? tolerance : 1e-9 * (1.0 + std::abs(area)));
      EXPECT_NEAR(pieces, area, tolerance);
      // A manifold piece with a boundary (a collinear triangle may weld coincident points).
      if (std::abs(area) < 1e-6) continue;
      const std::map<Edge, int> edges = directed_edges(m);
      int boundary = 0;
      for (const auto& [e, n] : edges) {
        EXPECT_EQ(n, 1);
        boundary += !edges.count({e.second, e.first});
      }
      EXPECT_GE(boundary, 3);
    }
  }
}

TEST_P(ScanDisplace, MaximalDisplacementReachesTheMaximalPoint) {
  const dmvr::TriangleMesh plane = dmvr::make_plane(3, 1.0);
  const dmvr::DisplacementMap constant = dmvr::synthetic_displacement_map("constant", 1);
  const dmvr::ClipCamera cam =
      orbit_camera(-20, 35, 3.0, 64, 64, dmvr::Projection::perspective, 1.5);
  const dmvr::DisplacedMesh m = scan(model(), plane, constant, 0.3, cam);
  ASSERT_GT(m.points.size(), 500u);
  for (const glm::dvec3& p : dmvr::world_positions(m, cam))
    EXPECT_NEAR(p.y, 0.3, world_tolerance());
}

TEST_P(ScanDisplace, OneTexelMapAndAStep) {
  const dmvr::TriangleMesh plane = dmvr::make_plane(2, 1.0);
  const dmvr::ClipCamera cam =
      orbit_camera(0, 60, 2.5, 64, 64, dmvr::Projection::parallel, 1.5);
  dmvr::DisplacementMap one = dmvr::synthetic_displacement_map("constant", 1);
  one.texels[0] = 16384;
  for (const glm::dvec3& p : dmvr::world_positions(scan(model(), plane, one, 0.5, cam), cam))
    EXPECT_NEAR(p.y, 0.5 * 16384 / 65535.0, world_tolerance());
  // The step map (0 below u = 0.5, 1 above, bilinear between the two middle texels).
  const dmvr::DisplacementMap step = dmvr::synthetic_displacement_map("step", 8);
  const dmvr::DisplacedMesh m = scan(model(), plane, step, 0.5, cam);
  int low = 0, high = 0;
  for (const glm::dvec3& p : dmvr::world_positions(m, cam)) {
    // The plane's x is 2u - 1; the ramp lies between texel centres 3.5/8 and 4.5/8.
    const double u = 0.5 * (p.x + 1.0);
    if (u < 3.5 / 8 - 0.01) {
      EXPECT_NEAR(p.y, 0.0, world_tolerance());
      ++low;
    } else if (u > 4.5 / 8 + 0.01) {
      EXPECT_NEAR(p.y, 0.5, world_tolerance());
      ++high;
    }
  }
  EXPECT_GT(low, 100);
  EXPECT_GT(high, 100);
  for (const auto& [e, n] : directed_edges(m)) EXPECT_EQ(n, 1);
}

TEST_P(ScanDisplace, NearPlaneClipsAndEverythingStaysFinite) {
  const dmvr::TriangleMesh sphere = dmvr::make_icosphere(2);
  dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("waves", 32);
  map.wrap_u = true;
  // The eye inside the sphere: the near plane (1/1000 of the radius in front of it) cuts the
  // triangles around it, vertices close to it have w near zero, those behind it are culled.
  const dmvr::ClipCamera cam =
      orbit_camera(10, 10, 0.9, 64, 64, dmvr::Projection::perspective, 1.0);
  // Ten times the radius is too large for the fixed formats: clamped, counted, still finite.
  for (const double scale : {0.1, 10.0}) {
    SCOPED_TRACE(scale);
    dmvr::ScanStats stats;
    const dmvr::DisplacedMesh m = scan(model(), sphere, map, scale, cam, &stats);
    EXPECT_GT(stats.clipped_triangles, 0u);
    EXPECT_GT(stats.culled_triangles, 0u);
    EXPECT_EQ(stats.saturated_values > 0, fixed() && scale > 1.0);
    EXPECT_GT(m.triangles.size(), 1000u);
    for (const glm::dvec4& p : m.points) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z + p.w));
    for (const auto& [e, n] : directed_edges(m)) EXPECT_EQ(n, 1);
  }
}

// A vertex far outside the screen: the guard band (GUARD_PIXELS around the screen) clips the
// triangle, every point stays within it, no value saturates, and the pieces tile the clipped
// triangle.
TEST_P(ScanDisplace, GuardBandClipsFarVertices) {
  const dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("constant", 1);
  dmvr::ClipCamera cam;  // clip = world: sx = (x + 1) / 2 · 24, sy = (1 - y) / 2 · 16
  cam.width = 24;
  cam.height = 16;
  dmvr::TriangleMesh base;
  base.positions = {{-0.5, -0.5, 0}, {1e4, 0.5, 0}, {0.5, 0.5, 0}};
  base.normals.assign(3, {0.0, 0.0, 1.0});
  base.uv.assign(3, {0.5, 0.5});
  base.triangles = {{0, 1, 2}};
  dmvr::ScanStats stats;
  const dmvr::DisplacedMesh m = scan(model(), base, map, 0.0, cam, &stats);
  EXPECT_EQ(stats.clipped_triangles, 1u);
  EXPECT_EQ(stats.saturated_values, 0u);
  const double g = dmvr::kDisplaceFormats.guard_pixels;
  double pieces = 0.0;
  for (const glm::dvec4& p : m.points) {
    EXPECT_LE(p.x / p.w, cam.width + g + 1e-6);
    EXPECT_GE(p.x / p.w, 6.0 - 1e-6);
  }
  for (const auto& t : m.triangles)
    pieces += screen_area2(m.points[t[0]], m.points[t[1]], m.points[t[2]]);
  // The triangle in pixels: (6, 12), (120012, 4), (18, 4), cut at sx = 24 + G; twice its area.
  const double right = cam.width + g, x1 = 120012.0;
  const double top = (right - 6.0) / (x1 - 6.0);
  const glm::dvec2 a{6, 12}, c{18, 4}, on_top{right, 4}, on_long{right, 12 + top * (4 - 12)};
  const auto area2 = [](glm::dvec2 p, glm::dvec2 q, glm::dvec2 r) {
    return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  };
  const double clipped = area2(a, on_long, on_top) + area2(a, on_top, c);
  const double perimeter = glm::length(on_long - a) + glm::length(on_top - on_long) +
                           glm::length(c - on_top) + glm::length(a - c);
  EXPECT_NEAR(std::abs(pieces), std::abs(clipped),
              fixed() ? area_tolerance() * perimeter : 1e-9 * std::abs(clipped));
}

}  // namespace

namespace {

// The displaced image against the dense reference of the same surface: close, with nearly the
// same silhouette; bump mapping keeps the base's silhouette and misses the displaced one.
TEST(ScanDisplace, ImageFollowsTheDenseReferenceBumpMappingMissesItsSilhouette) {
  dmvr::Scene scene = dmvr::load_scene(std::string(DMVR_ASSETS) + "/scenes/displace_sphere.json");
  scene.camera.width = scene.camera.height = 96;
  const auto image_of = [&](dmvr::DisplaceTechnique t) {
    scene.surface->technique = t;
    return dmvr::render_surface(scene).image;
  };
  const dmvr::Image reference = image_of(dmvr::DisplaceTechnique::reference);
  const dmvr::ImageDifference scan =
      dmvr::compare_images(image_of(dmvr::DisplaceTechnique::scan), reference);
  const dmvr::ImageDifference bump =
      dmvr::compare_images(image_of(dmvr::DisplaceTechnique::bump), reference);
  EXPECT_GT(scan.psnr_db, 25.0);
  EXPECT_LT(scan.coverage_difference, 0.01);
  EXPECT_GT(bump.coverage_difference, 4 * scan.coverage_difference);
  EXPECT_LT(bump.psnr_db, scan.psnr_db);
}

// The fixed unit follows the float one: nearly the same mesh and image.
TEST(ScanDisplace, FixedImageFollowsTheFloatOne) {
  dmvr::Scene scene = dmvr::load_scene(std::string(DMVR_ASSETS) + "/scenes/displace_sphere.json");
  scene.camera.width = scene.camera.height = 96;
  const dmvr::SurfaceInputs inputs = dmvr::load_surface(scene);
  const dmvr::SurfaceResult floating = dmvr::render_surface(scene, inputs);
  const dmvr::SurfaceResult fixed = dmvr::render_surface(scene, inputs, dmvr::ScanModel::fixed);
  EXPECT_EQ(fixed.scan.saturated_values, 0u);
  EXPECT_NEAR(static_cast<double>(fixed.mesh.triangles.size()),
              static_cast<double>(floating.mesh.triangles.size()),
              0.01 * static_cast<double>(floating.mesh.triangles.size()));
  EXPECT_GT(dmvr::compare_images(fixed.image, floating.image).psnr_db, 45.0);
}


}  // namespace

namespace {

// The teapot's patches meet at bit-identical points and the map is 0 along their borders, so
// the displaced mesh is open only along the teapot's own boundary (spout, handle, lid): every
// edge that has no reverse lies on an open edge of the base.
TEST_P(ScanDisplace, TeapotPatchesMeetWithoutCracks) {
  const dmvr::TriangleMesh teapot = dmvr::load_bezier_patches(
      std::string(DMVR_SHARED_DATA) + "/meshes/newell_teapot.txt", 4);
  ASSERT_EQ(teapot.triangles.size(), 32u * 4 * 4 * 2);
  // The base's open edges, its vertices joined by position.
  std::map<std::array<double, 3>, std::uint32_t> by_position;
  std::vector<std::uint32_t> joined;
  for (const glm::dvec3& p : teapot.positions)
    joined.push_back(by_position.emplace(std::array{p.x, p.y, p.z},
                                         static_cast<std::uint32_t>(by_position.size()))
                         .first->second);
  std::map<Edge, int> base_edges;
  for (const auto& t : teapot.triangles)
    for (int k = 0; k < 3; ++k)
      if (joined[t[k]] != joined[t[(k + 1) % 3]])
        ++base_edges[{joined[t[k]], joined[t[(k + 1) % 3]]}];
  std::vector<std::pair<glm::dvec3, glm::dvec3>> open;
  for (const auto& [e, n] : base_edges)
    if (!base_edges.count({e.second, e.first})) {
      std::pair<glm::dvec3, glm::dvec3> segment;
      for (const auto& [p, i] : by_position) {
        if (i == e.first) segment.first = {p[0], p[1], p[2]};
        if (i == e.second) segment.second = {p[0], p[1], p[2]};
      }
      open.push_back(segment);
    }
  ASSERT_LT(open.size(), base_edges.size() / 10) << "the patches' borders do not meet";

  const dmvr::DisplacementMap bumps = dmvr::synthetic_displacement_map("bumps", 64);
  const dmvr::ClipCamera cam =
      orbit_camera(35, 25, 3.2, 96, 96, dmvr::Projection::perspective, 1.05);
  const dmvr::DisplacedMesh m = scan(model(), teapot, bumps, 0.05, cam);
  const std::vector<glm::dvec3> world = dmvr::world_positions(m, cam);
  const auto on_open_base_edge = [&](const glm::dvec3& p) {
    for (const auto& [a, b] : open) {
      const glm::dvec3 ab = b - a;
      const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
      if (glm::length(a + t * ab - p) < std::max(1e-7, world_tolerance())) return true;
    }
    return false;
  };
  const std::map<Edge, int> edges = directed_edges(m);
  int displaced_open = 0;
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    if (edges.count({e.second, e.first})) continue;
    ++displaced_open;
    EXPECT_TRUE(on_open_base_edge(world[e.first]) && on_open_base_edge(world[e.second]))
        << "a crack at " << world[e.first].x << ", " << world[e.first].y << ", "
        << world[e.first].z;
  }
  EXPECT_GT(displaced_open, 0);
}

}  // namespace

namespace {

TEST(BezierPatches, BadFilesGiveOneErrorNamingFileAndLine) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "dmvr_bad_patches.txt";
  struct Case {
    const char* text;
    const char* words;
  };
  for (const Case& c : {Case{"vertices 1\n0 0\n", ":2: expected three numbers"},
                        Case{"vertices 1\n0 0 0\npatches 1\n0 0 0\n", ":4: expected 16 indices"},
                        Case{"vertices 1\n0 0 0\npatches 1\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1\n",
                             ":4: expected 16 indices of the 1 vertices"},
                        Case{"vertices 1\n0 0 0\npatches 2\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n",
                             "expected 2 patches, found 1"},
                        Case{"vertices 0\n", ":1: expected a count"},
                        Case{"vertices 1\n0 0 0\n1 1 1\n", ":3: unexpected line"}}) {
    SCOPED_TRACE(c.text);
    std::ofstream(file) << c.text;
    try {
      dmvr::load_bezier_patches(file, 2);
      ADD_FAILURE() << "accepted";
    } catch (const dmvr::Error& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(file);
  EXPECT_THROW(dmvr::load_bezier_patches("/nonexistent/patches.txt", 2), dmvr::Error);
}

}  // namespace
