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
  std::uint64_t base_triangles = 0;     // triangles given
  std::uint64_t clipped_triangles = 0;  // of which a clipping plane cut off a part
  std::uint64_t culled_triangles = 0;   // of which all lies outside a clipping plane
  std::uint64_t scanned_triangles = 0;  // triangles scanned (clipping makes one or more)
  std::uint64_t rows = 0;               // pixel rows crossed, summed over scanned triangles
  std::uint64_t emitted_triangles = 0;  // in the displaced mesh
  std::uint64_t saturated_values = 0;   // fixed model: vertex values clamped to their format
};

// Points are the datapath's, shared points are shared indices: the emitter joins bit-identical
// points. Triangles turn as the base's.
template <class Point>
struct ScanMesh {
  std::vector<Point> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// A point of an edge between its ends: where it crosses pixel row `row`, or a pixel column
// (row -1).
template <class Sample>
struct ScanEdgePoint {
  Sample s;
  int row;
};

// Datapath provides
//   Sample (members sx, sy: the screen position), Point, and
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

  ScanControl(const Datapath& datapath, ScanMesh<Point>& out, ScanStats& stats)
      : dp_(datapath), out_(out), stats_(stats) {}

  // Every triangle goes out clockwise on the screen (y down: T, then the right side, then B);
  // `flip_` turns them back to the base's orientation.
  void scan(const std::array<Sample, 3>& v) {
    ++stats_.scanned_triangles;
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::tie(v[a].sy, v[a].sx, a) < std::tie(v[b].sy, v[b].sx, b);
    });
    const Sample& t = v[order[0]];
    const Sample& m = v[order[1]];
    const Sample& b = v[order[2]];
    const Coord cross = (b.sx - t.sx) * (m.sy - t.sy) - (b.sy - t.sy) * (m.sx - t.sx);
    const bool m_right = cross <= 0;  // collinear: either will do, the right by choice
    const bool even = order == std::array{0, 1, 2} || order == std::array{1, 2, 0} ||
                      order == std::array{2, 0, 1};
    flip_ = even != m_right;

    const std::uint32_t it = emit(t), im = emit(m), ib = emit(b);
    const auto edge = [](std::uint32_t x, std::uint32_t y) {
      return std::uint64_t{std::min(x, y)} << 32 | std::max(x, y);
    };
    // Both sides from T down to B, ends excluded; each has one point on every row crossed. An
    // edge's points come in its canonical order, which begins with (sy, sx): top down.
    std::vector<SidePoint> long_side, short_side;
    for (const EdgePoint& p : dp_.edge_points(t, b))
      long_side.push_back({p, kEdgeTB, edge(it, ib)});
    for (const EdgePoint& p : dp_.edge_points(t, m))
      short_side.push_back({p, kEdgeTM, edge(it, im)});
    short_side.push_back({{m, dp_.vertex_row(m, t, b)}, kEdgeTM | kEdgeMB, kVertex});
    for (const EdgePoint& p : dp_.edge_points(m, b))
      short_side.push_back({p, kEdgeMB, edge(im, ib)});
    const std::vector<SidePoint>& right = m_right ? short_side : long_side;
    const std::vector<SidePoint>& left = m_right ? long_side : short_side;
    const auto side_point = [&](const SidePoint& p, unsigned lines = 0) {
      return ChainPoint{emit(p.point.s, p.edge), p.point.s.sx, p.lines | lines};
    };

    Points upper{{it, t.sx, kEdgeTB | kEdgeTM}};
    std::size_t r = 0, l = 0;  // the next point of each side
    while (true) {
      // The region below `upper`: the right side down to its next row point, the row (or B)
      // from right to left, the left side up.
      Points polygon = upper;
      for (; r < right.size() && right[r].point.row < 0; ++r)
        polygon.push_back(side_point(right[r]));
      std::size_t left_end = l;
      while (left_end < left.size() && left[left_end].point.row < 0) ++left_end;
      if ((r < right.size()) != (left_end < left.size()))
        throw std::logic_error("scan_displace: the sides of a triangle cross different rows");
      Points lower;
      if (r < right.size()) {
        ++stats_.rows;
        // Rows alternate between two line bits: a region's upper and lower rows differ.
        const unsigned row_line = right[r].point.row & 1 ? kOddRow : kEvenRow;
        lower = {side_point(left[left_end], row_line)};
        span_.clear();
        dp_.span(left[left_end].point.s, right[r].point.s, right[r].point.s.sy, span_);
        for (const Sample& s : span_) lower.push_back({emit_own(s), s.sx, row_line});
        lower.push_back(side_point(right[r], row_line));
      } else {
        lower = {{ib, b.sx, kEdgeTB | kEdgeMB}};
      }
      polygon.insert(polygon.end(), lower.rbegin(), lower.rend());
      for (std::size_t k = left_end; k-- > l;) polygon.push_back(side_point(left[k]));
      triangulate(polygon);
      if (r == right.size()) break;
      upper = std::move(lower);
      ++r;
      l = left_end + 1;
    }
  }

 private:
  using EdgePoint = ScanEdgePoint<Sample>;
  // The lines a point lies on: the triangle's edges (between T, M and B), the rows.
  static constexpr unsigned kEdgeTB = 1, kEdgeTM = 2, kEdgeMB = 4, kEvenRow = 8, kOddRow = 16;
  static constexpr std::uint64_t kVertex = ~std::uint64_t{0};
  struct SidePoint {
    EdgePoint point;
    unsigned lines;
    std::uint64_t edge;  // its edge's endpoints' indices, or kVertex
  };
  struct ChainPoint {
    std::uint32_t index;
    Coord x;
    unsigned lines;
  };
  using Points = std::vector<ChainPoint>;

  // The displaced point's index. Vertices and edge points are shared with the neighbouring
  // triangles and joined when bit-identical, an edge point only with points of its own edge
  // (crossings of two edges that round alike near their vertex stay apart); a span point lies
  // strictly inside its triangle and is its own.
  std::uint32_t emit(const Sample& s, std::uint64_t edge = kVertex) {
    const Point d = dp_.displace(s);
    const std::array<std::uint64_t, 4> bits = dp_.bits(d);
    const auto next = static_cast<std::uint32_t>(out_.points.size());
    auto [it, added] = index_.emplace(JoinKey{bits[0], bits[1], bits[2], bits[3], edge}, next);
    if (added) out_.points.push_back(d);
    return it->second;
  }
  std::uint32_t emit_own(const Sample& s) {
    out_.points.push_back(dp_.displace(s));
    return static_cast<std::uint32_t>(out_.points.size() - 1);
  }

  void emit_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    // A triangle with a repeated point adds an edge and its reverse: leaving it out keeps the
    // mesh closed.
    if (a == b || b == c || c == a) return;
    out_.triangles.push_back(flip_ ? std::array{a, c, b} : std::array{a, b, c});
    ++stats_.emitted_triangles;
  }

  // A region given clockwise on the screen. Points joined into one (a base triangle with two
  // coincident vertices) split its boundary into loops: a loop of two points is a spike,
  // which the neighbours across its edges close between them; each longer loop is
  // triangulated on its own.
  void triangulate(const Points& polygon) {
    ++stamp_;
    seen_.resize(out_.points.size(), 0);
    bool repeated = false;
    for (const ChainPoint& p : polygon) {
      repeated = repeated || seen_[p.index] == stamp_;
      seen_[p.index] = stamp_;
    }
    if (!repeated) return triangulate_loop(polygon);
    Points open;  // the boundary walked so far, each point once
    for (const ChainPoint& p : polygon) {
      const auto seen = std::find_if(open.begin(), open.end(),
                                     [&](const ChainPoint& q) { return q.index == p.index; });
      if (seen == open.end()) {
        open.push_back(p);
        continue;
      }
      seen->lines |= p.lines;
      if (open.end() - seen >= 3) triangulate_loop(Points(seen, open.end()));
      open.erase(seen + 1, open.end());
    }
    if (open.size() >= 3) triangulate_loop(open);
  }

  // A convex region given clockwise on the screen, each point once, triangulated by joining
  // its two boundary paths between two corners S and E (any order of steps along them
  // triangulates a convex region). No triangle may have its three points on one line (an
  // edge or a row): rounding turns such a sliver into a fold, and where both sides of the line
  // make it, into an edge with four triangles. Such a triangle can only fan out from S or E,
  // so the corners are chosen with points between them on both paths, S joins both paths'
  // next points in one triangle, and the paths reach E together. Otherwise the steps follow x
  // (from S towards E). Triangles out of a repeated point are dropped by emit_triangle.
  void triangulate_loop(const Points& polygon) {
    const std::size_t n = polygon.size();
    const auto at = [&](std::size_t k) -> const ChainPoint& {  // k in [0, 2n)
      return polygon[k < n ? k : k - n];
    };
    corners_.clear();
    for (std::size_t k = 0; k < n; ++k)
      if ((at(k + n - 1).lines & at(k).lines & at(k + 1).lines) == 0) corners_.push_back(k);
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
        emit_triangle(upper(i).index, upper(i + 1).index, lower(k).index);
        ++i;
      } else {
        emit_triangle(upper(i).index, lower(k + 1).index, lower(k).index);
        ++k;
      }
    }
  }

  using JoinKey = std::array<std::uint64_t, 5>;
  struct BitsHash {
    std::size_t operator()(const JoinKey& b) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const std::uint64_t x : b) h = (h ^ x) * 0x100000001b3ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };

  const Datapath& dp_;
  ScanMesh<Point>& out_;
  ScanStats& stats_;
  bool flip_ = false;
  std::vector<Sample> span_;
  std::vector<std::size_t> corners_;
  std::vector<std::uint32_t> seen_;  // per point, the last polygon's stamp it was in
  std::uint32_t stamp_ = 0;
  std::unordered_map<JoinKey, std::uint32_t, BitsHash> index_;
};

}  // namespace dmvr
