#include "dmvr/surface_render.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "dmvr/rasteriser.h"

namespace dmvr {

DisplacementMap load_surface_map(const SurfaceSpec& surface) {
  DisplacementMap map = surface.map_file.empty()
                            ? synthetic_displacement_map(surface.map_synthetic, surface.map_size)
                            : load_displacement_map(surface.map_file);
  // The sphere's u runs round it; the plane's ends.
  map.wrap_u = surface.base == SurfaceBase::icosphere;
  return map;
}

TriangleMesh make_base_surface(const SurfaceSpec& surface, const DisplacementMap& map) {
  if (surface.base == SurfaceBase::icosphere) return make_icosphere(surface.level);
  if (surface.base == SurfaceBase::teapot)
    return load_bezier_patches(surface.patches, surface.divisions);
  return make_plane(surface.divisions, static_cast<double>(map.width) / map.height);
}

View make_surface_view(const Scene& scene, const TriangleMesh& base) {
  double radius = 0.0;
  for (const glm::dvec3& p : base.positions) radius = std::max(radius, glm::length(p));
  return make_view(scene.camera, glm::dvec3(0.0), radius + std::abs(scene.surface->scale));
}

ClipCamera make_clip_camera(const View& view) {
  ClipCamera c;
  c.width = view.width;
  c.height = view.height;
  const glm::dmat4 world_to_eye = glm::lookAt(view.eye, view.eye + view.forward, view.up);
  const double centre_distance = glm::dot(view.box_centre - view.eye, view.forward);
  const double far = centre_distance + view.box_radius;
  if (view.projection == Projection::perspective) {
    const double near = std::max(centre_distance - view.box_radius, 1e-3 * view.box_radius);
    c.clip_from_world = glm::frustum(-view.half_width * near, view.half_width * near,
                                     -view.half_height * near, view.half_height * near, near,
                                     far) *
                        world_to_eye;
    c.near_w = near;
  } else {
    c.clip_from_world = glm::ortho(-view.half_width, view.half_width, -view.half_height,
                                   view.half_height, centre_distance - view.box_radius, far) *
                        world_to_eye;
    c.near_w = 0.0;
  }
  return c;
}

TriangleMesh reference_surface(const TriangleMesh& base, const DisplacementMap& map,
                               double scale, const ClipCamera& camera) {
  TriangleMesh out;
  for (const auto& t : base.triangles) {
    std::array<glm::dvec3, 3> p, n;
    std::array<glm::dvec2, 3> uv;
    std::array<glm::dvec2, 3> screen;
    bool in_front = false;
    for (int k = 0; k < 3; ++k) {
      p[k] = base.positions[t[k]];
      n[k] = base.normals[t[k]];
      uv[k] = base.uv[t[k]];
      const glm::dvec4 c = camera.clip_from_world * glm::dvec4(p[k], 1.0);
      in_front = in_front || c.w >= camera.near_w;
      screen[k] = camera.screen({c.x, c.y, c.z, std::max(c.w, std::max(camera.near_w, 1e-9))});
      if (map.wrap_u && k > 0) uv[k].x = unwrapped_u(uv[0].x, uv[k].x);
    }
    if (!in_front) continue;
    const double longest = std::max({glm::length(screen[1] - screen[0]),
                                     glm::length(screen[2] - screen[1]),
                                     glm::length(screen[0] - screen[2])});
    const int steps = static_cast<int>(std::clamp(std::ceil(2.0 * longest), 1.0, 2048.0));
    const auto first = static_cast<std::uint32_t>(out.positions.size());
    // Vertex (i, j), i + j <= steps, at barycentric ((steps - i - j), i, j) / steps.
    const auto index = [&](int i, int j) {
      return first + static_cast<std::uint32_t>(j * (steps + 1) - j * (j - 1) / 2 + i);
    };
    for (int j = 0; j <= steps; ++j)
      for (int i = 0; i + j <= steps; ++i) {
        const double b1 = static_cast<double>(i) / steps, b2 = static_cast<double>(j) / steps;
        const double b0 = 1.0 - b1 - b2;
        const glm::dvec3 point = b0 * p[0] + b1 * p[1] + b2 * p[2];
        const glm::dvec3 normal = b0 * n[0] + b1 * n[1] + b2 * n[2];
        const glm::dvec2 at = b0 * uv[0] + b1 * uv[1] + b2 * uv[2];
        out.positions.push_back(point + map.sample(at.x, at.y) * scale * normal);
      }
    for (int j = 0; j < steps; ++j)
      for (int i = 0; i + j < steps; ++i) {
        out.triangles.push_back({index(i, j), index(i + 1, j), index(i, j + 1)});
        if (i + j + 1 < steps)
          out.triangles.push_back({index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
      }
  }
  out.normals = vertex_normals(out.positions, out.triangles);
  return out;
}

SurfaceInputs load_surface(const Scene& scene) {
  SurfaceInputs in;
  in.map = load_surface_map(*scene.surface);
  in.base = make_base_surface(*scene.surface, in.map);
  in.view = make_surface_view(scene, in.base);
  in.camera = make_clip_camera(in.view);
  return in;
}

SurfaceResult render_surface(const Scene& scene, ScanModel model) {
  return render_surface(scene, load_surface(scene), model);
}

SurfaceResult render_surface(const Scene& scene, const SurfaceInputs& inputs, ScanModel model,
                             const FixedScanUnit& rtl_unit) {
  if (model == ScanModel::rtl && !rtl_unit)
    throw std::logic_error("render_surface: the rtl model needs the RTL's unit");
  const auto start = std::chrono::steady_clock::now();
  const SurfaceSpec& surface = *scene.surface;
  const auto& [map, base, view, camera] = inputs;
  RasterOptions raster;
  raster.shading = scene.shading;
  raster.colour = surface.colour;
  raster.perspective = view.projection == Projection::perspective;
  raster.eye = view.eye;
  raster.forward = view.forward;
  SurfaceResult r;
  if (surface.technique == DisplaceTechnique::bump) {
    raster.bump_map = &map;
    raster.bump_scale = surface.scale;
    r.mesh = base;
  } else if (surface.technique == DisplaceTechnique::reference) {
    r.mesh = reference_surface(base, map, surface.scale, camera);
  } else {
    const DisplacedMesh displaced =
        model == ScanModel::floating
            ? scan_displace(base, map, surface.scale, camera, &r.scan,
                            surface.texture_interpolation)
            : to_double(scan_displace_fixed(base, map, surface.scale, camera, &r.scan,
                                            surface.texture_interpolation,
                                            model == ScanModel::rtl ? rtl_unit
                                                                    : FixedScanUnit{}));
    r.mesh.positions = world_positions(displaced, camera);
    r.mesh.triangles = displaced.triangles;
    r.mesh.normals = vertex_normals(r.mesh.positions, r.mesh.triangles);
  }
  r.image = rasterise(r.mesh, camera, raster);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace dmvr
