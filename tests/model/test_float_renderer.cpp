// The float renderer against closed forms and at the geometric extremes (issue 2, item 7).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "dmvr/float_renderer.h"
#include "dmvr/metrics.h"
#include "dmvr/synthetic.h"

namespace {

using dmvr::FloatRenderer;
using dmvr::Scene;

Scene parallel_scene(double az, double el, int w, int h) {
  Scene s;
  s.camera.projection = dmvr::Projection::parallel;
  s.camera.azimuth_deg = az;
  s.camera.elevation_deg = el;
  s.camera.width = w;
  s.camera.height = h;
  return s;
}

Scene flat_tf(Scene s, double alpha, glm::dvec3 colour = {0.8, 0.6, 0.4}) {
  s.transfer_function = {{0, {colour.x, colour.y, colour.z, alpha}},
                         {65535, {colour.x, colour.y, colour.z, alpha}}};
  return s;
}

// Samples k·step along the ray that lie in the box, counted independently of clip_ray.
int64_t lattice_count(const dmvr::Ray& ray, const dmvr::Volume& v, double step, int64_t kmax) {
  int64_t n = 0;
  for (int64_t k = 0; k <= kmax; ++k) {
    const glm::dvec3 p = (ray.origin + double(k) * step * ray.direction) / v.spacing;
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside = inside && p[a] >= -1e-9 && p[a] <= v.dims[a] - 1 + 1e-9;
    n += inside;
  }
  return n;
}

double composite_opacity(double alpha, double step, int64_t samples) {
  return 1.0 - std::pow(1.0 - alpha, step * samples);
}

TEST(FloatRenderer, OpacityThroughAConstantVolume) {
  const dmvr::Volume v = dmvr::make_constant({20, 16, 12}, 8, 100);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
  for (double step : {0.25, 0.5, 1.0, 1.7}) {
    for (auto [az, el] : {std::pair{0.0, 0.0}, {37.0, 21.0}, {-120.0, -50.0}}) {
      Scene s = flat_tf(parallel_scene(az, el, 9, 7), 0.05);
      s.step = step;
      const FloatRenderer r(s, fv);
      for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x) {
          const dmvr::Ray ray = r.view().pixel_ray(x, y);
          const int64_t n = lattice_count(ray, v, step, 400);
          const dmvr::RayResult res = r.cast(x, y);
          ASSERT_EQ(res.samples, n) << "step " << step << " pixel " << x << "," << y;
          const double a = composite_opacity(0.05, step, n);
          EXPECT_NEAR(res.rgba[3], a, 1e-12);
          EXPECT_NEAR(res.rgba[0], 0.8 * a, 1e-12);
          EXPECT_NEAR(res.rgba[2], 0.4 * a, 1e-12);
        }
    }
  }
}

TEST(FloatRenderer, RaysAlongEachAxisCrossTheWholeBox) {
  const glm::ivec3 dims{9, 13, 17};
  const dmvr::Volume v = dmvr::make_constant(dims, 8, 7);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
  // Looking along -z, -x, +z, +x, and along -y / +y through explicit eye and up.
  struct Axis {
    Scene scene;
    int length;  // voxels along the ray: n - 1
  };
  std::vector<Axis> axes = {{parallel_scene(0, 0, 5, 5), dims.z - 1},
                            {parallel_scene(90, 0, 5, 5), dims.x - 1},
                            {parallel_scene(180, 0, 5, 5), dims.z - 1},
                            {parallel_scene(-90, 0, 5, 5), dims.x - 1}};
  for (double sign : {1.0, -1.0}) {
    Scene s = parallel_scene(0, 0, 5, 5);
    s.camera.has_orbit = false;
    s.camera.target = {4, 6, 8};
    s.camera.eye = {4, 6 + sign * 50, 8};
    s.camera.up = {0, 0, 1};
    axes.push_back({s, dims.y - 1});
  }
  for (Axis& axis : axes) {
    Scene s = flat_tf(axis.scene, 0.1);
    s.step = 1.0;
    const FloatRenderer r(s, fv);
    EXPECT_EQ(glm::length(glm::abs(r.view().forward)), 1.0);
    // Through the box centre. The lattice starts on the origin plane, not on a voxel plane, so
    // the n - 1 voxels along the axis hold n - 1 or n samples.
    const dmvr::RayResult centre = r.cast(2, 2);
    const int64_t n = lattice_count(r.view().pixel_ray(2, 2), v, 1.0, 400);
    EXPECT_TRUE(n == axis.length || n == axis.length + 1) << n;
    EXPECT_EQ(centre.samples, n);
    EXPECT_NEAR(centre.rgba[3], composite_opacity(0.1, 1.0, n), 1e-12);
  }
}

