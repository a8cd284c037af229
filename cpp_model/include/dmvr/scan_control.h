// The control of the scan displacement unit (DESIGN §5, docs/interfaces.md §12.3), one template
// over the float and fixed datapaths, as the hardware has one control whatever its arithmetic:
// which points a screen triangle makes, in which order, and the displaced mesh they form. The
// rows cut the triangle into convex regions (a cap above the first row, strips between rows, a
// cap below the last), each triangulated by joining its upper and lower chains, two triangles
// per pixel step. Integers only apart from the datapath's own types: the fixed model includes
// it under -mgeneral-regs-only.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace dmvr {

struct ScanStats {
  std::uint64_t base_triangles = 0;        // triangles given
  std::uint64_t clipped_triangles = 0;     // of which a clipping plane cut off a part
  std::uint64_t culled_triangles = 0;      // of which all lies outside a clipping plane
  std::uint64_t scanned_triangles = 0;     // triangles scanned (clipping makes one or more)
  std::uint64_t degenerate_triangles = 0;  // of which two vertices are the same sample
  std::uint64_t rows = 0;                  // pixel rows crossed, summed over scanned triangles
  std::uint64_t emitted_triangles = 0;     // in the displaced mesh
  std::uint64_t saturated_values = 0;      // fixed model: vertex values clamped to their format
  std::uint64_t unit_points = 0;           // rtl: points the unit sent, before joining
  std::uint64_t cycles = 0;                // rtl: the unit's clock cycles for the frame
  // rtl with a second pass (docs/interfaces.md §12.7): the first pass's cycles (dual: until
  // its unit was done), of the second pass's input the triangles left out (a point at w <= 0)
  // and the values saturated, and its fragments.
  std::uint64_t first_pass_cycles = 0;
  std::uint64_t second_pass_dropped = 0;
  std::uint64_t second_pass_saturated = 0;
  std::uint64_t fragments = 0;
};

// Points are the datapath's, shared points are shared indices: the host joins bit-identical
// points (join_scan_stream). Triangles turn as the base's.
template <class Point>
struct ScanMesh {
  std::vector<Point> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// What the unit sends the host (docs/interfaces.md §12.6): its points, numbered from 0 in the
// order sent, each with what the host joins it by, and triangles of those numbers.
enum class ScanRole : std::uint8_t {
  vertex_t, vertex_m, vertex_b,  // the scanned triangle's vertices, top to bottom, sent first
  edge_tb, edge_tm, edge_mb,     // a crossing of that edge
  span,                          // a pixel centre strictly inside: joined with nothing
};
template <class Point>
struct ScanPoint {
  Point point;
  ScanRole role;
  std::int32_t crossing;  // an edge point's row j (>= 0) or column i (-1 - i); else 0
};
template <class Point>
struct ScanStream {
  std::vector<ScanPoint<Point>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// A point of an edge between its ends: where it crosses pixel row `row` (column -1), or pixel
// column `column` (row -1).
template <class Sample>
struct ScanEdgePoint {
  Sample s;
  int row;
  int column;
};

// The host's half of the emitter: points joined into shared indices, vertices when
// bit-identical, edge points when bit-identical on the same edge (the joined indices of its
// ends) at the same crossing, so a closed base gives a closed mesh; a triangle whose points
// join into fewer than three is dropped. `bits(point)` gives a point's bits.
template <class Point, class Bits>
ScanMesh<Point> join_scan_stream(const ScanStream<Point>& stream, Bits bits, ScanStats& stats) {
  using Key = std::array<std::uint64_t, 6>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const std::uint64_t x : k) h = (h ^ x) * 0x100000001b3ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  constexpr std::uint64_t kVertex = ~std::uint64_t{0};
  ScanMesh<Point> mesh;
  std::unordered_map<Key, std::uint32_t, KeyHash> index;
  std::vector<std::uint32_t> joined(stream.points.size());
  std::array<std::uint32_t, 3> vertex{};  // the current triangle's T, M and B
  for (std::size_t k = 0; k < stream.points.size(); ++k) {
    const ScanPoint<Point>& p = stream.points[k];
    const auto next = static_cast<std::uint32_t>(mesh.points.size());
    std::uint32_t i = next;
    if (p.role == ScanRole::span) {
      mesh.points.push_back(p.point);
    } else {
      const std::array<std::uint64_t, 4> b = bits(p.point);
      std::uint64_t edge = kVertex;
      const auto role = static_cast<unsigned>(p.role);
      if (role >= static_cast<unsigned>(ScanRole::edge_tb)) {
        static constexpr std::array<std::array<int, 2>, 3> kEnds{{{0, 2}, {0, 1}, {1, 2}}};
        const auto& ends = kEnds[role - static_cast<unsigned>(ScanRole::edge_tb)];
        const std::uint32_t x = vertex[ends[0]], y = vertex[ends[1]];
        edge = std::uint64_t{std::min(x, y)} << 32 | std::max(x, y);
      }
      const Key key{b[0], b[1], b[2], b[3], edge, static_cast<std::uint64_t>(p.crossing)};
      const auto [it, added] = index.emplace(key, next);
      if (added) mesh.points.push_back(p.point);
      i = it->second;
      if (role < 3) vertex[role] = i;
    }
    joined[k] = i;
  }
  for (const auto& t : stream.triangles) {
    const std::uint32_t a = joined.at(t[0]), b = joined.at(t[1]), c = joined.at(t[2]);
    // A triangle with a repeated point adds an edge and its reverse: leaving it out keeps the
    // mesh closed.
    if (a == b || b == c || c == a) continue;
    mesh.triangles.push_back({a, b, c});
    ++stats.emitted_triangles;
  }
  return mesh;
}

// Datapath provides
//   Sample (members sx, sy: the screen position; u, v; key(): the other fields), Point, and
//   std::vector<ScanEdgePoint<Sample>> edge_points(a, b): the edge walker, the points strictly
//     between the ends in the edge's canonical order, from the edge alone;
//   int vertex_row(m, t, b): the row middle vertex m lies on strictly between t and b, or -1;
//   void span(left, right, y, std::vector<Sample>& out): the span interpolator, the pixel
//     centres strictly between two edge points of row y;
//   Point displace(s): the sampler and the displacer;
//   std::array<std::uint64_t, 4> bits(p): a point's bits, for joining.
template <class Datapath>
class ScanControl {
 public:
  using Sample = typename Datapath::Sample;
  using Point = typename Datapath::Point;
  using Coord = decltype(Sample::sx);

