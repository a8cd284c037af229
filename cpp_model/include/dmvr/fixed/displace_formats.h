// The fixed-point formats and operations of the scan displacement unit: the C++ mirror of
// hdl/pkg/dmvr_displace_pkg.sv, same names, same results (tests/unit/displace checks the
// constants and every operation against the verilated package); docs/interfaces.md §12.5.
// Integers only: datapath files include it under -mgeneral-regs-only.
#pragma once

#include <cstdint>

#include "dmvr/fixed_ops.h"

namespace dmvr {

// The one list of the unit's widths: member, package constant, value.
#define DMVR_DISPLACE_FORMAT_FIELDS(X)                                                       \
  X(screen_frac, SCREEN_FRAC_BITS, 8)   /* sub-pixel bits of a screen position */           \
  X(screen_bits, SCREEN_BITS, 26)       /* a screen position, signed: the guard band */     \
  X(guard_pixels, GUARD_PIXELS, 65536)  /* the geometry stage clips to [-G, side + G] */    \
  X(max_side, MAX_IMAGE_SIDE, 8192)     /* image width and height */                       \
  X(unit_frac, UNIT_FRAC_BITS, 24)      /* z, q, u, v, u·q, v·q and H.z, H.w */            \
  X(unit_bits, UNIT_BITS, 27)           /* those, signed (s3.24) */                        \
  X(homog_xy_frac, HOMOG_XY_FRAC_BITS, 12) /* H.x, H.y: pixels times H.w */                \
  X(homog_bits, HOMOG_BITS, 36)         /* every H component, signed */                    \
  X(lerp_bits, LERP_BITS, 24)           /* t of the edge walker and the span, u0.24 */     \
  X(texel_bits, TEXEL_BITS, 16)         /* the map's texels, d = texel / (2^16 - 1) */     \
  X(bilinear_bits, BILINEAR_BITS, 12)   /* the sampler's weights */                        \
  X(map_side_bits, MAP_SIDE_BITS, 14)   /* map width and height up to 2^14 */                \
  X(tex_coord_bits, TEX_COORD_BITS, 28) /* u, v, u·q, v·q unwrapped: UNIT_BITS + 1 */

struct DisplaceFormats {
#define DMVR_DISPLACE_FORMAT_MEMBER(member, constant, value) int member = value;
  DMVR_DISPLACE_FORMAT_FIELDS(DMVR_DISPLACE_FORMAT_MEMBER)
#undef DMVR_DISPLACE_FORMAT_MEMBER
};
inline constexpr DisplaceFormats kDisplaceFormats{};

// a + (b - a)·t / 2^LERP_BITS rounded half up, t in [0, 2^LERP_BITS]: between a and b (the
// rounding cannot leave them), so no interpolated value leaves its endpoints' format.
constexpr int64_t displace_lerp(int64_t a, int64_t b, int64_t t) {
  return a + mul_rnd(b - a, t, kDisplaceFormats.lerp_bits);
}

// t = floor(num·2^LERP_BITS / den) for 0 <= num <= den, den > 0: the interpolation parameter of
// an edge or span point, exactly (the hardware's divider is restoring, one bit per stage).
int64_t displace_parameter(int64_t num, int64_t den);

// floor(num / den + 1/2), den > 0, |num| < 2^60: a crossing's other screen coordinate, from
// the edge's offsets exactly.
int64_t displace_round_quotient(int64_t num, int64_t den);

// u = floor(uq·2^UNIT_FRAC_BITS / q), q > 0, saturated to UNIT_BITS: the texture coordinate
// of a point from its homogeneous one, the division per point of perspective-correct mapping.
int64_t displace_divide(int64_t uq, int64_t q);

// Pixel rows and columns, on the sub-pixel grid: the centre of row or column i, the first i
// whose centre lies strictly above lo (at least 0), and the last strictly below hi (at most
// side - 1).
constexpr int64_t displace_centre(int64_t i) {
  const int frac = kDisplaceFormats.screen_frac;
  return i * (int64_t{1} << frac) + (int64_t{1} << (frac - 1));
}
constexpr int64_t displace_first_centre_above(int64_t lo) {
  const int frac = kDisplaceFormats.screen_frac;
  const int64_t i = asr_trn(lo - (int64_t{1} << (frac - 1)), static_cast<unsigned>(frac)) + 1;
  return i < 0 ? 0 : i;
}
constexpr int64_t displace_last_centre_below(int64_t hi, int64_t side) {
  const int frac = kDisplaceFormats.screen_frac;
  const int64_t i = -asr_trn((int64_t{1} << (frac - 1)) - hi, static_cast<unsigned>(frac)) - 1;
  return i > side - 1 ? side - 1 : i;
}

// The periods b's u moves by to come within half a period of a's (a wrapping map): -1, 0, 1.
constexpr int64_t displace_unwrap_step(int64_t a_u, int64_t b_u) {
  const int64_t half = int64_t{1} << (kDisplaceFormats.unit_frac - 1);
  return b_u - a_u > half ? -1 : b_u - a_u < -half ? 1 : 0;
}

// The sampler: d of the map at (u, v), both UNIT_BITS.UNIT_FRAC_BITS, bilinear between the four
// texels around, taps as the float model's (texel i at (i + 0.5) / side), u wrapping or
// clamping, v clamping, the weights truncated to BILINEAR_BITS; d a texel value.
// The first tap, unwrapped and unclamped: floor(coordinate·side - 1/2).
constexpr int64_t displace_tap_floor(int64_t coordinate, int64_t side) {
  const auto frac = static_cast<unsigned>(kDisplaceFormats.unit_frac);
  return asr_trn(coordinate * side - (int64_t{1} << (frac - 1)), frac);
}
// The second tap's weight: the fraction of coordinate·side - 1/2, truncated.
constexpr int64_t displace_tap_weight(int64_t coordinate, int64_t side) {
  const int frac = kDisplaceFormats.unit_frac;
  const int64_t x = coordinate * side - (int64_t{1} << (frac - 1));
  return (x & ((int64_t{1} << frac) - 1)) >> (frac - kDisplaceFormats.bilinear_bits);
}
struct DisplaceTaps {
  int i0, i1;      // texels, 0 <= i < side
  int64_t weight;  // of i1, 0..2^BILINEAR_BITS - 1
};
DisplaceTaps displace_taps(int64_t coordinate, int side, bool wrap);
constexpr int64_t displace_bilinear(int64_t t00, int64_t t10, int64_t t01, int64_t t11,
                                    int64_t wu, int64_t wv) {
  const unsigned w = static_cast<unsigned>(kDisplaceFormats.bilinear_bits);
  const int64_t top = t00 + mul_rnd(t10 - t00, wu, w);
  const int64_t bottom = t01 + mul_rnd(t11 - t01, wu, w);
  return top + mul_rnd(bottom - top, wv, w);
}

// One component of the displaced point, base + d·(maximal - base) with d = texel / (2^16 - 1):
// the texel widened to 0..2^16 (texel + texel >> 15, exact at 0 and at the maximum), times the
// difference, rounded half up. Between base and maximal.
constexpr int64_t displace_component(int64_t base, int64_t maximal, int64_t texel) {
  const unsigned bits = static_cast<unsigned>(kDisplaceFormats.texel_bits);
  const int64_t d = texel + (texel >> (bits - 1));
  return base + mul_rnd(maximal - base, d, bits);
}

}  // namespace dmvr