TEST(FloatRenderer, ClippingOfRaysParallelToFacesAndAlongEdges) {
  const dmvr::Volume v = dmvr::make_constant({11, 11, 11}, 8, 1);
  auto count = [&](glm::dvec3 o, glm::dvec3 d) { return dmvr::clip_ray({o, d}, v, 1.0).count(); };
  // In the face planes x = 0 and x = 10 (closed box): inside.
  EXPECT_EQ(count({0, 5, -10}, {0, 0, 1}), 11);
  EXPECT_EQ(count({10, 5, -10}, {0, 0, 1}), 11);
  // Just outside a face: a miss, not a division by zero.
  EXPECT_EQ(count({-1e-9, 5, -10}, {0, 0, 1}), 0);
  EXPECT_EQ(count({10 + 1e-9, 5, -10}, {0, 0, 1}), 0);
  // Along the edges x = y = 0 and x = 10, y = 10.
  EXPECT_EQ(count({0, 0, -3}, {0, 0, 1}), 11);
  EXPECT_EQ(count({10, 10, 20}, {0, 0, -1}), 11);
  // Grazing the edge diagonally: the ray touches the box in the single point (0, 0, 5).
  const glm::dvec3 d = glm::normalize(glm::dvec3(1, -1, 0));
  const dmvr::SampleRange touch = dmvr::clip_ray({glm::dvec3(-2, 2, 5), d}, v, std::sqrt(2.0));
  EXPECT_EQ(touch.count(), 1);
  EXPECT_EQ(touch.first, 2);
  // Pointing away, and behind the origin plane: nothing (t >= 0 only).
  EXPECT_EQ(count({5, 5, 20}, {0, 0, 1}), 0);
}

TEST(FloatRenderer, CameraInsideTheVolumeStartsAtTheEye) {
  const dmvr::Volume v = dmvr::make_constant({33, 33, 33}, 8, 50);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
  Scene s = flat_tf(Scene{}, 0.02);
  s.camera.has_orbit = false;
  s.camera.eye = {16, 16, 16};
  s.camera.target = {16, 16, 0};
  s.camera.width = s.camera.height = 3;
  s.step = 1.0;
  const FloatRenderer r(s, fv);
  EXPECT_EQ(r.view().origin_distance, 0.0);
  const dmvr::Ray centre = r.view().pixel_ray(1, 1);
  EXPECT_EQ(centre.origin, glm::dvec3(16, 16, 16));
  const dmvr::RayResult res = r.cast(1, 1);
  EXPECT_EQ(res.samples, 17);  // z = 16, 15, ..., 0: only t >= 0
  EXPECT_NEAR(res.rgba[3], composite_opacity(0.02, 1.0, 17), 1e-12);
}

