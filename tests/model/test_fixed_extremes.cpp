// The foundation's extreme volumes again, through the fixed model in every configuration: an
// all-zero volume is transparent with every lattice sample composited, an all-maximum 16-bit
// volume under the full ramp is opaque white where the box is and stops each ray at its first
// sample, and a single voxel still renders; the counts are the float model's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "dmvr/fixed_renderer.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/synthetic.h"

namespace {

class FixedExtremes : public ::testing::TestWithParam<std::string> {
 protected:
  const dmvr::Formats f = dmvr::load_formats(dmvr::config_file(GetParam()));
  dmvr::RenderResult fixed(const dmvr::Scene& s, const dmvr::Volume& v) const {
    const dmvr::FixedVolume xv = dmvr::prepare_fixed_volume(v, s.volume.gradient, f);
    return dmvr::FixedRenderer(s, v, xv, f).render({}, 1);
  }
  dmvr::RenderResult floating(const dmvr::Scene& s, const dmvr::Volume& v) const {
    const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, s.volume.gradient);
    return dmvr::FloatRenderer(s, fv, f).render({}, 1);
  }
  static dmvr::Scene scene() {
    dmvr::Scene s;
    s.camera.projection = dmvr::Projection::parallel;
    s.camera.azimuth_deg = s.camera.elevation_deg = 0;
    s.camera.width = s.camera.height = 4;
    s.transfer_function = {{0, {0, 0, 0, 0}}, {65535, {1, 1, 1, 1}}};
    s.early_ray_termination = 0.95;
    s.shading.enabled = true;
    return s;
  }
};

TEST_P(FixedExtremes, AllZeroAndAllMaximum) {
  const dmvr::Scene s = scene();
  const dmvr::Volume zero = dmvr::make_constant({8, 8, 8}, 16, 0);
  const dmvr::Volume full = dmvr::make_constant({8, 8, 8}, 16, 65535);
  const dmvr::RenderResult rz = fixed(s, zero), fz = floating(s, zero);
  for (uint8_t c : rz.image.rgb) EXPECT_EQ(c, 0);
  EXPECT_EQ(rz.stats.terminated_rays, 0u);
  EXPECT_EQ(rz.stats.samples, fz.stats.samples);
  EXPECT_GE(rz.stats.samples, 4u * 14u);
  // The box covers the central 2x2 pixels; the largest stored value is the last table entry,
  // opaque, so each covered ray stops at once. The gradient is zero: ambient only, 0.2 in float
  // (pixel 51); fixed rounds KA to NF bits and the colour to C bits: within
  // 255·(2^-(C+1) + 2^-(NF+1)) + 1/2 of it.
  const dmvr::RenderResult rf = fixed(s, full), ff = floating(s, full);
  const double bound = 255.0 * (std::ldexp(1.0, -(f.color_bits + 1)) +
                                std::ldexp(1.0, -(f.normal_frac + 1))) + 0.5;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const bool covered = x >= 1 && x <= 2 && y >= 1 && y <= 2;
      EXPECT_EQ(ff.image.pixel(x, y)[0], covered ? 51 : 0) << x << ", " << y;
      EXPECT_EQ(rf.image.pixel(x, y)[0] > 0, covered) << x << ", " << y;
      EXPECT_LE(std::abs(rf.image.pixel(x, y)[0] - ff.image.pixel(x, y)[0]), bound);
    }
  EXPECT_EQ(rf.stats.samples, 4u);
  EXPECT_EQ(rf.stats.terminated_rays, 4u);
}

TEST_P(FixedExtremes, OneVoxelVolume) {
  dmvr::Scene s = scene();
  s.shading.enabled = false;
  const dmvr::Volume one = dmvr::make_constant({1, 1, 1}, 8, 255);
  const dmvr::RenderResult r = fixed(s, one), fl = floating(s, one);
  EXPECT_EQ(r.stats.samples, fl.stats.samples);
  EXPECT_EQ(r.image.rgb, fl.image.rgb);
}

INSTANTIATE_TEST_SUITE_P(Configs, FixedExtremes, ::testing::ValuesIn(dmvr::config_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
