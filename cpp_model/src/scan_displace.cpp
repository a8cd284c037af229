// The scan displacement unit, stage by stage as the hardware has them: near-plane clipping,
// vertex set-up, the edge walker (a point per pixel row or column an edge crosses), the span
// interpolator (a point per pixel centre between a row's two edge points), the displacement
// sampler and the displacer, and the mesh emitter that triangulates the regions between rows.
#include "dmvr/scan_displace.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace dmvr {
namespace {

struct WorldVertex {
  glm::dvec3 p, n;
  glm::dvec2 uv;
};

// A point of the scan: its screen position and the attributes that are linear in screen space.
struct Sample {
  double sx, sy;
  double z;       // the base point's depth, z/w
  double q;       // 1/w of the base point
  double uq, vq;  // texture coordinates over w (interpolated on the screen: themselves)
  glm::dvec4 qq;  // the maximal point's clip coordinates over the base point's w
  double u, v;    // the texture coordinates, for the sampler and for unwrapping

  auto key() const { return std::tie(sy, sx, z, q, uq, vq, qq.x, qq.y, qq.z, qq.w); }
};

bool canonical_before(const Sample& a, const Sample& b) { return a.key() < b.key(); }

// `perspective`: u = uq / q, else u = uq.
Sample lerp(const Sample& a, Sample b, double t, bool wrap_u, bool perspective) {
  if (wrap_u) {
    const double u = b.u;
    b.u = unwrapped_u(a.u, b.u);
    b.uq += (b.u - u) * (perspective ? b.q : 1.0);
  }
  Sample r;
  r.sx = a.sx + t * (b.sx - a.sx);
  r.sy = a.sy + t * (b.sy - a.sy);
  r.z = a.z + t * (b.z - a.z);
  r.q = a.q + t * (b.q - a.q);
  r.uq = a.uq + t * (b.uq - a.uq);
  r.vq = a.vq + t * (b.vq - a.vq);
  r.qq = a.qq + t * (b.qq - a.qq);
  r.u = perspective ? r.uq / r.q : r.uq;
  r.v = perspective ? r.vq / r.q : r.vq;
  return r;
}

class Scanner {
 public:
  Scanner(const DisplacementMap& map, double scale, const ClipCamera& camera,
          TextureInterpolation texture_interpolation, DisplacedMesh& out, ScanStats& stats)
      : map_(map), scale_(scale), camera_(camera),
        perspective_(texture_interpolation == TextureInterpolation::perspective), out_(out),
        stats_(stats) {}

