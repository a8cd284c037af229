// The scan displacement unit's geometry stage (transformation and clipping, in double for both
// models), the float datapath (vertex set-up, the edge walker: a point per pixel row or column
// an edge crosses, the span interpolator: a point per pixel centre between a row's two edge
// points, the displacement sampler and the displacer) under the control of scan_control.h, and
// the quantisation of the geometry stage's vertices for the fixed datapath.
#include "dmvr/scan_displace.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <tuple>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "dmvr/fixed/scan_displace.h"

namespace dmvr {
namespace {

struct WorldVertex {
  glm::dvec3 p, n;
  glm::dvec2 uv;
};

// What the geometry stage hands the unit per vertex: the clip coordinates of the base point P
// and of the maximal point Q = P + scale·N, and the texture coordinates.
struct ScreenVertex {
  glm::dvec4 base, maximal;
  glm::dvec2 uv;
};

// Transformation and clipping: against the near plane, and against a guard band of
// GUARD_PIXELS around the screen, which bounds every screen position the unit sees (a base
// point near the eye's plane projects arbitrarily far). Each plane cuts the polygon left by
// the previous ones; a new vertex depends on its edge alone (endpoints in canonical order), so
// neighbouring triangles cut their common edge alike.
class GeometryStage {
 public:
  GeometryStage(const ClipCamera& camera, double scale, bool wrap_u, ScanStats& stats)
      : camera_(camera), scale_(scale), wrap_u_(wrap_u), stats_(stats) {
    // Inside where dot(normal, clip) >= offset: w >= near_w, then sx in [-G, width + G] and sy
    // in [-G, height + G].
    const double g = kDisplaceFormats.guard_pixels;
    const double kx = 1.0 + 2.0 * g / camera.width, ky = 1.0 + 2.0 * g / camera.height;
    planes_ = {{{{0, 0, 0, 1}, camera.near_w},
                {{1, 0, 0, kx}, 0.0},
                {{-1, 0, 0, kx}, 0.0},
                {{0, 1, 0, ky}, 0.0},
                {{0, -1, 0, ky}, 0.0}}};
  }

  template <class Scan>
  void triangle(const std::array<WorldVertex, 3>& v, Scan&& scan) {
    ++stats_.base_triangles;
    bool inside = true;
    for (const WorldVertex& x : v) {
      const glm::dvec4 clip = camera_.clip_from_world * glm::dvec4(x.p, 1.0);
      for (const Plane& plane : planes_) inside = inside && distance(plane, clip) >= 0.0;
    }
    if (inside) return scan({screen(v[0]), screen(v[1]), screen(v[2])});
    std::vector<WorldVertex> polygon(v.begin(), v.end());
    for (const Plane& plane : planes_) {
      std::vector<double> d;
      for (const WorldVertex& x : polygon) d.push_back(distance(plane, x));
      const auto in = [&](std::size_t k) { return d[k] >= 0.0; };
      const auto count = std::count_if(d.begin(), d.end(), [](double x) { return x >= 0.0; });
      if (count == static_cast<long>(polygon.size())) continue;
      if (count == 0) {
        ++stats_.culled_triangles;
        return;
      }
      std::vector<WorldVertex> cut;
      for (std::size_t k = 0; k < polygon.size(); ++k) {
        const std::size_t n = (k + 1) % polygon.size();
        if (in(k)) cut.push_back(polygon[k]);
        if (in(k) != in(n)) cut.push_back(crossing(plane, polygon[k], polygon[n]));
      }
      polygon = std::move(cut);
    }
    ++stats_.clipped_triangles;
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      scan({screen(polygon[0]), screen(polygon[k]), screen(polygon[k + 1])});
  }

 private:
  struct Plane {
    glm::dvec4 normal;
    double offset;
  };

  static double distance(const Plane& plane, const glm::dvec4& clip) {
    return glm::dot(plane.normal, clip) - plane.offset;
  }
  double distance(const Plane& plane, const WorldVertex& v) const {
    return distance(plane, camera_.clip_from_world * glm::dvec4(v.p, 1.0));
  }