TEST(FloatRenderer, FarPerspectiveEyeConvergesToParallel) {
  const dmvr::Volume v = dmvr::make_sphere({32, 32, 32}, 8);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
  Scene par = parallel_scene(30, 20, 48, 48);
  par.transfer_function = {{0, {0, 0, 0, 0}}, {255, {1, 0.8, 0.6, 0.3}}};
  const dmvr::Image reference = FloatRenderer(par, fv).render({}, 1).image;
  double last_psnr = 0.0;
  for (double distance : {10.0, 100.0, 10000.0}) {
    Scene per = par;
    per.camera.projection = dmvr::Projection::perspective;
    per.camera.distance = distance;
    // Half-height r at the box centre, as the parallel view has.
    per.camera.fov_deg = 2.0 * std::atan(1.0 / distance) * 180.0 / M_PI;
    const auto d = dmvr::compare_images(FloatRenderer(per, fv).render({}, 1).image, reference);
    EXPECT_GT(d.psnr_db, last_psnr) << "distance " << distance;
    last_psnr = d.psnr_db;
  }
  EXPECT_GT(last_psnr, 50.0);
}

TEST(FloatRenderer, SingleVoxelAndLineVolumes) {
  // 1x1x1: the box is the point 0 and r is half a spacing; the centre ray meets it at t = r.
  const dmvr::Volume point = dmvr::make_constant({1, 1, 1}, 8, 200);
  const dmvr::FloatVolume fp = dmvr::prepare_float_volume(point, dmvr::GradientFilter::central);
  Scene s = flat_tf(parallel_scene(0, 0, 1, 1), 0.3);
  const dmvr::RayResult one = FloatRenderer(s, fp).cast(0, 0);
  EXPECT_EQ(one.samples, 1);
  EXPECT_NEAR(one.rgba[3], composite_opacity(0.3, 0.5, 1), 1e-12);
  // 1xNx1 seen along z: every row's ray crosses the line in one sample.
  const dmvr::Volume line = dmvr::make_constant({1, 9, 1}, 8, 200);
  const dmvr::FloatVolume fl = dmvr::prepare_float_volume(line, dmvr::GradientFilter::sobel);
  Scene sl = flat_tf(parallel_scene(0, 0, 1, 8), 0.3);
  const FloatRenderer rl(sl, fl);
  for (int y = 0; y < 8; ++y) EXPECT_EQ(rl.cast(0, y).samples, 1) << y;
  // Seen from an angle, it renders without fault (most rays miss the line).
  Scene oblique = flat_tf(parallel_scene(33, 12, 16, 16), 0.3);
  const dmvr::RenderResult res = FloatRenderer(oblique, fl).render({}, 1);
  EXPECT_EQ(res.stats.rays, 256u);
}

TEST(FloatRenderer, AllZeroAllMaximumOpaqueAndTransparent) {
  const dmvr::Volume zero = dmvr::make_constant({8, 8, 8}, 16, 0);
  const dmvr::Volume full = dmvr::make_constant({8, 8, 8}, 16, 65535);
  const dmvr::FloatVolume fz = dmvr::prepare_float_volume(zero, dmvr::GradientFilter::central);
  const dmvr::FloatVolume ff = dmvr::prepare_float_volume(full, dmvr::GradientFilter::central);
  Scene s = parallel_scene(0, 0, 4, 4);
  s.transfer_function = {{0, {0, 0, 0, 0}}, {65535, {1, 1, 1, 1}}};
  s.early_ray_termination = 0.95;
  // The box covers the central 2x2 pixels of the 4x4 image (half-height r = 6.06).
  const FloatRenderer r(s, fz);
  uint64_t lattice = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) lattice += lattice_count(r.view().pixel_ray(x, y), zero, 0.5, 100);
  auto covered = [](int x, int y) { return x >= 1 && x <= 2 && y >= 1 && y <= 2; };
  // All zero under a ramp: transparent, every lattice sample composited, none terminated.
  const dmvr::RenderResult rz = r.render({}, 1);
  for (uint8_t c : rz.image.rgb) EXPECT_EQ(c, 0);
  EXPECT_EQ(rz.stats.terminated_rays, 0u);
  EXPECT_EQ(rz.stats.samples, lattice);
  EXPECT_GE(lattice, 4u * 14u);
  // All maximum: opaque white, every ray that meets the box stops at its first sample.
  const dmvr::RenderResult rf = FloatRenderer(s, ff).render({}, 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(rf.image.pixel(x, y)[1], covered(x, y) ? 255 : 0);
  EXPECT_EQ(rf.stats.samples, 4u);
  EXPECT_EQ(rf.stats.terminated_rays, 4u);
}