  // Near-plane clipping: new vertices on an edge come from the edge alone.
  void triangle(const std::array<WorldVertex, 3>& v) {
    ++stats_.base_triangles;
    std::array<double, 3> w;
    int inside = 0;
    for (int k = 0; k < 3; ++k) {
      w[k] = (camera_.clip_from_world * glm::dvec4(v[k].p, 1.0)).w;
      inside += w[k] >= camera_.near_w;
    }
    if (inside == 3) return scan({setup(v[0]), setup(v[1]), setup(v[2])});
    if (inside == 0) {
      ++stats_.culled_triangles;
      return;
    }
    ++stats_.clipped_triangles;
    std::vector<WorldVertex> polygon;
    for (int k = 0; k < 3; ++k) {
      const int n = (k + 1) % 3;
      if (w[k] >= camera_.near_w) polygon.push_back(v[k]);
      if ((w[k] >= camera_.near_w) != (w[n] >= camera_.near_w))
        polygon.push_back(near_crossing(v[k], w[k], v[n], w[n]));
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      scan({setup(polygon[0]), setup(polygon[k]), setup(polygon[k + 1])});
  }

 private:
  WorldVertex near_crossing(WorldVertex a, double wa, WorldVertex b, double wb) const {
    const auto key = [](const WorldVertex& x) {
      return std::tie(x.p.x, x.p.y, x.p.z, x.n.x, x.n.y, x.n.z, x.uv.x, x.uv.y);
    };
    if (key(b) < key(a)) {
      std::swap(a, b);
      std::swap(wa, wb);
    }
    const double t = (wa - camera_.near_w) / (wa - wb);
    if (map_.wrap_u) b.uv.x = unwrapped_u(a.uv.x, b.uv.x);
    WorldVertex r{a.p + t * (b.p - a.p), a.n + t * (b.n - a.n), a.uv + t * (b.uv - a.uv)};
    r.uv.x -= std::floor(r.uv.x);
    return r;
  }

  Sample setup(const WorldVertex& v) const {
    const glm::dvec4 pc = camera_.clip_from_world * glm::dvec4(v.p, 1.0);
    const glm::dvec4 qc = camera_.clip_from_world * glm::dvec4(v.p + scale_ * v.n, 1.0);
    Sample s;
    s.q = 1.0 / pc.w;
    const glm::dvec2 screen = camera_.screen(pc);
    s.sx = screen.x;
    s.sy = screen.y;
    s.z = pc.z * s.q;
    s.u = v.uv.x;
    s.v = v.uv.y;
    s.uq = perspective_ ? s.u * s.q : s.u;
    s.vq = perspective_ ? s.v * s.q : s.v;
    s.qq = qc * s.q;
    return s;
  }

  // The edge walker: the points of edge (a, b) between its ends, from the edge's canonical
  // order alone, in that order: where it crosses a pixel row (row set) or a pixel column (row
  // -1; those on the screen only and not on a row), so that an edge sloping flatter than a pixel
  // per row is still sampled once per pixel.
  struct EdgePoint {
    Sample s;
    int row;
    double t;
  };
  std::vector<EdgePoint> edge_points(Sample a, Sample b) const {
    if (canonical_before(b, a)) std::swap(a, b);
    std::vector<EdgePoint> points;
    const auto at = [&](double t) { return lerp(a, b, t, map_.wrap_u, perspective_); };
    if (a.sy != b.sy) {
      const double first = std::max(std::floor(a.sy - 0.5) + 1.0, 0.0);
      const double last = std::min(std::ceil(b.sy - 0.5) - 1.0, camera_.height - 1.0);
      for (double j = first; j <= last; j += 1.0) {
        const double t = (j + 0.5 - a.sy) / (b.sy - a.sy);
        points.push_back({at(t), static_cast<int>(j), t});
        points.back().s.sy = j + 0.5;
      }
    }
    if (a.sx != b.sx) {
      const double lo = std::min(a.sx, b.sx), hi = std::max(a.sx, b.sx);
      const double first = std::max(std::floor(lo - 0.5) + 1.0, 0.0);
      const double last = std::min(std::ceil(hi - 0.5) - 1.0, camera_.width - 1.0);
      for (double i = first; i <= last; i += 1.0) {
        const double t = (i + 0.5 - a.sx) / (b.sx - a.sx);
        Sample p = at(t);
        p.sx = i + 0.5;
        if (p.sy < 0.0 || p.sy > camera_.height || std::floor(p.sy) + 0.5 == p.sy) continue;
        points.push_back({p, -1, t});
      }
    }
    std::stable_sort(points.begin(), points.end(),
                     [](const EdgePoint& x, const EdgePoint& y) { return x.t < y.t; });
    return points;
  }

  // The sampler and the displacer, then the emitter's point index. Vertices and edge points
  // are shared with the neighbouring triangles and joined when bit-identical; a span point
  // lies strictly inside its triangle and is its own.
  std::uint32_t emit(const Sample& s, bool shared = true) {
    const glm::dvec4 base{2.0 * s.sx / camera_.width - 1.0, 1.0 - 2.0 * s.sy / camera_.height,
                          s.z, 1.0};
    const glm::dvec4 d = base + map_.sample(s.u, s.v) * (s.qq - base);
    if (!shared) {
      out_.points.push_back(d);
      return static_cast<std::uint32_t>(out_.points.size() - 1);
    }
    const std::array<std::uint64_t, 4> bits{std::bit_cast<std::uint64_t>(d.x),
                                            std::bit_cast<std::uint64_t>(d.y),
                                            std::bit_cast<std::uint64_t>(d.z),
                                            std::bit_cast<std::uint64_t>(d.w)};
    auto [it, added] = index_.emplace(bits, static_cast<std::uint32_t>(out_.points.size()));
    if (added) out_.points.push_back(d);
    return it->second;
  }

  void emit_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    // A triangle with a repeated point adds an edge and its reverse: leaving it out keeps the
    // mesh closed.
    if (a == b || b == c || c == a) return;
    out_.triangles.push_back(flip_ ? std::array{a, c, b} : std::array{a, b, c});
    ++stats_.emitted_triangles;
  }