  WorldVertex crossing(const Plane& plane, WorldVertex a, WorldVertex b) const {
    const auto key = [](const WorldVertex& x) {
      return std::tie(x.p.x, x.p.y, x.p.z, x.n.x, x.n.y, x.n.z, x.uv.x, x.uv.y);
    };
    if (key(b) < key(a)) std::swap(a, b);
    const double da = distance(plane, a), db = distance(plane, b);
    const double t = da / (da - db);
    if (wrap_u_) b.uv.x = unwrapped_u(a.uv.x, b.uv.x);
    WorldVertex r{a.p + t * (b.p - a.p), a.n + t * (b.n - a.n), a.uv + t * (b.uv - a.uv)};
    r.uv.x -= std::floor(r.uv.x);
    return r;
  }

  ScreenVertex screen(const WorldVertex& v) const {
    return {camera_.clip_from_world * glm::dvec4(v.p, 1.0),
            camera_.clip_from_world * glm::dvec4(v.p + scale_ * v.n, 1.0), v.uv};
  }

  const ClipCamera& camera_;
  double scale_;
  bool wrap_u_;
  ScanStats& stats_;
  std::array<Plane, 5> planes_;
};

template <class Scan>
void for_each_screen_triangle(const TriangleMesh& base, const DisplacementMap& map, double scale,
                              const ClipCamera& camera, ScanStats& stats, Scan&& scan) {
  GeometryStage geometry(camera, scale, map.wrap_u, stats);
  for (const auto& t : base.triangles) {
    std::array<WorldVertex, 3> v;
    for (int k = 0; k < 3; ++k) v[k] = {base.positions[t[k]], base.normals[t[k]], base.uv[t[k]]};
    geometry.triangle(v, scan);
  }
}

// A point of the float scan: its screen position and the attributes that are linear in screen
// space.
struct FloatSample {
  double sx, sy;
  double z;       // the base point's depth, z/w
  double q;       // 1/w of the base point
  double uq, vq;  // texture coordinates over w (interpolated on the screen: themselves)
  glm::dvec4 maximal;  // the maximal point's homogeneous screen coordinates over the base's w
  double u, v;    // the texture coordinates, for the sampler and for unwrapping

  auto key() const {
    return std::tie(sy, sx, z, q, uq, vq, maximal.x, maximal.y, maximal.z, maximal.w);
  }
};

class FloatDatapath {
 public:
  using Sample = FloatSample;
  using Point = glm::dvec4;

  FloatDatapath(const DisplacementMap& map, const ClipCamera& camera,
                TextureInterpolation texture_interpolation)
      : map_(map), camera_(camera),
        perspective_(texture_interpolation == TextureInterpolation::perspective) {}

  Sample setup(const ScreenVertex& v) const {
    Sample s;
    s.q = 1.0 / v.base.w;
    const glm::dvec2 screen = camera_.screen(v.base);
    s.sx = screen.x;
    s.sy = screen.y;
    s.z = v.base.z * s.q;
    s.u = v.uv.x;
    s.v = v.uv.y;
    s.uq = perspective_ ? s.u * s.q : s.u;
    s.vq = perspective_ ? s.v * s.q : s.v;
    s.maximal = camera_.homogeneous_screen(v.maximal) * s.q;
    return s;
  }

  // The crossings with pixel rows (row set) and pixel columns (row -1; those on the screen's
  // height only and not on a row), in the order of the edge, so that an edge sloping flatter
  // than a pixel per row is still sampled once per pixel.
  std::vector<ScanEdgePoint<Sample>> edge_points(Sample a, Sample b) const {
    if (b.key() < a.key()) std::swap(a, b);
    struct Crossing {
      ScanEdgePoint<Sample> point;
      double t;
    };
    std::vector<Crossing> crossings;
    if (a.sy != b.sy) {
      const double first = std::max(std::floor(a.sy - 0.5) + 1.0, 0.0);
      const double last = std::min(std::ceil(b.sy - 0.5) - 1.0, camera_.height - 1.0);
      for (double j = first; j <= last; j += 1.0) {
        const double t = (j + 0.5 - a.sy) / (b.sy - a.sy);
        crossings.push_back({{lerp(a, b, t), static_cast<int>(j), -1}, t});
        crossings.back().point.s.sy = j + 0.5;
      }
    }
    if (a.sx != b.sx) {
      const double lo = std::min(a.sx, b.sx), hi = std::max(a.sx, b.sx);
      const double first = std::max(std::floor(lo - 0.5) + 1.0, 0.0);
      const double last = std::min(std::ceil(hi - 0.5) - 1.0, camera_.width - 1.0);
      for (double i = first; i <= last; i += 1.0) {
        const double t = (i + 0.5 - a.sx) / (b.sx - a.sx);
        Sample p = lerp(a, b, t);
        p.sx = i + 0.5;
        if (p.sy < 0.0 || p.sy > camera_.height || std::floor(p.sy) + 0.5 == p.sy) continue;
        crossings.push_back({{p, -1, static_cast<int>(i)}, t});
      }
    }
    std::stable_sort(crossings.begin(), crossings.end(),
                     [](const Crossing& x, const Crossing& y) { return x.t < y.t; });
    std::vector<ScanEdgePoint<Sample>> points;
    for (const Crossing& c : crossings) points.push_back(c.point);
    return points;
  }

