// dmvr_displace_pkg against its C++ mirror (displace_formats.h): every constant equals its
// twin, and each operation equals its twin on random operands in the ranges the scan unit
// uses and on their extremes.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>

#include "Vdmvr_displace_ops.h"
#include "Vdmvr_displace_ops_dmvr_displace_pkg.h"
#include "dmvr/fixed/displace_formats.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"

namespace {

using Pkg = Vdmvr_displace_ops_dmvr_displace_pkg;
using dmvr::kDisplaceFormats;

TEST(DisplacePkg, ConstantsEqualTheirTwins) {
#define DMVR_DISPLACE_FORMAT_CHECK(member, constant, value) \
  EXPECT_EQ(static_cast<int>(Pkg::constant), kDisplaceFormats.member) << #constant;
  DMVR_DISPLACE_FORMAT_FIELDS(DMVR_DISPLACE_FORMAT_CHECK)
#undef DMVR_DISPLACE_FORMAT_CHECK
}

class Ops {
 public:
  struct Out {
    int64_t lerp, bilinear, component, tap_floor, tap_weight;
    int64_t centre, first_centre_above, last_centre_below, unwrap_step;
  };
  Out eval(int64_t a, int64_t b, int64_t c, int64_t d = 0, int64_t e = 0, int64_t f = 0) {
    m_->a_i = static_cast<uint64_t>(a);
    m_->b_i = static_cast<uint64_t>(b);
    m_->c_i = static_cast<uint64_t>(c);
    m_->d_i = static_cast<uint64_t>(d);
    m_->e_i = static_cast<uint64_t>(e);
    m_->f_i = static_cast<uint64_t>(f);
    m_->eval();
    auto s = [](uint64_t x) { return static_cast<int64_t>(x); };
    return {s(m_->lerp_o),          s(m_->bilinear_o),
            s(m_->component_o),     s(m_->tap_floor_o),
            s(m_->tap_weight_o),    s(m_->centre_o),
            s(m_->first_centre_above_o), s(m_->last_centre_below_o),
            s(m_->unwrap_step_o)};
  }

 private:
  std::unique_ptr<VerilatedContext> ctx_ = std::make_unique<VerilatedContext>();
  std::unique_ptr<Vdmvr_displace_ops> m_ = std::make_unique<Vdmvr_displace_ops>(ctx_.get());
};

int64_t signed_bits(dmvr::sim::Rng& rng, int bits) {
  const int64_t half = int64_t{1} << (bits - 1);
  return static_cast<int64_t>(rng.below(static_cast<uint64_t>(2 * half))) - half;
}

TEST(DisplacePkg, OperationsEqualTheirTwins) {
  dmvr::sim::Rng rng(dmvr::sim::test_seed("dmvr_displace_pkg"));
  Ops ops;
  const int homog = kDisplaceFormats.homog_bits, unit = kDisplaceFormats.unit_bits;
  const int64_t t_one = int64_t{1} << kDisplaceFormats.lerp_bits;
  const int64_t texel_max = (int64_t{1} << kDisplaceFormats.texel_bits) - 1;
  const int64_t weight_max = (int64_t{1} << kDisplaceFormats.bilinear_bits) - 1;
  const int64_t side_max = int64_t{1} << kDisplaceFormats.map_side_bits;
  const int64_t homog_max = (int64_t{1} << (homog - 1)) - 1;
  const int64_t unit_max = (int64_t{1} << (unit - 1)) - 1;
  for (int i = 0; i < 50000; ++i) {
    // Every fourth vector at the extremes of each operand's range.
    const bool edge = i % 4 == 0;
    const auto pick = [&](int64_t lo, int64_t hi, int64_t random) {
      return edge ? (rng.below(2) ? lo : hi) : random;
    };
    const int64_t a = pick(-homog_max - 1, homog_max, signed_bits(rng, homog));
    const int64_t b = pick(-homog_max - 1, homog_max, signed_bits(rng, homog));
    const int64_t t = pick(0, t_one, static_cast<int64_t>(rng.below(t_one + 1)));
    const int64_t texel = pick(0, texel_max, static_cast<int64_t>(rng.below(texel_max + 1)));
    ASSERT_EQ(ops.eval(a, b, t).lerp, dmvr::displace_lerp(a, b, t))
        << "displace_lerp(" << a << ", " << b << ", " << t << ")";
    ASSERT_EQ(ops.eval(a, b, texel).component, dmvr::displace_component(a, b, texel))
        << "displace_component(" << a << ", " << b << ", " << texel << ")";
    int64_t texels[4];
    for (int64_t& x : texels)
      x = pick(0, texel_max, static_cast<int64_t>(rng.below(texel_max + 1)));
    const int64_t wu = pick(0, weight_max, static_cast<int64_t>(rng.below(weight_max + 1)));
    const int64_t wv = pick(0, weight_max, static_cast<int64_t>(rng.below(weight_max + 1)));
    ASSERT_EQ(ops.eval(texels[0], texels[1], texels[2], texels[3], wu, wv).bilinear,
              dmvr::displace_bilinear(texels[0], texels[1], texels[2], texels[3], wu, wv))
        << "displace_bilinear";
    const int64_t coordinate = pick(-unit_max - 1, unit_max, signed_bits(rng, unit));
    const int64_t side = pick(1, side_max, 1 + static_cast<int64_t>(rng.below(side_max)));
    const Ops::Out taps = ops.eval(coordinate, side, 0);
    ASSERT_EQ(taps.tap_floor, dmvr::displace_tap_floor(coordinate, side))
        << "displace_tap_floor(" << coordinate << ", " << side << ")";
    ASSERT_EQ(taps.tap_weight, dmvr::displace_tap_weight(coordinate, side))
        << "displace_tap_weight(" << coordinate << ", " << side << ")";
    // Pixels: positions over the guard band, near centres and edges; image sides 1..8192.
    const int screen = kDisplaceFormats.screen_bits;
    const int64_t screen_max = (int64_t{1} << (screen - 1)) - 1;
    const int64_t position = rng.percent(30) ? (signed_bits(rng, 12) & ~int64_t{255}) +
                                                   128 + static_cast<int64_t>(rng.below(3)) - 1
                                             : pick(-screen_max - 1, screen_max,
                                                    signed_bits(rng, screen));
    const int64_t image = pick(1, kDisplaceFormats.max_side,
                               1 + static_cast<int64_t>(rng.below(kDisplaceFormats.max_side)));
    const int64_t index = signed_bits(rng, 18);
    const Ops::Out px = ops.eval(position, image, 0);
    ASSERT_EQ(ops.eval(index, 0, 0).centre, dmvr::displace_centre(index)) << index;
    ASSERT_EQ(px.first_centre_above, dmvr::displace_first_centre_above(position)) << position;
    ASSERT_EQ(px.last_centre_below, dmvr::displace_last_centre_below(position, image))
        << position << ", " << image;
    const int64_t u_a = pick(-unit_max - 1, unit_max, signed_bits(rng, unit));
    const int64_t u_b = rng.percent(50) ? u_a + signed_bits(rng, kDisplaceFormats.unit_frac + 1)
                                        : pick(-unit_max - 1, unit_max, signed_bits(rng, unit));
    ASSERT_EQ(ops.eval(u_a, u_b, 0).unwrap_step, dmvr::displace_unwrap_step(u_a, u_b))
        << u_a << ", " << u_b;
  }
}

}  // namespace
