// The reflectance-map variant of the illumination (docs/interfaces.md §8.6) against the float
// model's lookup of the same map, with a stated bound, in every configuration; the host's map
// against direct Phong at its grid points; and whole images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/reflectance_map.h"
#include "dmvr/fixed_renderer.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/metrics.h"
#include "dmvr/reflectance_map.h"
#include "dmvr/synthetic.h"
#include "dmvr/view.h"

namespace {

class FixedReflectanceMap : public ::testing::TestWithParam<std::string> {
 protected:
  const dmvr::Formats f = dmvr::load_formats(dmvr::config_file(GetParam()));
  std::mt19937_64 rng{0x7e7a'0000 + std::hash<std::string>{}(GetParam())};
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
};

// Bound of each factor against the float lookup at the same gradient: the entries' and the
// blend's rounding (2^-NF in all), plus the position error of the face coordinates times the
// steepest change between neighbouring entries: each coordinate errs by the rsqrt's relative
// error (at most 32·2^-R, as in test_fixed_classification_modes.cpp) plus its rounding
// 2^-(NF+1), i.e. by δ = (32·2^-R + 2^-(NF+1))·2^(M-1) cells, on two axes.
TEST_P(FixedReflectanceMap, FactorsAgainstFloatLookup) {
  double worst = 0.0;
  const int M = f.refl_face_bits, NF = f.normal_frac;
  const double cells = (std::ldexp(32.0, -f.rsqrt_frac) + std::ldexp(1.0, -(NF + 1))) *
                       std::ldexp(1.0, M - 1);
  const int64_t gmax = (int64_t{1} << (f.gradient_bits - 1 + f.weight_bits)) - 1;
  for (int frame = 0; frame < 30; ++frame) {
    dmvr::Scene scene;
    scene.shading.enabled = true;
    scene.shading.ambient = real(0, 0.5);
    scene.shading.diffuse = real(0, 1);
    scene.shading.specular = real(0, 1);
    scene.shading.shininess = std::exp(real(0, std::log(200.0)));
    scene.shading.light_dir = glm::dvec3(real(-1, 1), real(-1, 1), real(-1, 1));
    scene.hardware.reflectance_map = true;
    const dmvr::FrameRegisters rg =
        dmvr::make_frame_registers(scene, dmvr::make_constant({2, 2, 2}, 8, 0), {}, f);
    ASSERT_TRUE(rg.refl_map);
    // The map the host builds: V = -forward of the scene's camera.
    const dmvr::View v = dmvr::make_view(scene.camera, dmvr::make_constant({2, 2, 2}, 8, 0));
    const dmvr::ReflectanceMap map(scene.shading, glm::normalize(*scene.shading.light_dir),
                                   -v.forward, M);
    ASSERT_EQ(rg.refl_diffuse.size(), map.entries().size());
    double step_d = 0.0, step_s = 0.0;  // steepest change between neighbouring entries
    const int side = (1 << M) + 1;
    for (int face = 0; face < 6; ++face)
      for (int j = 0; j < side; ++j)
        for (int i = 0; i + 1 < side; ++i)
          for (bool along_i : {true, false}) {
            const auto& e = map.entries();
            const std::size_t a = std::size_t((face * side + (along_i ? j : i)) * side +
                                              (along_i ? i : j));
            const std::size_t b = along_i ? a + 1 : a + std::size_t(side);
            step_d = std::max(step_d, std::abs(e[b].diffuse - e[a].diffuse));
            step_s = std::max(step_s, std::abs(e[b].specular - e[a].specular));
          }
    for (int i = 0; i < 500; ++i) {
      const double scale = std::exp(real(std::log(4.0), std::log(double(gmax))));
      glm::dvec3 dir(real(-1, 1), real(-1, 1), real(-1, 1));
      if (i % 10 == 0) dir[i % 3] = 0.0;  // on face edges and axes
      if (glm::length(dir) == 0.0) continue;
      dir = glm::normalize(dir);
      const int64_t g[3] = {std::llround(dir.x * scale), std::llround(dir.y * scale),
                            std::llround(dir.z * scale)};
      if (g[0] == 0 && g[1] == 0 && g[2] == 0) continue;
      const dmvr::MapFactors got = dmvr::reflectance_factors(g, rg);
      const dmvr::ReflectanceMap::Factors want =
          map.lookup(glm::dvec3(double(g[0]), double(g[1]), double(g[2])));
      const double bd = std::ldexp(1.0, -NF) + 2.0 * cells * step_d;
      const double bs = std::ldexp(1.0, -NF) + 2.0 * cells * step_s;
      const double ed = std::abs(std::ldexp(double(got.diffuse), -NF) - want.diffuse);
      const double es = std::abs(std::ldexp(double(got.specular), -NF) - want.specular);
      worst = std::max({worst, ed / bd, es / bs});
      ASSERT_LE(ed, bd + 1e-12) << "diffuse at g = " << g[0] << ", " << g[1] << ", " << g[2];
      ASSERT_LE(es, bs + 1e-12) << "specular at g = " << g[0] << ", " << g[1] << ", " << g[2];
    }
  }
  std::printf("%-8s reflectance map factors: worst error %.2f of the bound\n",
              GetParam().c_str(), worst);
}

INSTANTIATE_TEST_SUITE_P(Configs, FixedReflectanceMap, ::testing::ValuesIn(dmvr::config_names()),
                         [](const auto& info) { return info.param; });

// At a grid point the map is direct Phong of that normal; between them, bilinear.
TEST(ReflectanceMap, GridPointsAreDirectPhong) {
  dmvr::ShadingSpec s;
  s.enabled = true;
  const glm::dvec3 light = glm::normalize(glm::dvec3(0.3, 0.5, 1.0)), view{0, 0, 1};
  const dmvr::ReflectanceMap map(s, light, view, 3);
  const glm::dvec3 half = glm::normalize(light + view);
  for (const glm::dvec3 n : {glm::dvec3(0, 0, 1), glm::dvec3(1, 0.25, -0.5), glm::dvec3(-0.75, -1, 1)}) {
    const dmvr::ReflectanceMap::Factors got = map.lookup(-n);  // the map is indexed by -gradient
    const glm::dvec3 u = glm::normalize(n);
    EXPECT_NEAR(got.diffuse, s.ambient + s.diffuse * std::max(0.0, glm::dot(u, light)), 1e-12);
    EXPECT_NEAR(got.specular, s.specular * std::pow(std::max(0.0, glm::dot(u, half)), s.shininess),
                1e-12);
  }
}

TEST(FixedReflectanceMapImages, CloseToFloatAndToDirectPhong) {
  const dmvr::Volume sphere = dmvr::make_sphere({48, 48, 48}, 8);
  dmvr::Scene s;
  s.camera.width = s.camera.height = 64;
  s.shading.enabled = true;
  s.shading.light_dir = glm::dvec3(0.3, 0.5, 1.0);
  s.transfer_function = {{0, {0, 0, 0, 0}}, {255, {1, 0.8, 0.6, 0.6}}};
  s.hardware.reflectance_map = true;
  const dmvr::FixedVolume xv = dmvr::prepare_fixed_volume(sphere, s.volume.gradient, dmvr::kDefaultFormats);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(sphere, s.volume.gradient);
  const dmvr::Image fixed = dmvr::FixedRenderer(s, sphere, xv, dmvr::kDefaultFormats).render({}, 1).image;
  const dmvr::Image mapped = dmvr::FloatRenderer(s, fv).render({}, 1).image;
  dmvr::Scene direct = s;
  direct.exact.lighting = true;
  const dmvr::Image phong = dmvr::FloatRenderer(direct, fv).render({}, 1).image;
  const double arithmetic = dmvr::compare_images(fixed, mapped).psnr_db;
  const double map_error = dmvr::compare_images(mapped, phong).psnr_db;
  std::printf("reflectance map: fixed vs float %.2f dB, map vs direct Phong %.2f dB\n", arithmetic,
              map_error);
  EXPECT_GT(arithmetic, 45.0);
  EXPECT_GT(map_error, 35.0);
  EXPECT_LT(map_error, 200.0) << "the map should differ from direct Phong somewhere";
}

}  // namespace
