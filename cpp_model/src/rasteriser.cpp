#include "dmvr/rasteriser.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace dmvr {
namespace {

struct ClipVertex {
  glm::dvec4 clip;
  glm::dvec3 world, normal;
  glm::dvec2 uv;
};

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, double t) {
  return {a.clip + t * (b.clip - a.clip), a.world + t * (b.world - a.world),
          a.normal + t * (b.normal - a.normal), a.uv + t * (b.uv - a.uv)};
}

// Sutherland-Hodgman against the near plane z >= -w.
std::vector<ClipVertex> clip_near(const std::array<ClipVertex, 3>& v) {
  std::vector<ClipVertex> out;
  for (int k = 0; k < 3; ++k) {
    const ClipVertex& a = v[k];
    const ClipVertex& b = v[(k + 1) % 3];
    const double da = a.clip.z + a.clip.w, db = b.clip.z + b.clip.w;
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(lerp(a, b, da / (da - db)));
  }
  return out;
}

// dP/du and dP/dv of a triangle from its positions and texture coordinates; zero if its
// texture coordinates are degenerate.
std::pair<glm::dvec3, glm::dvec3> tangents(const std::array<ClipVertex, 3>& v) {
  const glm::dvec3 e1 = v[1].world - v[0].world, e2 = v[2].world - v[0].world;
  const glm::dvec2 t1 = v[1].uv - v[0].uv, t2 = v[2].uv - v[0].uv;
  const double det = t1.x * t2.y - t2.x * t1.y;
  if (det == 0.0) return {glm::dvec3(0.0), glm::dvec3(0.0)};
  return {(e1 * t2.y - e2 * t1.y) / det, (e2 * t1.x - e1 * t2.x) / det};
}

class Raster {
 public:
  Raster(const ClipCamera& camera, const RasterOptions& options)
      : camera_(camera), options_(options), image_(camera.width, camera.height),
        depth_(static_cast<std::size_t>(camera.width) * camera.height,
               std::numeric_limits<double>::infinity()) {
    if (options.shading.light_dir) light_ = glm::normalize(*options.shading.light_dir);
  }

  void triangle(std::array<ClipVertex, 3> v) {
    if (options_.bump_map && options_.bump_map->wrap_u) {
      // Texture coordinates of one triangle take the short way round the seam.
      for (int k = 1; k < 3; ++k) v[k].uv.x = unwrapped_u(v[0].uv.x, v[k].uv.x);
    }
    tangents_ = options_.bump_map ? tangents(v) : std::pair{glm::dvec3(0.0), glm::dvec3(0.0)};
    const std::vector<ClipVertex> polygon = clip_near(v);
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      fill({polygon[0], polygon[k], polygon[k + 1]});
  }

  Image take() { return std::move(image_); }

 private:
  void fill(const std::array<ClipVertex, 3>& v) {
    std::array<glm::dvec2, 3> s;
    std::array<double, 3> z, inv_w;
    for (int k = 0; k < 3; ++k) {
      inv_w[k] = 1.0 / v[k].clip.w;
      s[k] = camera_.screen(v[k].clip);
      z[k] = v[k].clip.z * inv_w[k];
    }
    const auto edge = [](const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p) {
      return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    };
    const double area = edge(s[0], s[1], s[2]);
    if (area == 0.0 || !std::isfinite(area)) return;
    const auto bound = [](double lo, double hi, int n) {
      return std::pair{static_cast<int>(std::clamp(std::floor(lo - 0.5) + 1.0, 0.0, 1.0 * n)),
                       static_cast<int>(std::clamp(std::floor(hi - 0.5), -1.0, n - 1.0))};
    };
    const auto [x0, x1] = bound(std::min({s[0].x, s[1].x, s[2].x}),
                                std::max({s[0].x, s[1].x, s[2].x}), camera_.width);
    const auto [y0, y1] = bound(std::min({s[0].y, s[1].y, s[2].y}),
                                std::max({s[0].y, s[1].y, s[2].y}), camera_.height);
    for (int py = y0; py <= y1; ++py)
      for (int px = x0; px <= x1; ++px) {
        const glm::dvec2 p{px + 0.5, py + 0.5};
        const std::array<double, 3> b{edge(s[1], s[2], p) / area, edge(s[2], s[0], p) / area,
                                      edge(s[0], s[1], p) / area};
        if (b[0] < 0.0 || b[1] < 0.0 || b[2] < 0.0) continue;
        const double depth = b[0] * z[0] + b[1] * z[1] + b[2] * z[2];
        double& stored = depth_[static_cast<std::size_t>(py) * camera_.width + px];
        if (!(depth < stored) || depth > 1.0) continue;
        stored = depth;
        const double sum = b[0] * inv_w[0] + b[1] * inv_w[1] + b[2] * inv_w[2];
        glm::dvec3 world(0.0), normal(0.0);
        glm::dvec2 uv(0.0);
        for (int k = 0; k < 3; ++k) {
          const double w = b[k] * inv_w[k] / sum;
          world += w * v[k].world;
          normal += w * v[k].normal;
          uv += w * v[k].uv;
        }
        shade(image_.pixel(px, py), world, normal, uv);
      }
  }