  struct Point {
    std::uint32_t index;
    double x;
  };
  using Points = std::vector<Point>;

  // One row: its left edge point, the pixel centres strictly between, its right edge point.
  Points row(const Sample& left, const Sample& right, double y) {
    Points points{{emit(left), left.sx}};
    const double first = std::clamp(std::floor(left.sx - 0.5) + 1.0, 0.0, 1.0 * camera_.width);
    const double last = std::clamp(std::ceil(right.sx - 0.5) - 1.0, -1.0, camera_.width - 1.0);
    for (double i = first; i <= last; i += 1.0) {
      const double x = i + 0.5;
      Sample s =
          lerp(left, right, (x - left.sx) / (right.sx - left.sx), map_.wrap_u, perspective_);
      s.sx = x;
      s.sy = y;
      points.push_back({emit(s, false), x});
    }
    points.push_back({emit(right), right.sx});
    return points;
  }

  // A convex region given clockwise on the screen: split at its leftmost and rightmost points
  // into an upper and a lower chain, joined left to right (two triangles per pixel step
  // between rows). Triangles out of a repeated point are dropped by emit_triangle.
  void triangulate(const Points& polygon) {
    const std::size_t n = polygon.size();
    std::size_t lo = 0, hi = 0;
    for (std::size_t k = 1; k < n; ++k) {
      if (polygon[k].x < polygon[lo].x) lo = k;
      if (polygon[k].x > polygon[hi].x) hi = k;
    }
    if (lo == hi) hi = (lo + n / 2) % n;  // all on one vertical line
    Points upper, lower;
    for (std::size_t k = lo;; k = (k + 1) % n) {
      upper.push_back(polygon[k]);
      if (k == hi) break;
    }
    for (std::size_t k = lo;; k = (k + n - 1) % n) {
      lower.push_back(polygon[k]);
      if (k == hi) break;
    }
    std::size_t i = 0, k = 0;
    while (i + 1 < upper.size() || k + 1 < lower.size()) {
      if (k + 1 == lower.size() || (i + 1 < upper.size() && upper[i + 1].x <= lower[k + 1].x)) {
        emit_triangle(upper[i].index, upper[i + 1].index, lower[k].index);
        ++i;
      } else {
        emit_triangle(upper[i].index, lower[k + 1].index, lower[k].index);
        ++k;
      }
    }
  }

  // Every triangle goes out clockwise on the screen (y down: T, then the right side, then B);
  // `flip_` turns them back to the base's orientation. The rows cut the triangle into convex
  // regions: a cap above the first row, strips between rows, a cap below the last.
  void scan(std::array<Sample, 3> v) {
    ++stats_.scanned_triangles;
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::tie(v[a].sy, v[a].sx, a) < std::tie(v[b].sy, v[b].sx, b);
    });
    const Sample& t = v[order[0]];
    const Sample& m = v[order[1]];
    const Sample& b = v[order[2]];
    const double cross = (b.sx - t.sx) * (m.sy - t.sy) - (b.sy - t.sy) * (m.sx - t.sx);
    const bool m_right = cross <= 0.0;  // collinear: either will do, the right by choice
    const bool even = order == std::array{0, 1, 2} || order == std::array{1, 2, 0} ||
                      order == std::array{2, 0, 1};
    flip_ = even != m_right;

