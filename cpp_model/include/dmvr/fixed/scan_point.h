// The point datapath of the fixed scan displacement unit (docs/interfaces.md §12.5): one point
// interpolated between two samples at an exact parameter, its texture lookup and its
// displacement. The edge walker and the span interpolator describe each point as a
// FixedPointJob; the RTL twin is hdl/displace/dmvr_displace_point.sv. Integers only.
#pragma once

#include <array>
#include <cstdint>
#include <tuple>

namespace dmvr {

// A sample as the unit interpolates it: a vertex after set-up, or an edge or span point.
struct FixedSample {
  int64_t sx, sy;  // screen position, SCREEN_BITS with SCREEN_FRAC_BITS fraction
  int64_t z;       // the base point's z/w
  int64_t q;       // w_near / w of the base point
  int64_t uq, vq;  // texture coordinates times q (screen interpolation: themselves)
  std::array<int64_t, 4> maximal;  // H of Q over the base point's w
  int64_t u, v;                    // the texture coordinates, for the sampler and for unwrapping

  auto key() const {
    return std::tie(sy, sx, z, q, uq, vq, maximal[0], maximal[1], maximal[2], maximal[3]);
  }
};

// One point between samples a and b (b already unwrapped towards a).
struct FixedPointJob {
  int64_t t_num = 0, t_den = 1;  // t = displace_parameter(t_num, t_den), 0 <= t_num <= t_den
  int64_t x = 0, y = 0;          // its screen position, but for the offset
  int64_t offset_num = 0, offset_den = 1;  // offset = displace_round_quotient(num, den) ...
  bool offset_on_y = false;                // ... added to y, else to x
  bool vertex = false;  // the point is a itself, with its own u and v (t_num = 0)
};

// The displacement map as the sampler's texture port reads it.
struct FixedMapPort {
  const std::uint16_t* texels = nullptr;  // width * height, row-major from the top
  int width = 0, height = 0;
  bool wrap_u = false;
};

// The interpolated sample: attributes displace_lerp(a, b, t), the screen position from the
// job, u and v divided (perspective) or interpolated (screen).
FixedSample fixed_scan_sample(const FixedSample& a, const FixedSample& b,
                              const FixedPointJob& job, bool perspective);

// The sampler and the displacer: D = B + d(u, v)·(Q·q − B) per component of H.
std::array<int64_t, 4> fixed_displace_sample(const FixedSample& s, const FixedMapPort& map);

}  // namespace dmvr
