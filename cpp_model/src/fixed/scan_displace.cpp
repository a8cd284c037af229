// The fixed datapath of the scan displacement unit, stage by stage: vertex set-up, the edge
// walker (its crossings ordered by exact integer comparison), the span interpolator, the
// sampler with its texture port and the displacer. Each point is an interpolation of its edge's
// or span's ends at an exact parameter t, so every value stays between its ends' values.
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

struct FixedSample {
  int64_t sx, sy;  // screen position
  int64_t z;       // the base point's z/w
  int64_t q;       // w_near / w of the base point
  int64_t uq, vq;  // texture coordinates times q (screen interpolation: themselves)
  std::array<int64_t, 4> maximal;
  int64_t u, v;  // the texture coordinates, for the sampler and for unwrapping

  auto key() const {
    return std::tie(sy, sx, z, q, uq, vq, maximal[0], maximal[1], maximal[2], maximal[3]);
  }
};

// The centre of pixel row or column i, and the first and last i whose centre lies strictly
// between lo and hi (floor and ceiling of the sub-pixel grid), clamped to [0, side - 1].
int64_t centre(int64_t i) { return i * kPixel + kHalfPixel; }
int64_t first_centre_above(int64_t lo) {
  return std::max<int64_t>(asr_trn(lo - kHalfPixel, kDisplaceFormats.screen_frac) + 1, 0);
}
int64_t last_centre_below(int64_t hi, int side) {
  return std::min<int64_t>(-asr_trn(kHalfPixel - hi, kDisplaceFormats.screen_frac) - 1,
                           side - 1);
}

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

  // The crossings with rows (t = n / dy) and columns (t = m / |dx|) merged by comparing
  // n·|dx| with m·dy exactly; a column crossing on a row is that row's point. A column
  // crossing is kept on the screen's height only, as the float model's. A crossing's other
  // screen coordinate is its exact value rounded, not interpolated at t: rounding keeps the
  // crossings' order on the pixel grid, so the emitter's chains stay monotone.
  std::vector<ScanEdgePoint<Sample>> edge_points(Sample a, Sample b) const {
    if (b.key() < a.key()) std::swap(a, b);
    unwrap(a, b);
    const int64_t dy = b.sy - a.sy, dx = b.sx - a.sx, adx = dx < 0 ? -dx : dx;
    std::vector<ScanEdgePoint<Sample>> points;
    // Rows and columns strictly between the ends; none when the edge is flat that way, and no
    // column crossings when it lies on a row.
    int64_t row = 1, last_row = 0, column = 1, last_column = 0, step = 1;
    if (dy > 0) {
      row = first_centre_above(a.sy);
      last_row = last_centre_below(b.sy, s_.height);
    }
    if (adx > 0 && !(dy == 0 && (a.sy & (kPixel - 1)) == kHalfPixel)) {
      column = first_centre_above(std::min(a.sx, b.sx));
      last_column = last_centre_below(std::max(a.sx, b.sx), s_.width);
      if (dx < 0) {
        std::swap(column, last_column);
        step = -1;
      }
    }
    const auto columns_left = [&] {
      return step > 0 ? column <= last_column : column >= last_column;
    };
    while (row <= last_row || columns_left()) {
      const int64_t n = row <= last_row ? centre(row) - a.sy : 0;
      const int64_t m = columns_left() ? (centre(column) - a.sx) * step : 0;
      const bool row_next = row <= last_row && (!columns_left() || n * adx <= m * dy);
      if (row_next) {
        if (columns_left() && n * adx == m * dy) column += step;  // through the pixel centre
        Sample p = lerp(a, b, displace_parameter(n, dy));
        p.sx = a.sx + displace_round_quotient(n * dx, dy);
        p.sy = centre(row);
        points.push_back({p, static_cast<int>(row)});
        ++row;
        continue;
      }
      const int64_t y_times_adx = a.sy * adx + m * dy;  // the crossing's sy times |dx|
      if (y_times_adx >= 0 && y_times_adx <= int64_t{s_.height} * kPixel * adx) {
        Sample p = lerp(a, b, displace_parameter(m, adx));
        p.sx = centre(column);
        p.sy = a.sy + displace_round_quotient(m * dy, adx);
        points.push_back({p, -1});
      }
      column += step;
    }
    return points;
  }

  int vertex_row(const Sample& m, const Sample& t, const Sample& b) const {
    const bool on_row = t.sy < m.sy && m.sy < b.sy && m.sy > 0 &&
                        m.sy < int64_t{s_.height} * kPixel &&
                        (m.sy & (kPixel - 1)) == kHalfPixel;
    return on_row ? static_cast<int>(m.sy >> kDisplaceFormats.screen_frac) : -1;
  }

  void span(const Sample& left, Sample right, int64_t y, std::vector<Sample>& out) const {
    unwrap(left, right);
    const int64_t last = last_centre_below(right.sx, s_.width);
    for (int64_t i = std::min<int64_t>(first_centre_above(left.sx), s_.width); i <= last; ++i) {
      Sample p = lerp(left, right, displace_parameter(centre(i) - left.sx, right.sx - left.sx));
      p.sx = centre(i);
      p.sy = y;
      out.push_back(p);
    }
  }

  Point displace(const Sample& s) const {
    const int xy = kDisplaceFormats.homog_xy_frac - kDisplaceFormats.screen_frac;
    const Point base{s.sx * (int64_t{1} << xy), s.sy * (int64_t{1} << xy), s.z, kUnitOne};
    const int64_t d = sample(s.u, s.v);
    Point p;
    for (int c = 0; c < 4; ++c) p[c] = displace_component(base[c], s.maximal[c], d);
    return p;
  }

  static std::array<std::uint64_t, 4> bits(const Point& p) {
    return {static_cast<std::uint64_t>(p[0]), static_cast<std::uint64_t>(p[1]),
            static_cast<std::uint64_t>(p[2]), static_cast<std::uint64_t>(p[3])};
  }

 private:
  // b's u brought within half a period of a's (the short way round a wrapping map).
  void unwrap(const Sample& a, Sample& b) const {
    if (!s_.map.wrap_u) return;
    const int64_t period_q = s_.perspective ? b.q : kUnitOne;
    if (b.u - a.u > (kUnitOne >> 1)) {
      b.u -= kUnitOne;
      b.uq -= period_q;
    } else if (b.u - a.u < -(kUnitOne >> 1)) {
      b.u += kUnitOne;
      b.uq += period_q;
    }
  }

  Sample lerp(const Sample& a, const Sample& b, int64_t t) const {
    Sample r;
    r.sx = displace_lerp(a.sx, b.sx, t);
    r.sy = displace_lerp(a.sy, b.sy, t);
    r.z = displace_lerp(a.z, b.z, t);
    r.q = displace_lerp(a.q, b.q, t);
    r.uq = displace_lerp(a.uq, b.uq, t);
    r.vq = displace_lerp(a.vq, b.vq, t);
    for (int c = 0; c < 4; ++c) r.maximal[c] = displace_lerp(a.maximal[c], b.maximal[c], t);
    r.u = s_.perspective ? displace_divide(r.uq, r.q) : r.uq;
    r.v = s_.perspective ? displace_divide(r.vq, r.q) : r.vq;
    return r;
  }

  int64_t sample(int64_t u, int64_t v) const {
    const FixedMapPort& m = s_.map;
    const DisplaceTaps tu = displace_taps(u, m.width, m.wrap_u);
    const DisplaceTaps tv = displace_taps(v, m.height, false);
    const auto texel = [&](int i, int j) {
      return int64_t{m.texels[static_cast<std::size_t>(j) * m.width + i]};
    };
    return displace_bilinear(texel(tu.i0, tv.i0), texel(tu.i1, tv.i0), texel(tu.i0, tv.i1),
                             texel(tu.i1, tv.i1), tu.weight, tv.weight);
  }

  const FixedScanSettings& s_;
};

}  // namespace

void scan_displace_unit(const std::vector<std::array<FixedScanVertex, 3>>& triangles,
                        const FixedScanSettings& settings, FixedDisplacedMesh& out,
                        ScanStats& stats) {
  const FixedDatapath datapath(settings);
  ScanControl<FixedDatapath> control(datapath, out, stats);
  for (const auto& t : triangles)
    control.scan({datapath.setup(t[0]), datapath.setup(t[1]), datapath.setup(t[2])});
}

}  // namespace dmvr