TEST(FloatRenderer, ZeroGradientGivesAmbientOnly) {
  const dmvr::Volume v = dmvr::make_constant({10, 10, 10}, 8, 128);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
  Scene s = flat_tf(parallel_scene(20, 10, 3, 3), 0.2, {1.0, 0.5, 0.25});
  s.shading.enabled = true;
  s.shading.ambient = 0.4;
  s.shading.specular = 0.9;
  const FloatRenderer r(s, fv);
  const dmvr::RayResult res = r.cast(1, 1);
  EXPECT_NEAR(res.rgba[0], 0.4 * res.rgba[3], 1e-12);
  EXPECT_NEAR(res.rgba[1], 0.2 * res.rgba[3], 1e-12);
}

TEST(FloatRenderer, LightingMatchesPhongAndTheTableIsClose) {
  dmvr::Lighting l;
  l.spec.ambient = 0.1;
  l.spec.diffuse = 0.6;
  l.spec.specular = 0.3;
  l.spec.shininess = 20;
  l.spec.gradient_threshold = 0.5;
  l.specular_table = dmvr::specular_table(20.0, 8);
  ASSERT_EQ(l.specular_table.size(), 257u);
  EXPECT_EQ(l.specular_table[128], std::pow(0.5, 20.0));
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  double worst_table_error = 0;
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 g{n(rng) * 10, n(rng) * 10, n(rng) * 10};
    const glm::dvec3 light = glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
    const glm::dvec3 view = glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
    const glm::dvec3 colour{0.5, 0.7, 0.9};
    const glm::dvec3 normal = -glm::normalize(g);
    const glm::dvec3 half = glm::normalize(light + view);
    const double diff = std::max(0.0, glm::dot(normal, light));
    const double spec = std::pow(std::max(0.0, glm::dot(normal, half)), 20.0);
    l.analytic_specular = true;
    const glm::dvec3 exact = l.shade(colour, g, light, view);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(exact[c], std::min(1.0, colour[c] * (0.1 + 0.6 * diff) + 0.3 * spec), 1e-12);
    l.analytic_specular = false;
    const glm::dvec3 table = l.shade(colour, g, light, view);
    worst_table_error = std::max(worst_table_error, glm::length(table - exact));
  }
  // Linear interpolation of x^20 on 257 entries (h = 1/256): error below n(n-1)/8·h² ≈ 7.3e-4,
  // times ks.
  EXPECT_LT(worst_table_error, 0.3 * 7.3e-4 * std::sqrt(3.0));
  // Below the threshold: ambient only.
  l.analytic_specular = true;
  EXPECT_EQ(l.shade({1, 1, 1}, {0.3, 0, 0}, {1, 0, 0}, {1, 0, 0}), glm::dvec3(0.1));
}

TEST(FloatRenderer, MipShowsTheLargestDensity) {
  dmvr::Volume v = dmvr::make_constant({8, 8, 8}, 8, 10);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) v.voxels[v.index(x, y, 4)] = v.voxels[v.index(x, y, 5)] = 250;
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
  Scene s = parallel_scene(0, 0, 1, 1);
  s.mode = dmvr::RenderMode::mip;
  s.step = 1.0;
  s.transfer_function = {{0, {0, 0, 0, 0}}, {255, {1, 0.5, 0.25, 1}}};
  const FloatRenderer r(s, fv);
  // Unit steps along z always put one sample in the slab 4 <= z <= 5, where the density is 250.
  const dmvr::RayResult res = r.cast(0, 0);
  EXPECT_EQ(res.samples, lattice_count(r.view().pixel_ray(0, 0), v, 1.0, 100));
  const double a = 250.0 / 255.0;
  EXPECT_NEAR(res.rgba[3], a, 1e-12);
  EXPECT_NEAR(res.rgba[0], a * a, 1e-12);
  EXPECT_NEAR(res.rgba[1], 0.5 * a * a, 1e-12);
}