  ScanControl(const Datapath& datapath, ScanStream<Point>& out, ScanStats& stats)
      : dp_(datapath), out_(out), stats_(stats) {}

  // Every triangle goes out clockwise on the screen (y down: T, then the right side, then B);
  // `flip_` turns them back to the base's orientation. The points go out in the hardware's
  // order: the vertices, then per region the right side's points between its rows, the left
  // side's, the lower row's left and right ends, and its span from left to right.
  void scan(const std::array<Sample, 3>& v) {
    ++stats_.scanned_triangles;
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::tie(v[a].sy, v[a].sx, a) < std::tie(v[b].sy, v[b].sx, b);
    });
    const Sample& t = v[order[0]];
    const Sample& m = v[order[1]];
    const Sample& b = v[order[2]];
    // Two vertices the same sample: the edges from the third coincide, and the neighbours
    // across them meet without this triangle.
    if (same(t, m) || same(m, b) || same(t, b)) {
      ++stats_.degenerate_triangles;
      return;
    }
    const Coord cross = (b.sx - t.sx) * (m.sy - t.sy) - (b.sy - t.sy) * (m.sx - t.sx);
    const bool m_right = cross <= 0;  // collinear: either will do, the right by choice
    const bool even = order == std::array{0, 1, 2} || order == std::array{1, 2, 0} ||
                      order == std::array{2, 0, 1};
    flip_ = even != m_right;

