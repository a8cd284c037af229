// The surface normal unit, interval classification and gradient-magnitude modulation
// (docs/interfaces.md §8.5-§8.6), each against the float model's corresponding step with a
// stated bound, in every configuration of hdl/configs; and whole images in both modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/surface_normal.h"
#include "dmvr/fixed_renderer.h"
#include "dmvr/fixed_ops.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/metrics.h"
#include "dmvr/synthetic.h"
#include "dmvr/transfer_function.h"

namespace {

using dmvr::FrameRegisters;
using dmvr::TfEntry;

class Modes : public ::testing::TestWithParam<std::string> {
 protected:
  const dmvr::Formats f = dmvr::load_formats(dmvr::config_file(GetParam()));
  std::mt19937_64 rng{0x5eed'0000 + std::hash<std::string>{}(GetParam())};
  int64_t range(int64_t lo, int64_t hi) {
    return std::uniform_int_distribution<int64_t>(lo, hi)(rng);
  }
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  dmvr::VoxelMapping identity(int gradient_exponent = 0) const {
    return {(int64_t{1} << f.density_bits) - 1, gradient_exponent};
  }
  int64_t density_top() const { return ((int64_t{1} << f.density_bits) - 1) << f.weight_bits; }
  // Registers from the host set-up for a scene over a 2x2x2 volume with the given mapping
  // (by default one stored unit per table entry, so interpolated densities are stored·2^W).
  FrameRegisters registers(const dmvr::Scene& scene, dmvr::VoxelMapping mapping) const {
    dmvr::Volume v = dmvr::make_constant({2, 2, 2}, 8, 0);
    return dmvr::make_frame_registers(scene, v, mapping, f);
  }
};

// The magnitude against |g| of the same integer gradient: rsqrt's relative error ε (at most
// 32·2^-R in every configuration: tests/model/test_fixed_ray_caster.cpp measures 2.5·2^-R by
// default, 24·2^-20 in `narrow`) scales |g|, each normal component's rounding (1/2 of 2^-NF)
// adds |g_i|·2^-(NF+1), and the final rounding 1/2. Units of 2^-W.
TEST_P(Modes, FixedSurfaceNormalMagnitudeAndDirection) {
  dmvr::Scene scene;
  scene.shading.enabled = true;
  const FrameRegisters rg = registers(scene, identity());
  const int64_t gmax = (int64_t{1} << (f.gradient_bits - 1 + f.weight_bits)) - 1;
  const double eps = std::ldexp(32.0, -f.rsqrt_frac);
  double worst = 0.0;
  EXPECT_EQ(dmvr::surface_normal(std::array<int64_t, 3>{0, 0, 0}.data(), rg), dmvr::SurfaceNormal{});
  for (int i = 0; i < 20000; ++i) {
    const int64_t top = i % 4 == 0 ? 8 : gmax;  // small gradients too
    const int64_t g[3] = {range(-top, top), range(-top, top), range(-top, top)};
    const dmvr::SurfaceNormal n = dmvr::surface_normal(g, rg);
    const glm::dvec3 gv{double(g[0]), double(g[1]), double(g[2])};
    const double len = glm::length(gv);
    ASSERT_EQ(n.g2, g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (len == 0.0) continue;
    const double bound = len * eps +
                         (std::abs(gv.x) + std::abs(gv.y) + std::abs(gv.z)) *
                             std::ldexp(1.0, -(f.normal_frac + 1)) + 0.5;
    const double err = std::abs(double(n.magnitude) - len);
    worst = std::max(worst, err / bound);
    ASSERT_LE(err, bound) << "g = " << g[0] << ", " << g[1] << ", " << g[2];
    for (int a = 0; a < 3; ++a)  // against the gradient, unit length
      ASSERT_LE(std::abs(std::ldexp(double(n.n[a]), -f.normal_frac) + gv[a] / len),
                eps + std::ldexp(1.0, -(f.normal_frac + 1)));
  }
  std::printf("%-8s surface normal magnitude: worst error %.2f of the bound\n", GetParam().c_str(),
              worst);
}

// Interval mode chooses the interval the float model chooses whenever no bound lies within the
// host's rounding of the bounds (1/2 of 2^-W stored units, s_d = 0) of the segment's ends; the
// entry is then the float RGBA rounded (1/2 LSB). A segment that crosses an interval without
// ending in it still classifies (the thin-feature case).
TEST_P(Modes, FixedClassifyIntervalsAgainstFloat) {
  int compared = 0;
  for (int frame = 0; frame < 40; ++frame) {
    dmvr::Scene scene;
    scene.step = real(0.25, 2.0);
    scene.mode = frame % 5 == 0 ? dmvr::RenderMode::mip : dmvr::RenderMode::composite;
    const double top = double((int64_t{1} << f.density_bits) - 1);
    const int count = int(range(1, dmvr::kMaxClassIntervals));
    for (int i = 0; i < count; ++i) {
      const double lo = real(-0.05 * top, top), width = frame % 3 == 0 ? 0.0 : real(0, 0.2 * top);
      scene.intervals.push_back({std::max(0.0, lo), std::max(0.0, lo) + width,
                                 {real(0, 1), real(0, 1), real(0, 1), real(0, 1)}});
    }
    const FrameRegisters rg = registers(scene, identity());
    ASSERT_TRUE(rg.intervals);
    const bool mip = scene.mode == dmvr::RenderMode::mip;
    for (int i = 0; i < 400; ++i) {
      const int64_t d = range(0, density_top()), prev = i % 4 == 0 ? d : range(0, density_top());
      const double dr = std::ldexp(double(d), -f.weight_bits);
      const double pr = std::ldexp(double(prev), -f.weight_bits);
      const double lo = std::min(dr, pr), hi = std::max(dr, pr);
      const double near = std::ldexp(1.0, -f.weight_bits);
      bool ambiguous = false;
      for (const dmvr::ClassInterval& in : scene.intervals)
        for (double b : {in.lo, in.hi})
          ambiguous |= std::abs(b - lo) <= near || std::abs(b - hi) <= near;
      if (ambiguous) continue;
      ++compared;
      const TfEntry got = dmvr::classify(d, prev, rg);
      const dmvr::Rgba want = dmvr::classify_intervals(scene.intervals, lo, hi, scene.step, mip);
      const int64_t g[4] = {got.r, got.g, got.b, got.a};
      for (int k = 0; k < 4; ++k) {
        const int bits = k < 3 ? f.color_bits : f.alpha_bits;
        ASSERT_LE(std::abs(std::ldexp(double(g[k]), -bits) - want[k]),
                  std::ldexp(1.0, -(bits + 1)) + 1e-12)
            << "channel " << k << ", segment [" << lo << ", " << hi << "]";
      }
    }
  }
  EXPECT_GT(compared, 40 * 300);
  // A zero-width interval between two samples, and nothing either side of it.
  dmvr::Scene one;
  one.intervals = {{100, 100, {1, 1, 1, 1}}};
  const FrameRegisters rg = registers(one, identity());
  const int64_t at = int64_t{100} << f.weight_bits;
  EXPECT_GT(dmvr::classify(at - 5, at + 7, rg).a, 0);
  EXPECT_GT(dmvr::classify(at + 7, at - 5, rg).a, 0);
  EXPECT_GT(dmvr::classify(at, at, rg).a, 0);
  EXPECT_EQ(dmvr::classify(at + 1, at + 9, rg), TfEntry{});
  EXPECT_EQ(dmvr::classify(at - 9, at - 1, rg), TfEntry{});
}

// Modulation against the float ramp at the same |g|: the factor m (u.NF) errs by the rounding
// of GMOD_LO (1/2 unit of |g| times the slope 2^NF/range), the gain's relative rounding
// (2^-19 of at most 2^NF) and the final rounding (1/2); the opacity by alpha·err_m plus 1/2 LSB.
TEST_P(Modes, FixedGradientModulationAgainstFloat) {
  double worst = 0.0;
  for (int frame = 0; frame < 60; ++frame) {
    dmvr::Scene scene;
    const int e = int(range(-4, 6));
    const double low = frame % 4 == 0 ? 0.0 : real(0, 50), high = low + std::exp(real(-3, 5));
    scene.gradient_modulation = dmvr::GradientModulation{low, high};
    const FrameRegisters rg = registers(scene, identity(e));
    ASSERT_TRUE(rg.gmod);
    const double units = std::ldexp(1.0, e + f.weight_bits);  // |g| units per stored unit
    const double range_units = (high - low) * units;
    const double nf = std::ldexp(1.0, f.normal_frac);
    const double err_m = (0.5 / range_units + std::ldexp(1.0, -19)) * nf + 0.5;
    const int64_t gtop = int64_t{1} << (f.gradient_bits + f.weight_bits);
    for (int i = 0; i < 300; ++i) {
      const int64_t mag = range(0, gtop);
      const int64_t alpha = range(0, int64_t{1} << f.alpha_bits);
      const double m = dmvr::modulation(scene.gradient_modulation, double(mag) / units);
      const double want = double(alpha) * m;
      const int64_t got = dmvr::modulate_opacity(alpha, mag, rg);
      const double bound = double(alpha) * err_m / nf + 0.5;
      worst = std::max(worst, std::abs(double(got) - want) / bound);
      ASSERT_LE(std::abs(double(got) - want), bound)
          << "|g| " << mag << ", alpha " << alpha << ", ramp [" << low << ", " << high << "]";
    }
  }
  // Without modulation the opacity passes unchanged.
  const FrameRegisters off = registers(dmvr::Scene{}, identity());
  EXPECT_FALSE(off.gmod);
  EXPECT_EQ(dmvr::modulate_opacity(1234, 0, off), 1234);
  std::printf("%-8s gradient modulation: worst error %.2f of the bound\n", GetParam().c_str(),
              worst);
}

INSTANTIATE_TEST_SUITE_P(Configs, Modes, ::testing::ValuesIn(dmvr::config_names()),
                         [](const auto& info) { return info.param; });

// Whole images: a sphere whose only opaque interval is one density value renders as a visible
// shell in both models (the segment between samples catches it; a table with that single entry
// opaque misses most of it), and modulation by gradient magnitude renders close to float.
struct Images : ::testing::Test {
  const dmvr::Volume sphere = dmvr::make_sphere({48, 48, 48}, 8);
  dmvr::Scene scene() const {
    dmvr::Scene s;
    s.camera.width = s.camera.height = 48;
    s.shading.enabled = true;
    s.step = 0.5;
    return s;
  }
  dmvr::RenderResult fixed(const dmvr::Scene& s) const {
    const dmvr::FixedVolume xv =
        dmvr::prepare_fixed_volume(sphere, s.volume.gradient, dmvr::kDefaultFormats);
    return dmvr::FixedRenderer(s, sphere, xv, dmvr::kDefaultFormats).render({}, 1);
  }
  dmvr::RenderResult floating(const dmvr::Scene& s) const {
    const dmvr::FloatVolume fv = dmvr::prepare_float_volume(sphere, s.volume.gradient);
    return dmvr::FloatRenderer(s, fv).render({}, 1);
  }
  static int lit(const dmvr::Image& im) {
    int n = 0;
    for (std::size_t i = 0; i < im.rgb.size(); i += 3) n += im.rgb[i] > 20;
    return n;
  }
};

TEST_F(Images, FixedClassificationIntervalShellIsVisible) {
  dmvr::Scene shell = scene();
  shell.intervals = {{128, 128, {1, 1, 1, 1}}};
  dmvr::Scene table = scene();
  table.transfer_function = {{127, {1, 1, 1, 0}}, {128, {1, 1, 1, 1}}, {129, {1, 1, 1, 0}}};
  const dmvr::RenderResult fx = fixed(shell), fl = floating(shell), tb = fixed(table);
  const int covered = lit(fl.image);
  EXPECT_GT(covered, 48 * 48 / 4);
  EXPECT_GT(lit(fx.image), covered * 9 / 10);
  EXPECT_LT(lit(tb.image), covered / 2) << "the single table entry should miss most of the shell";
  const dmvr::ImageDifference d = dmvr::compare_images(fx.image, fl.image);
  std::printf("interval shell: fixed vs float %.2f dB, lit %d / %d / table %d\n", d.psnr_db,
              lit(fx.image), covered, lit(tb.image));
  EXPECT_GT(d.psnr_db, 25.0);
}

TEST_F(Images, FixedClassificationGradientModulationCloseToFloat) {
  dmvr::Scene plain = scene();
  plain.transfer_function = {{0, {0, 0, 0, 0}}, {255, {1, 0.8, 0.6, 0.5}}};
  dmvr::Scene modulated = plain;
  modulated.gradient_modulation = dmvr::GradientModulation{10, 60};
  const dmvr::RenderResult fx = fixed(modulated), fl = floating(modulated);
  const dmvr::ImageDifference d = dmvr::compare_images(fx.image, fl.image);
  const dmvr::ImageDifference effect = dmvr::compare_images(fl.image, floating(plain).image);
  std::printf("gradient modulation: fixed vs float %.2f dB (modulation itself: %.2f dB)\n",
              d.psnr_db, effect.psnr_db);
  EXPECT_LT(effect.psnr_db, 30.0) << "the modulation should change the image";
  EXPECT_GT(d.psnr_db, 40.0);
}

}  // namespace