  int vertex_row(const Sample& m, const Sample& t, const Sample& b) const {
    const bool on_row = t.sy < m.sy && m.sy < b.sy && m.sy > 0.0 && m.sy < camera_.height &&
                        std::floor(m.sy) + 0.5 == m.sy;
    return on_row ? static_cast<int>(std::floor(m.sy)) : -1;
  }

  void span(const Sample& left, const Sample& right, double y, std::vector<Sample>& out) const {
    const double first = std::clamp(std::floor(left.sx - 0.5) + 1.0, 0.0, 1.0 * camera_.width);
    const double last = std::clamp(std::ceil(right.sx - 0.5) - 1.0, -1.0, camera_.width - 1.0);
    for (double i = first; i <= last; i += 1.0) {
      const double x = i + 0.5;
      Sample s = lerp(left, right, (x - left.sx) / (right.sx - left.sx));
      s.sx = x;
      s.sy = y;
      out.push_back(s);
    }
  }

  Point displace(const Sample& s) const {
    const glm::dvec4 base{s.sx, s.sy, s.z, 1.0};
    return base + map_.sample(s.u, s.v) * (s.maximal - base);
  }

  static std::array<std::uint64_t, 4> bits(const Point& p) {
    return {std::bit_cast<std::uint64_t>(p.x), std::bit_cast<std::uint64_t>(p.y),
            std::bit_cast<std::uint64_t>(p.z), std::bit_cast<std::uint64_t>(p.w)};
  }

 private:
  // `perspective_`: u = uq / q, else u = uq.
  Sample lerp(const Sample& a, Sample b, double t) const {
    if (map_.wrap_u) {
      const double u = b.u;
      b.u = unwrapped_u(a.u, b.u);
      b.uq += (b.u - u) * (perspective_ ? b.q : 1.0);
    }
    Sample r;
    r.sx = a.sx + t * (b.sx - a.sx);
    r.sy = a.sy + t * (b.sy - a.sy);
    r.z = a.z + t * (b.z - a.z);
    r.q = a.q + t * (b.q - a.q);
    r.uq = a.uq + t * (b.uq - a.uq);
    r.vq = a.vq + t * (b.vq - a.vq);
    r.maximal = a.maximal + t * (b.maximal - a.maximal);
    r.u = perspective_ ? r.uq / r.q : r.uq;
    r.v = perspective_ ? r.vq / r.q : r.vq;
    return r;
  }