    // Both sides from T down to B, ends excluded; each has one point on every row crossed.
    std::vector<EdgePoint> long_side = edge_points(t, b), short_side = edge_points(t, m);
    const bool m_on_row = t.sy < m.sy && m.sy < b.sy && m.sy > 0.0 && m.sy < camera_.height &&
                          std::floor(m.sy) + 0.5 == m.sy;
    short_side.push_back({m, m_on_row ? static_cast<int>(std::floor(m.sy)) : -1, 0.0});
    for (const EdgePoint& p : edge_points(m, b)) short_side.push_back(p);
    const std::vector<EdgePoint>& right = m_right ? short_side : long_side;
    const std::vector<EdgePoint>& left = m_right ? long_side : short_side;

    Points upper{{emit(t), t.sx}};
    std::size_t r = 0, l = 0;  // the next point of each side
    while (true) {
      // The region below `upper`: the right side down to its next row point, the row (or B)
      // from right to left, the left side up.
      Points polygon = upper;
      for (; r < right.size() && right[r].row < 0; ++r)
        polygon.push_back({emit(right[r].s), right[r].s.sx});
      std::size_t left_end = l;
      while (left_end < left.size() && left[left_end].row < 0) ++left_end;
      if ((r < right.size()) != (left_end < left.size()))
        throw std::logic_error("scan_displace: the sides of a triangle cross different rows");
      Points lower;
      if (r < right.size()) {
        ++stats_.rows;
        lower = row(left[left_end].s, right[r].s, right[r].s.sy);
      } else {
        lower = {{emit(b), b.sx}};
      }
      polygon.insert(polygon.end(), lower.rbegin(), lower.rend());
      for (std::size_t k = left_end; k-- > l;) polygon.push_back({emit(left[k].s), left[k].s.sx});
      triangulate(polygon);
      if (r == right.size()) break;
      upper = std::move(lower);
      ++r;
      l = left_end + 1;
    }
  }

  struct BitsHash {
    std::size_t operator()(const std::array<std::uint64_t, 4>& b) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const std::uint64_t x : b) h = (h ^ x) * 0x100000001b3ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };

  const DisplacementMap& map_;
  double scale_;
  const ClipCamera& camera_;
  bool perspective_;  // texture coordinates over w, else linear on the screen
  DisplacedMesh& out_;
  ScanStats& stats_;
  bool flip_ = false;
  std::unordered_map<std::array<std::uint64_t, 4>, std::uint32_t, BitsHash> index_;
};

}  // namespace

DisplacedMesh scan_displace(const TriangleMesh& base, const DisplacementMap& map, double scale,
                            const ClipCamera& camera, ScanStats* stats,
                            TextureInterpolation texture_interpolation) {
  DisplacedMesh out;
  ScanStats local;
  Scanner scanner(map, scale, camera, texture_interpolation, out, stats ? *stats : local);
  for (const auto& t : base.triangles) {
    std::array<WorldVertex, 3> v;
    for (int k = 0; k < 3; ++k) v[k] = {base.positions[t[k]], base.normals[t[k]], base.uv[t[k]]};
    scanner.triangle(v);
  }
  return out;
}

std::vector<glm::dvec3> world_positions(const DisplacedMesh& mesh, const ClipCamera& camera) {
  const glm::dmat4 world_from_clip = glm::inverse(camera.clip_from_world);
  std::vector<glm::dvec3> out;
  out.reserve(mesh.points.size());
  for (const glm::dvec4& p : mesh.points) {
    const glm::dvec4 w = world_from_clip * p;
    out.push_back(glm::dvec3(w) / w.w);
  }
  return out;
}

}  // namespace dmvr