TEST(FloatRenderer, SphereSilhouetteRadius) {
  const glm::ivec3 dims{64, 64, 64};
  const dmvr::Volume v = dmvr::make_sphere(dims, 8);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
  for (auto [az, el] : {std::pair{0.0, 0.0}, {45.0, 30.0}, {-70.0, -15.0}}) {
    Scene s = parallel_scene(az, el, 255, 255);
    s.transfer_function = {{0, {1, 1, 1, 0}}, {127, {1, 1, 1, 0}}, {128, {1, 1, 1, 1}}};
    const FloatRenderer r(s, fv);
    // Pixels whose ray reaches density 128 form a disc of the sphere's radius (the half-way
    // point of its edge ramp); area = pi R^2 in pixel units.
    int covered = 0;
    for (int y = 0; y < 255; ++y)
      for (int x = 0; x < 255; ++x) covered += r.cast(x, y).rgba[3] > 0.5;
    const double pixel = 2.0 * r.view().half_height / 255.0;
    const double radius = std::sqrt(covered / M_PI) * pixel;
    EXPECT_NEAR(radius, dmvr::sphere_radius(dims), 0.5) << az << "," << el;
  }
}

// Trilinear reconstruction of Marschner-Lobb converges at second order in the grid spacing;
// the interpolated central-difference gradient converges too.
TEST(FloatRenderer, MarschnerLobbReconstructionConverges) {
  std::mt19937 rng(2001);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  std::vector<glm::dvec3> points(2000);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  double value_error[2], gradient_error[2];
  const int sizes[2] = {81, 161};
  for (int i = 0; i < 2; ++i) {
    const glm::ivec3 dims(sizes[i]);
    const dmvr::Volume v = dmvr::make_marschner_lobb(dims, 16);
    const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::central);
    const double scale = v.max_stored();
    const double per_voxel = 2.0 / (sizes[i] - 1);  // unit-cube length of one voxel
    double ve = 0, ge = 0;
    for (const auto& p : points) {
      const glm::dvec3 voxel = (p + 1.0) / per_voxel;
      ve = std::max(ve, std::abs(dmvr::sample_density(fv, voxel) / scale - dmvr::marschner_lobb(p)));
      const glm::dvec3 g = dmvr::sample_gradient(fv, voxel) / (scale * per_voxel);
      ge = std::max(ge, glm::length(g - dmvr::marschner_lobb_gradient(p)));
    }
    value_error[i] = ve;
    gradient_error[i] = ge;
  }
  EXPECT_LT(value_error[1], 0.02);
  EXPECT_LT(value_error[1], 0.35 * value_error[0]);
  EXPECT_LT(gradient_error[1], 0.6 * gradient_error[0]);
  std::printf("ML max value error 81^3 %.4g 161^3 %.4g; gradient %.4g %.4g\n", value_error[0],
              value_error[1], gradient_error[0], gradient_error[1]);
}

TEST(FloatRenderer, ImagesDoNotDependOnTheThreadCount) {
  const dmvr::Volume v = dmvr::make_phantom({40, 40, 40}, 8);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(v, dmvr::GradientFilter::sobel);
  Scene s;
  s.camera.width = s.camera.height = 40;
  s.shading.enabled = true;
  const FloatRenderer r(s, fv);
  const dmvr::RenderResult a = r.render({}, 1), b = r.render({}, 3);
  EXPECT_EQ(a.image.rgb, b.image.rgb);
  EXPECT_EQ(a.stats.samples, b.stats.samples);
}

}  // namespace