  const DisplacementMap& map_;
  const ClipCamera& camera_;
  bool perspective_;
};

// A value in units of 2^-frac, rounded to nearest and clamped to `bits` signed, counting
// clamps.
int64_t quantise(double x, int frac, int bits, ScanStats& stats) {
  const double limit = std::ldexp(1.0, bits - 1);
  const double scaled = std::round(std::ldexp(x, frac));
  if (scaled >= -limit && scaled < limit) return static_cast<int64_t>(scaled);
  ++stats.saturated_values;
  return scaled < 0.0 ? static_cast<int64_t>(-limit) : static_cast<int64_t>(limit) - 1;
}

// The geometry stage's vertex in the fixed unit's formats; q = w_near / w is at least a unit.
FixedScanVertex quantise(const ScreenVertex& v, const ClipCamera& camera, ScanStats& stats) {
  const DisplaceFormats& f = kDisplaceFormats;
  const glm::dvec2 screen = camera.screen(v.base);
  const glm::dvec4 maximal = camera.homogeneous_screen(v.maximal) / v.base.w;
  const double w_near = camera.near_w > 0.0 ? camera.near_w : 1.0;
  FixedScanVertex x;
  x.sx = quantise(screen.x, f.screen_frac, f.screen_bits, stats);
  x.sy = quantise(screen.y, f.screen_frac, f.screen_bits, stats);
  x.z = quantise(v.base.z / v.base.w, f.unit_frac, f.unit_bits, stats);
  x.q = std::clamp<int64_t>(quantise(w_near / v.base.w, f.unit_frac, f.unit_bits, stats), 1,
                            int64_t{1} << f.unit_frac);
  x.u = quantise(v.uv.x, f.unit_frac, f.unit_bits, stats);
  x.v = quantise(v.uv.y, f.unit_frac, f.unit_bits, stats);
  for (int c = 0; c < 4; ++c)
    x.maximal[c] = quantise(maximal[c], c < 2 ? f.homog_xy_frac : f.unit_frac, f.homog_bits,
                            stats);
  return x;
}

}  // namespace

DisplacedMesh scan_displace(const TriangleMesh& base, const DisplacementMap& map, double scale,
                            const ClipCamera& camera, ScanStats* stats,
                            TextureInterpolation texture_interpolation) {
  ScanStream<glm::dvec4> stream;
  ScanStats local;
  ScanStats& counts = stats ? *stats : local;
  const FloatDatapath datapath(map, camera, texture_interpolation);
  ScanControl<FloatDatapath> control(datapath, stream, counts);
  for_each_screen_triangle(base, map, scale, camera, counts,
                           [&](const std::array<ScreenVertex, 3>& v) {
                             control.scan({datapath.setup(v[0]), datapath.setup(v[1]),
                                           datapath.setup(v[2])});
                           });
  return join_scan_stream(stream, &FloatDatapath::bits, counts);
}

FixedScanInput fixed_scan_input(const TriangleMesh& base, const DisplacementMap& map,
                                double scale, const ClipCamera& camera, ScanStats* stats,
                                TextureInterpolation texture_interpolation) {
  ScanStats local;
  ScanStats& counts = stats ? *stats : local;
  FixedScanInput in;
  for_each_screen_triangle(base, map, scale, camera, counts,
                           [&](const std::array<ScreenVertex, 3>& v) {
                             in.triangles.push_back({quantise(v[0], camera, counts),
                                                     quantise(v[1], camera, counts),
                                                     quantise(v[2], camera, counts)});
                           });
  in.settings.width = camera.width;
  in.settings.height = camera.height;
  in.settings.perspective = texture_interpolation == TextureInterpolation::perspective;
  in.settings.map = {map.texels.data(), map.width, map.height, map.wrap_u};
  return in;
}

FixedDisplacedMesh scan_displace_fixed(const TriangleMesh& base, const DisplacementMap& map,
                                       double scale, const ClipCamera& camera, ScanStats* stats,
                                       TextureInterpolation texture_interpolation,
                                       const FixedScanUnit& unit) {
  ScanStats local;
  ScanStats& counts = stats ? *stats : local;
  const FixedScanInput in =
      fixed_scan_input(base, map, scale, camera, &counts, texture_interpolation);
  FixedScanStream stream;
  if (unit) stream = unit(in, counts);
  else scan_displace_unit(in.triangles, in.settings, stream, counts);
  return join_scan_stream(stream, fixed_point_bits, counts);
}

DisplacedMesh to_double(const FixedDisplacedMesh& mesh) {
  const DisplaceFormats& f = kDisplaceFormats;
  DisplacedMesh out;
  out.triangles = mesh.triangles;
  out.points.reserve(mesh.points.size());
  for (const auto& p : mesh.points)
    out.points.push_back({std::ldexp(static_cast<double>(p[0]), -f.homog_xy_frac),
                          std::ldexp(static_cast<double>(p[1]), -f.homog_xy_frac),
                          std::ldexp(static_cast<double>(p[2]), -f.unit_frac),
                          std::ldexp(static_cast<double>(p[3]), -f.unit_frac)});
  return out;
}

std::vector<glm::dvec3> world_positions(const DisplacedMesh& mesh, const ClipCamera& camera) {
  const glm::dmat4 world_from_clip = glm::inverse(camera.clip_from_world);
  std::vector<glm::dvec3> out;
  out.reserve(mesh.points.size());
  for (const glm::dvec4& p : mesh.points) {
    const glm::dvec4 w = world_from_clip * camera.clip(p);
    out.push_back(glm::dvec3(w) / w.w);
  }
  return out;
}

}  // namespace dmvr