  glm::dvec3 bumped(const glm::dvec3& n, const glm::dvec2& uv) const {
    const auto& [pu, pv] = tangents_;
    const glm::dvec3 cross = glm::cross(pu, pv);
    const double length = glm::length(cross);
    if (length == 0.0) return n;
    const glm::dvec2 g = options_.bump_scale * options_.bump_map->gradient(uv.x, uv.y);
    // (Pu + Fu n) x (Pv + Fv n), with Pu x Pv replaced by the smooth normal's direction.
    const double side = glm::dot(cross, n) < 0.0 ? -1.0 : 1.0;
    return side * (side * length * n + g.x * glm::cross(n, pv) + g.y * glm::cross(pu, n));
  }

  void shade(std::uint8_t* rgb, const glm::dvec3& world, glm::dvec3 normal,
             const glm::dvec2& uv) const {
    glm::dvec3 c = options_.colour;
    if (options_.shading.enabled && glm::length(normal) > 0.0) {
      normal = glm::normalize(normal);
      if (options_.bump_map) normal = glm::normalize(bumped(normal, uv));
      const glm::dvec3 view = options_.perspective ? glm::normalize(options_.eye - world)
                                                   : -options_.forward;
      if (glm::dot(normal, view) < 0.0) normal = -normal;
      const glm::dvec3 light = options_.shading.light_dir ? light_ : view;
      const ShadingSpec& sh = options_.shading;
      const double diffuse = std::max(0.0, glm::dot(normal, light));
      const glm::dvec3 half = glm::normalize(light + view);
      const double specular = std::pow(std::max(0.0, glm::dot(normal, half)), sh.shininess);
      c = options_.colour * (sh.ambient + sh.diffuse * diffuse) +
          glm::dvec3(sh.specular * specular);
    }
    for (int k = 0; k < 3; ++k)
      rgb[k] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(c[k], 0.0, 1.0)));
  }

  const ClipCamera& camera_;
  const RasterOptions& options_;
  Image image_;
  std::vector<double> depth_;
  glm::dvec3 light_{0.0};
  std::pair<glm::dvec3, glm::dvec3> tangents_;
};

}  // namespace

Image rasterise(const TriangleMesh& mesh, const ClipCamera& camera,
                const RasterOptions& options) {
  Raster raster(camera, options);
  const bool has_uv = mesh.uv.size() == mesh.positions.size();
  for (const auto& t : mesh.triangles) {
    std::array<ClipVertex, 3> v;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3& p = mesh.positions[t[k]];
      v[k] = {camera.clip_from_world * glm::dvec4(p, 1.0), p, mesh.normals[t[k]],
              has_uv ? mesh.uv[t[k]] : glm::dvec2(0.0)};
    }
    raster.triangle(v);
  }
  return raster.take();
}

std::vector<glm::dvec3> vertex_normals(const std::vector<glm::dvec3>& positions,
                                       const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  std::vector<glm::dvec3> normals(positions.size(), glm::dvec3(0.0));
  for (const auto& t : triangles) {
    // The cross product's length is twice the area: the weights come for free.
    const glm::dvec3 n = glm::cross(positions[t[1]] - positions[t[0]],
                                    positions[t[2]] - positions[t[0]]);
    if (!std::isfinite(n.x + n.y + n.z)) continue;
    for (const std::uint32_t i : t) normals[i] += n;
  }
  for (glm::dvec3& n : normals)
    if (glm::length(n) > 0.0) n = glm::normalize(n);
  return normals;
}

}  // namespace dmvr
