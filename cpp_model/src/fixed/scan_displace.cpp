// The fixed datapath of the scan displacement unit: vertex set-up, the edge walker (its
// crossings ordered by exact integer comparison) and the span interpolator, each point a job of
// the point datapath (scan_point.h: interpolation, sampler, displacer). Each point is an
// interpolation of its edge's or span's ends at an exact parameter t, so every value stays
// between its ends' values.
#include "dmvr/fixed/scan_displace.h"

#include <algorithm>
#include <tuple>
#include <utility>

#include "dmvr/fixed/int_div.h"

namespace dmvr {

int64_t displace_parameter(int64_t num, int64_t den) {
  const auto bits = static_cast<unsigned>(kDisplaceFormats.lerp_bits);
  return static_cast<int64_t>(
      divide_restoring(static_cast<uint64_t>(num) << bits, static_cast<uint64_t>(den),
                       static_cast<int>(bits) + 1)
          .quotient);
}

int64_t displace_round_quotient(int64_t num, int64_t den) {
  return div_floor(2 * num + den, 2 * den);
}

int64_t displace_divide(int64_t uq, int64_t q) {
  return sat_s(div_floor(uq * (int64_t{1} << kDisplaceFormats.unit_frac), q),
               static_cast<unsigned>(kDisplaceFormats.unit_bits));
}

DisplaceTaps displace_taps(int64_t coordinate, int side, bool wrap) {
  const int64_t i = displace_tap_floor(coordinate, side);
  DisplaceTaps t{0, 0, displace_tap_weight(coordinate, side)};
  if (wrap) {
    int64_t i0 = i;
    while (i0 < 0) i0 += side;
    while (i0 >= side) i0 -= side;
    t.i0 = static_cast<int>(i0);
    t.i1 = t.i0 + 1 == side ? 0 : t.i0 + 1;
  } else {
    t.i0 = static_cast<int>(std::clamp<int64_t>(i, 0, side - 1));
    t.i1 = static_cast<int>(std::clamp<int64_t>(i + 1, 0, side - 1));
  }
  return t;
}

namespace {

constexpr int64_t kUnitOne = int64_t{1} << kDisplaceFormats.unit_frac;
constexpr int64_t kPixel = int64_t{1} << kDisplaceFormats.screen_frac;
constexpr int64_t kHalfPixel = kPixel >> 1;

}  // namespace

void fixed_unwrap(const FixedSample& a, FixedSample& b, bool perspective, bool wrap_u) {
  if (!wrap_u) return;
  const int64_t step = displace_unwrap_step(a.u, b.u);
  b.u += step * kUnitOne;
  b.uq += step * (perspective ? b.q : kUnitOne);
}

void fixed_edge_ends(FixedSample& a, FixedSample& b, bool perspective, bool wrap_u) {
  if (b.key() < a.key()) std::swap(a, b);
  fixed_unwrap(a, b, perspective, wrap_u);
}

// The crossings with rows (t = n / dy) and columns (t = m / |dx|) merged by comparing n·|dx|
// with m·dy exactly; a column crossing on a row is that row's point. A column crossing is kept
// on the screen's height only, as the float model's. A crossing's other screen coordinate is
// its exact value rounded, not interpolated at t: rounding keeps the crossings' order on the
// pixel grid, so the emitter's chains stay monotone.
std::vector<FixedEdgeCrossing> fixed_edge_walk(const FixedSample& a, const FixedSample& b,
                                               int width, int height) {
  const int64_t dy = b.sy - a.sy, dx = b.sx - a.sx, adx = dx < 0 ? -dx : dx;
  std::vector<FixedEdgeCrossing> crossings;
  // Rows and columns strictly between the ends; none when the edge is flat that way, and no
  // column crossings when it lies on a row.
  int64_t row = 1, last_row = 0, column = 1, last_column = 0, step = 1;
  if (dy > 0) {
    row = displace_first_centre_above(a.sy);
    last_row = displace_last_centre_below(b.sy, height);
  }
  if (adx > 0 && !(dy == 0 && (a.sy & (kPixel - 1)) == kHalfPixel)) {
    column = displace_first_centre_above(std::min(a.sx, b.sx));
    last_column = displace_last_centre_below(std::max(a.sx, b.sx), width);
    if (dx < 0) {
      std::swap(column, last_column);
      step = -1;
    }
  }
  const auto columns_left = [&] {
    return step > 0 ? column <= last_column : column >= last_column;
  };
  while (row <= last_row || columns_left()) {
    const int64_t n = row <= last_row ? displace_centre(row) - a.sy : 0;
    const int64_t m = columns_left() ? (displace_centre(column) - a.sx) * step : 0;
    const bool row_next = row <= last_row && (!columns_left() || n * adx <= m * dy);
    if (row_next) {
      if (columns_left() && n * adx == m * dy) column += step;  // through the pixel centre
      crossings.push_back({{.t_num = n, .t_den = dy, .x = a.sx, .y = displace_centre(row),
                            .offset_num = n * dx, .offset_den = dy},
                           static_cast<int>(row), -1});
      ++row;
      continue;
    }
    const int64_t y_times_adx = a.sy * adx + m * dy;  // the crossing's sy times |dx|
    if (y_times_adx >= 0 && y_times_adx <= int64_t{height} * kPixel * adx) {
      crossings.push_back({{.t_num = m, .t_den = adx, .x = displace_centre(column), .y = a.sy,
                            .offset_num = m * dy, .offset_den = adx, .offset_on_y = true},
                           -1, static_cast<int>(column)});
    }
    column += step;
  }
  return crossings;
}

namespace {

class FixedDatapath {
 public:
  using Sample = FixedSample;
  using Point = std::array<int64_t, 4>;