    std::array<std::array<std::uint64_t, 4>, 3> vertex_bits;
    const std::array<const Sample*, 3> tmb{&t, &m, &b};
    std::array<std::uint32_t, 3> vertex_index;
    for (int k = 0; k < 3; ++k) {
      const Point d = dp_.displace(*tmb[k]);
      vertex_bits[k] = dp_.bits(d);
      vertex_index[k] = send(d, static_cast<ScanRole>(k), 0);
    }
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) joined_[i][k] = vertex_bits[i] == vertex_bits[k];

    // Both sides from T down to B, ends excluded; each has one point on every row crossed. An
    // edge's points come in its canonical order, which begins with (sy, sx): top down.
    std::vector<SidePoint> long_side, short_side;
    for (const EdgePoint& p : dp_.edge_points(t, b))
      long_side.push_back({p, kEdgeTB, ScanRole::edge_tb, -1});
    for (const EdgePoint& p : dp_.edge_points(t, m))
      short_side.push_back({p, kEdgeTM, ScanRole::edge_tm, -1});
    short_side.push_back({{m, dp_.vertex_row(m, t, b), -1}, kEdgeTM | kEdgeMB,
                          ScanRole::vertex_m, 1});
    for (const EdgePoint& p : dp_.edge_points(m, b))
      short_side.push_back({p, kEdgeMB, ScanRole::edge_mb, -1});
    const std::vector<SidePoint>& right = m_right ? short_side : long_side;
    const std::vector<SidePoint>& left = m_right ? long_side : short_side;
    const auto side_point = [&](const SidePoint& p, unsigned lines = 0) {
      const std::int32_t crossing = p.point.row >= 0 ? p.point.row : -1 - p.point.column;
      const std::uint32_t index =
          p.vertex >= 0 ? vertex_index[p.vertex]
                        : send(dp_.displace(p.point.s), p.role, crossing);
      return ChainPoint{index, p.point.s.sx, p.lines | lines, p.vertex};
    };

    Points upper{{vertex_index[0], t.sx, kEdgeTB | kEdgeTM, 0}};
    std::size_t r = 0, l = 0;  // the next point of each side
    while (true) {
      // The region below `upper`: the right side down to its next row point, the row (or B)
      // from right to left, the left side up.
      std::size_t right_end = r, left_end = l;
      while (right_end < right.size() && right[right_end].point.row < 0) ++right_end;
      while (left_end < left.size() && left[left_end].point.row < 0) ++left_end;
      if ((right_end < right.size()) != (left_end < left.size()))
        throw std::logic_error("scan_displace: the sides of a triangle cross different rows");
      Points polygon = upper;
      for (; r < right_end; ++r) polygon.push_back(side_point(right[r]));
      Points left_points;
      for (std::size_t k = l; k < left_end; ++k) left_points.push_back(side_point(left[k]));
      Points lower;
      if (right_end < right.size()) {
        ++stats_.rows;
        // Rows alternate between two line bits: a region's upper and lower rows differ.
        const unsigned row_line = right[r].point.row & 1 ? kOddRow : kEvenRow;
        // The row's ends go out before its span, which the hardware interpolates between
        // their samples.
        const ChainPoint left_end_point = side_point(left[left_end], row_line);
        const ChainPoint right_end_point = side_point(right[r], row_line);
        lower = {left_end_point};
        span_.clear();
        dp_.span(left[left_end].point.s, right[r].point.s, right[r].point.s.sy, span_);
        for (const Sample& s : span_)
          lower.push_back({send(dp_.displace(s), ScanRole::span, 0), s.sx, row_line, -1});
        lower.push_back(right_end_point);
      } else {
        lower = {{vertex_index[2], b.sx, kEdgeTB | kEdgeMB, 2}};
      }
      polygon.insert(polygon.end(), lower.rbegin(), lower.rend());
      polygon.insert(polygon.end(), left_points.rbegin(), left_points.rend());
      triangulate(polygon);
      if (right_end == right.size()) break;
      upper = std::move(lower);
      r = right_end + 1;
      l = left_end + 1;
    }
  }

 private:
  using EdgePoint = ScanEdgePoint<Sample>;
  // The lines a point lies on: the triangle's edges (between T, M and B), the rows.
  static constexpr unsigned kEdgeTB = 1, kEdgeTM = 2, kEdgeMB = 4, kEvenRow = 8, kOddRow = 16;
  // The corners a region can have: where its boundary turns from one of at most six runs on
  // one line (a row, an edge, up to two edges on the short side, the other row) to the next.
  static constexpr std::size_t kMaxCorners = 8;
  struct SidePoint {
    EdgePoint point;
    unsigned lines;
    ScanRole role;
    int vertex;  // 1 for M, else -1
  };
  struct ChainPoint {
    std::uint32_t index;
    Coord x;
    unsigned lines;
    int vertex;  // 0, 1, 2 for T, M, B, else -1
  };
  using Points = std::vector<ChainPoint>;

  static bool same(const Sample& a, const Sample& b) {
    return a.key() == b.key() && a.u == b.u && a.v == b.v;
  }

  std::uint32_t send(const Point& p, ScanRole role, std::int32_t crossing) {
    out_.points.push_back({p, role, crossing});
    return static_cast<std::uint32_t>(out_.points.size() - 1);
  }

  void send_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    out_.triangles.push_back(flip_ ? std::array{a, c, b} : std::array{a, b, c});
  }

  bool joined(const ChainPoint& a, const ChainPoint& b) const {
    return a.vertex >= 0 && b.vertex >= 0 && joined_[a.vertex][b.vertex];
  }

  // A region given clockwise on the screen. Two vertices next to each other that the host
  // joins (bit-identical, with no point between them: as at the teapot's poles) are one point:
  // the later goes, its lines joining the earlier's. Vertices apart and edge points are never
  // joined within a triangle (the crossing is part of an edge point's key).
  void triangulate(const Points& polygon) {
    kept_.clear();
    for (const ChainPoint& p : polygon) {
      if (!kept_.empty() && joined(kept_.back(), p)) {
        kept_.back().lines |= p.lines;
        continue;
      }
      kept_.push_back(p);
    }
    if (kept_.size() >= 2 && joined(kept_.back(), kept_.front())) {
      kept_.front().lines |= kept_.back().lines;
      kept_.pop_back();
    }
    if (kept_.size() >= 3) triangulate_loop(kept_);
  }

  // A convex region given clockwise on the screen, each point once, triangulated by joining
  // its two boundary paths between two corners S and E (any order of steps along them
  // triangulates a convex region). No triangle may have its three points on one line (an
  // edge or a row): rounding turns such a sliver into a fold, and where both sides of the line
  // make it, into an edge with four triangles. Such a triangle can only fan out from S or E,
  // so the corners are chosen with points between them on both paths, S joins both paths'
  // next points in one triangle, and the paths reach E together. Otherwise the steps follow x
  // (from S towards E).
  void triangulate_loop(const Points& polygon) {
    const std::size_t n = polygon.size();
    const auto at = [&](std::size_t k) -> const ChainPoint& {  // k in [0, 2n)
      return polygon[k < n ? k : k - n];
    };
    corners_.clear();
    for (std::size_t k = 0; k < n; ++k)
      if ((at(k + n - 1).lines & at(k).lines & at(k + 1).lines) == 0) corners_.push_back(k);
    if (corners_.size() > kMaxCorners)
      throw std::logic_error("scan_displace: a region with more than 8 corners");
    if (corners_.size() < 2) corners_ = {0, n >> 1};  // all on one line: nothing to avoid
    // The corners whose paths have the most points between them on the shorter path.
    std::size_t s = corners_[0], e = corners_[1], best = 0;
    for (std::size_t a = 0; a < corners_.size(); ++a)
      for (std::size_t b = a + 1; b < corners_.size(); ++b) {
        const std::size_t between = corners_[b] - corners_[a] - 1;
        const std::size_t fewer = std::min(between, n - 2 - between);
        if (fewer > best) std::tie(s, e, best) = std::tuple(corners_[a], corners_[b], fewer);
      }
    // The paths from S to E: clockwise (upper) and counter-clockwise (lower).
    const auto upper = [&](std::size_t i) -> const ChainPoint& { return at(s + i); };
    const auto lower = [&](std::size_t k) -> const ChainPoint& { return at(s + n - k); };
    const std::size_t nu = e - s + 1, nl = n - (e - s) + 1;
    const bool rightwards = !(at(e).x < at(s).x);
    const auto before = [&](const ChainPoint& a, const ChainPoint& b) {
      return rightwards ? !(b.x < a.x) : !(a.x < b.x);
    };
    std::size_t i = 0, k = 0;
    while (i + 1 < nu || k + 1 < nl) {
      bool upper_step;
      if (i + 1 == nu || k + 1 == nl) upper_step = k + 1 == nl;
      else if (i + 2 == nu || k + 2 == nl) upper_step = i + 2 != nu;  // to E together
      else if (i + k == 1) upper_step = i == 0;                      // one triangle at S
      else upper_step = before(upper(i + 1), lower(k + 1));
      if (upper_step) {
        send_triangle(upper(i).index, upper(i + 1).index, lower(k).index);
        ++i;
      } else {
        send_triangle(upper(i).index, lower(k + 1).index, lower(k).index);
        ++k;
      }
    }
  }

  const Datapath& dp_;
  ScanStream<Point>& out_;
  ScanStats& stats_;
  bool flip_ = false;
  std::array<std::array<bool, 3>, 3> joined_{};  // the vertices' bits equal
  std::vector<Sample> span_;
  Points kept_;
  std::vector<std::size_t> corners_;
};

}  // namespace dmvr
