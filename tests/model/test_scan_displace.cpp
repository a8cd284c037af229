// The scan displacement float model (scan_displace.h): closed surfaces stay closed, zero
// displacement gives the base surface, the triangles of one base triangle cover it exactly once,
// and the extremes (slivers, off-screen parts, the near plane, maximal displacement, a one-texel
// map, a map with a step) behave.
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
#include "dmvr/mesh.h"
#include "dmvr/metrics.h"
#include "dmvr/scan_displace.h"
#include "dmvr/scene.h"
#include "dmvr/surface_render.h"

namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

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

// Twice the signed screen area of a point triangle, y down (the emitter's triangles are
// clockwise on the screen, so a ccw base seen from the front gives negative areas here).
double screen_area2(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c,
                    const dmvr::ClipCamera& cam) {
  const glm::dvec2 p = cam.screen(a), q = cam.screen(b), r = cam.screen(c);
  return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
}

TEST(ScanDisplace, ClosedSurfaceStaysClosed) {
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
          dmvr::scan_displace(sphere, map, 0.2, cam, &stats, interpolation);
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

TEST(ScanDisplace, ZeroDisplacementGivesTheBaseSurface) {
  const dmvr::TriangleMesh plane = dmvr::make_plane(4, 1.5);
  const dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("text", 32);
  const dmvr::ClipCamera cam =
      orbit_camera(30, 50, 2.5, 80, 64, dmvr::Projection::perspective, 1.3);
  const dmvr::DisplacedMesh m = dmvr::scan_displace(plane, map, 0.0, cam);
  ASSERT_GT(m.points.size(), 1000u);
  for (const glm::dvec3& p : dmvr::world_positions(m, cam)) {
    EXPECT_NEAR(p.y, 0.0, 1e-9);
    EXPECT_LE(std::abs(p.x), 1.0 + 1e-9);
    EXPECT_LE(std::abs(p.z), 1.0 / 1.5 + 1e-9);
  }
  // The pieces cover the base's screen area, none reversed.
  double base_area = 0.0, pieces = 0.0;
  for (const auto& t : plane.triangles) {
    glm::dvec4 c[3];
    for (int k = 0; k < 3; ++k) c[k] = cam.clip_from_world * glm::dvec4(plane.positions[t[k]], 1.0);
    base_area += screen_area2(c[0], c[1], c[2], cam);
  }
  for (const auto& t : m.triangles) {
    const double a = screen_area2(m.points[t[0]], m.points[t[1]], m.points[t[2]], cam);
    EXPECT_LE(a, 1e-9) << "a reversed piece";
    pieces += a;
  }
  EXPECT_NEAR(pieces, base_area, 1e-9 * std::abs(base_area));
}

// One triangle in clip space (clip_from_world the identity or a projective map), zero
// displacement: its pieces tile it exactly, however it meets the pixel grid.
TEST(ScanDisplace, PiecesTileTheirTriangle) {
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
      const dmvr::DisplacedMesh m = dmvr::scan_displace(base, map, 0.0, *cam);
      glm::dvec4 c[3];
      for (int k = 0; k < 3; ++k) c[k] = cam->clip_from_world * glm::dvec4(triangles[i][k], 1.0);
      const double area = screen_area2(c[0], c[1], c[2], *cam);
      double pieces = 0.0;
      for (const auto& t : m.triangles) {
        const double a = screen_area2(m.points[t[0]], m.points[t[1]], m.points[t[2]], *cam);
        EXPECT_GE(a * (area < 0 ? -1.0 : 1.0), -1e-9 * (1.0 + std::abs(area)));
        pieces += a;
      }
      EXPECT_NEAR(pieces, area, 1e-9 * (1.0 + std::abs(area)));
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

TEST(ScanDisplace, MaximalDisplacementReachesTheMaximalPoint) {
  const dmvr::TriangleMesh plane = dmvr::make_plane(3, 1.0);
  const dmvr::DisplacementMap constant = dmvr::synthetic_displacement_map("constant", 1);
  const dmvr::ClipCamera cam =
      orbit_camera(-20, 35, 3.0, 64, 64, dmvr::Projection::perspective, 1.5);
  const dmvr::DisplacedMesh m = dmvr::scan_displace(plane, constant, 0.3, cam);
  ASSERT_GT(m.points.size(), 500u);
  for (const glm::dvec3& p : dmvr::world_positions(m, cam)) EXPECT_NEAR(p.y, 0.3, 1e-9);
}

TEST(ScanDisplace, OneTexelMapAndAStep) {
  const dmvr::TriangleMesh plane = dmvr::make_plane(2, 1.0);
  const dmvr::ClipCamera cam =
      orbit_camera(0, 60, 2.5, 64, 64, dmvr::Projection::parallel, 1.5);
  dmvr::DisplacementMap one = dmvr::synthetic_displacement_map("constant", 1);
  one.texels[0] = 16384;
  for (const glm::dvec3& p : dmvr::world_positions(dmvr::scan_displace(plane, one, 0.5, cam), cam))
    EXPECT_NEAR(p.y, 0.5 * 16384 / 65535.0, 1e-9);
  // The step map (0 below u = 0.5, 1 above, bilinear between the two middle texels).
  const dmvr::DisplacementMap step = dmvr::synthetic_displacement_map("step", 8);
  const dmvr::DisplacedMesh m = dmvr::scan_displace(plane, step, 0.5, cam);
  int low = 0, high = 0;
  for (const glm::dvec3& p : dmvr::world_positions(m, cam)) {
    // The plane's x is 2u - 1; the ramp lies between texel centres 3.5/8 and 4.5/8.
    const double u = 0.5 * (p.x + 1.0);
    if (u < 3.5 / 8 - 0.01) {
      EXPECT_NEAR(p.y, 0.0, 1e-9);
      ++low;
    } else if (u > 4.5 / 8 + 0.01) {
      EXPECT_NEAR(p.y, 0.5, 1e-9);
      ++high;
    }
  }
  EXPECT_GT(low, 100);
  EXPECT_GT(high, 100);
  for (const auto& [e, n] : directed_edges(m)) EXPECT_EQ(n, 1);
}

TEST(ScanDisplace, NearPlaneClipsAndEverythingStaysFinite) {
  const dmvr::TriangleMesh sphere = dmvr::make_icosphere(2);
  dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("waves", 32);
  map.wrap_u = true;
  // The eye inside the sphere: the near plane (1/1000 of the radius in front of it) cuts the
  // triangles around it, vertices close to it have w near zero, those behind it are culled.
  const dmvr::ClipCamera cam =
      orbit_camera(10, 10, 0.9, 64, 64, dmvr::Projection::perspective, 1.0);
  dmvr::ScanStats stats;
  const dmvr::DisplacedMesh m = dmvr::scan_displace(sphere, map, 0.1, cam, &stats);
  EXPECT_GT(stats.clipped_triangles, 0u);
  EXPECT_GT(stats.culled_triangles, 0u);
  EXPECT_GT(m.triangles.size(), 1000u);
  for (const glm::dvec4& p : m.points) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z + p.w));
  for (const auto& [e, n] : directed_edges(m)) EXPECT_EQ(n, 1);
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

}  // namespace

namespace {

// The teapot's patches meet at bit-identical points and the map is 0 along their borders, so
// the displaced mesh is open only along the teapot's own boundary (spout, handle, lid): every
// edge that has no reverse lies on an open edge of the base.
TEST(ScanDisplace, TeapotPatchesMeetWithoutCracks) {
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
  const dmvr::DisplacedMesh m = dmvr::scan_displace(teapot, bumps, 0.05, cam);
  const std::vector<glm::dvec3> world = dmvr::world_positions(m, cam);
  const auto on_open_base_edge = [&](const glm::dvec3& p) {
    for (const auto& [a, b] : open) {
      const glm::dvec3 ab = b - a;
      const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
      if (glm::length(a + t * ab - p) < 1e-7) return true;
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