  explicit FixedDatapath(const FixedScanSettings& s) : s_(s) {}

  Sample setup(const FixedScanVertex& v) const {
    Sample s{v.sx, v.sy, v.z, v.q, v.u, v.v, v.maximal, v.u, v.v};
    if (s_.perspective) {
      s.uq = mul_rnd(v.u, v.q, kDisplaceFormats.unit_frac);
      s.vq = mul_rnd(v.v, v.q, kDisplaceFormats.unit_frac);
    }
    return s;
  }

  std::vector<ScanEdgePoint<Sample>> edge_points(Sample a, Sample b) const {
    fixed_edge_ends(a, b, s_.perspective, s_.map.wrap_u);
    std::vector<ScanEdgePoint<Sample>> points;
    for (const FixedEdgeCrossing& c : fixed_edge_walk(a, b, s_.width, s_.height))
      points.push_back({fixed_scan_sample(a, b, c.job, s_.perspective), c.row, c.column});
    return points;
  }

  int vertex_row(const Sample& m, const Sample& t, const Sample& b) const {
    const bool on_row = t.sy < m.sy && m.sy < b.sy && m.sy > 0 &&
                        m.sy < int64_t{s_.height} * kPixel &&
                        (m.sy & (kPixel - 1)) == kHalfPixel;
    return on_row ? static_cast<int>(m.sy >> kDisplaceFormats.screen_frac) : -1;
  }

  void span(const Sample& left, Sample right, int64_t y, std::vector<Sample>& out) const {
    fixed_unwrap(left, right, s_.perspective, s_.map.wrap_u);
    const int64_t last = displace_last_centre_below(right.sx, s_.width);
    const int64_t first = std::min<int64_t>(displace_first_centre_above(left.sx), s_.width);
    for (int64_t i = first; i <= last; ++i) {
      const FixedPointJob job{
          .t_num = displace_centre(i) - left.sx, .t_den = right.sx - left.sx,
          .x = displace_centre(i), .y = y};
      out.push_back(fixed_scan_sample(left, right, job, s_.perspective));
    }
  }

  Point displace(const Sample& s) const { return fixed_displace_sample(s, s_.map); }

  static std::array<std::uint64_t, 4> bits(const Point& p) { return fixed_point_bits(p); }

 private:
  const FixedScanSettings& s_;
};

}  // namespace

void scan_displace_unit(const std::vector<std::array<FixedScanVertex, 3>>& triangles,
                        const FixedScanSettings& settings, FixedScanStream& out,
                        ScanStats& stats) {
  const FixedDatapath datapath(settings);
  ScanControl<FixedDatapath> control(datapath, out, stats);
  for (const auto& t : triangles)
    control.scan({datapath.setup(t[0]), datapath.setup(t[1]), datapath.setup(t[2])});
}

FixedScanSettings fixed_second_pass_settings(int width, int height) {
  static constexpr std::uint16_t kZeroTexel = 0;
  return {.width = width, .height = height, .perspective = false,
          .map = {&kZeroTexel, 1, 1, false}};
}

bool fixed_second_pass_triangle(const FixedScanStream& first,
                                const std::array<std::uint32_t, 3>& triangle,
                                std::array<FixedScanVertex, 3>& out, ScanStats& stats) {
  const DisplaceFormats& f = kDisplaceFormats;
  const auto projected = [&](int64_t h, int64_t w, int shift, int bits) {
    const int64_t x = displace_round_quotient(h * (int64_t{1} << shift), w);
    const int64_t s = sat_s(x, static_cast<unsigned>(bits));
    stats.second_pass_saturated += s != x;
    return s;
  };
  for (const std::uint32_t p : triangle) {
    if (first.points.at(p).point[3] <= 0) {
      ++stats.second_pass_dropped;
      return false;
    }
  }
  const int screen_shift = f.screen_frac + f.unit_frac - f.homog_xy_frac;
  for (int k = 0; k < 3; ++k) {
    const std::array<int64_t, 4>& h = first.points[triangle[k]].point;
    out[k] = {};
    out[k].sx = projected(h[0], h[3], screen_shift, f.screen_bits);
    out[k].sy = projected(h[1], h[3], screen_shift, f.screen_bits);
    out[k].z = projected(h[2], h[3], f.unit_frac, f.unit_bits);
    out[k].q = int64_t{1} << f.unit_frac;
  }
  return true;
}

FixedScanInput fixed_second_pass(const FixedScanStream& first, int width, int height,
                                 ScanStats& stats) {
  FixedScanInput in;
  in.settings = fixed_second_pass_settings(width, height);
  std::array<FixedScanVertex, 3> v;
  for (const auto& t : first.triangles)
    if (fixed_second_pass_triangle(first, t, v, stats)) in.triangles.push_back(v);
  return in;
}

}  // namespace dmvr
