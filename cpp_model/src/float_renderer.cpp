#include "dmvr/float_renderer.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "dmvr/fixed/host_setup.h"
#include "dmvr/gradient.h"

namespace dmvr {

FloatVolume prepare_float_volume(const Volume& volume, GradientFilter filter) {
  return {&volume, voxel_gradients(volume, filter)};
}

SampleRange clip_ray(const Ray& ray, const Volume& volume, double step) {
  double t_near = 0.0;  // samples before the origin plane do not exist
  double t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a] / volume.spacing[a];
    const double d = ray.direction[a] / volume.spacing[a];
    const double hi = volume.dims[a] - 1;
    if (d == 0.0) {
      if (o < 0.0 || o > hi) return {};
      continue;
    }
    double t0 = (0.0 - o) / d, t1 = (hi - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far) return {};
  return {static_cast<int64_t>(std::ceil(t_near / step)),
          static_cast<int64_t>(std::floor(t_far / step))};
}

namespace {

// Base voxel and fraction per axis, the upper neighbour clamped to n-1 (DESIGN §2.1).
struct Trilinear {
  glm::ivec3 lo, hi;
  glm::dvec3 w;
};

Trilinear locate(const Volume& v, glm::dvec3 p) {
  Trilinear t;
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(p[a], 0.0, double(v.dims[a] - 1));
    const double base = std::floor(x);
    t.lo[a] = static_cast<int>(base);
    t.hi[a] = std::min(t.lo[a] + 1, v.dims[a] - 1);
    t.w[a] = x - base;
  }
  return t;
}

template <typename T, typename Fetch>
T interpolate(const Trilinear& t, Fetch fetch) {
  auto lerp = [](T a, T b, double w) { return a + w * (b - a); };
  const T c00 = lerp(fetch(t.lo.x, t.lo.y, t.lo.z), fetch(t.hi.x, t.lo.y, t.lo.z), t.w.x);
  const T c10 = lerp(fetch(t.lo.x, t.hi.y, t.lo.z), fetch(t.hi.x, t.hi.y, t.lo.z), t.w.x);
  const T c01 = lerp(fetch(t.lo.x, t.lo.y, t.hi.z), fetch(t.hi.x, t.lo.y, t.hi.z), t.w.x);
  const T c11 = lerp(fetch(t.lo.x, t.hi.y, t.hi.z), fetch(t.hi.x, t.hi.y, t.hi.z), t.w.x);
  return lerp(lerp(c00, c10, t.w.y), lerp(c01, c11, t.w.y), t.w.z);
}

}  // namespace

double sample_density(const FloatVolume& fv, glm::dvec3 voxel_pos) {
  const Volume& v = *fv.volume;
  return interpolate<double>(locate(v, voxel_pos),
                             [&](int x, int y, int z) { return double(v.at(x, y, z)); });
}

glm::dvec3 sample_gradient(const FloatVolume& fv, glm::dvec3 voxel_pos) {
  const Volume& v = *fv.volume;
  return interpolate<glm::dvec3>(locate(v, voxel_pos), [&](int x, int y, int z) {
    return fv.gradients[v.index(x, y, z)];
  });
}

double Lighting::specular_power(double n_dot_h) const {
  if (analytic_specular) return std::pow(n_dot_h, spec.shininess);
  const double x = n_dot_h * (specular_table.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), specular_table.size() - 2);
  return specular_table[i] + (x - i) * (specular_table[i + 1] - specular_table[i]);
}

glm::dvec3 Lighting::shade(glm::dvec3 colour, glm::dvec3 gradient, glm::dvec3 light,
                           glm::dvec3 view) const {
  const double magnitude = glm::length(gradient);
  if (magnitude == 0.0 || magnitude < spec.gradient_threshold) return colour * spec.ambient;
  if (map) {
    const ReflectanceMap::Factors f = map->lookup(gradient);
    return glm::min(colour * f.diffuse + f.specular, glm::dvec3(1.0));
  }
  const glm::dvec3 normal = -gradient / magnitude;
  const double diffuse = std::max(0.0, glm::dot(normal, light));
  double specular = 0.0;
  const glm::dvec3 half = light + view;
  if (const double h = glm::length(half); h > 0.0) {
    const double n_dot_h = glm::dot(normal, half / h);
    if (n_dot_h > 0.0) specular = specular_power(std::min(n_dot_h, 1.0));
  }
  return glm::min(colour * (spec.ambient + spec.diffuse * diffuse) + spec.specular * specular,
                  glm::dvec3(1.0));
}

std::vector<double> specular_table(double shininess, int index_bits) {
  std::vector<double> table((std::size_t{1} << index_bits) + 1);
  for (std::size_t i = 0; i < table.size(); ++i)
    table[i] = std::pow(std::ldexp(double(i), -index_bits), shininess);
  return table;
}

FloatRenderer::FloatRenderer(const Scene& scene, const FloatVolume& fv, const Formats& hardware)
    : scene_(scene),
      fv_(fv),
      view_(make_view(scene.camera, *fv.volume)),
      tf_(scene.transfer_function, fv.volume->max_stored()),
      table_(tf_, hardware.density_bits, density_range(*fv.volume), scene.step,
             scene.mode == RenderMode::mip),
      interpolate_table_(hardware.tf_frac_bits > 0) {
  const Volume& v = *fv.volume;
  step_world_ = scene.step * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
  lighting_.spec = scene.shading;
  lighting_.analytic_specular = scene.exact.analytic_specular;
  lighting_.specular_table = specular_table(scene.shading.shininess, hardware.spec_index_bits);
  light_dir_ = scene.shading.light_dir ? glm::normalize(*scene.shading.light_dir) : glm::dvec3(0);
  if (scene.hardware.reflectance_map && !scene.exact.lighting) {
    const glm::dvec3 view = -view_.forward;
    lighting_.map.emplace(scene.shading, scene.shading.light_dir ? light_dir_ : view, view,
                          hardware.refl_face_bits);
  }
}

Rgba FloatRenderer::classify(double density, double previous) const {
  const bool mip = scene_.mode == RenderMode::mip;
  if (!scene_.intervals.empty())
    return classify_intervals(scene_.intervals, std::min(density, previous),
                              std::max(density, previous), scene_.step, mip);
  if (!scene_.exact.transfer_function) return table_.lookup(table_.position(density), interpolate_table_);
  Rgba c = tf_(density);
  if (!mip) c[3] = correct_opacity(c[3], scene_.step);
  return c;
}

RayResult FloatRenderer::cast(int px, int py) const {
  RayResult r;
  const Ray ray = view_.pixel_ray(px, py);
  const SampleRange range = clip_ray(ray, *fv_.volume, step_world_);
  const glm::dvec3 inv_spacing = 1.0 / fv_.volume->spacing;
  auto voxel_pos = [&](int64_t k) {
    return (ray.origin + (double(k) * step_world_) * ray.direction) * inv_spacing;
  };

  if (scene_.mode == RenderMode::mip) {
    if (range.count() == 0) return r;
    double largest = -1.0;
    for (int64_t k = range.first; k <= range.last; ++k)
      largest = std::max(largest, sample_density(fv_, voxel_pos(k)));
    r.samples = range.count();
    const Rgba c = classify(largest, largest);
    for (int i = 0; i < 3; ++i) r.rgba[i] = c[i] * c[3];
    r.rgba[3] = c[3];
    return r;
  }

  const glm::dvec3 view_vec = scene_.exact.per_ray_view ? -ray.direction : -view_.forward;
  const glm::dvec3 light = scene_.shading.light_dir ? light_dir_ : view_vec;
  double acc[4] = {0, 0, 0, 0};
  double previous = 0.0;
  for (int64_t k = range.first; k <= range.last; ++k) {
    const glm::dvec3 p = voxel_pos(k);
    const double density = sample_density(fv_, p);
    const Rgba c = classify(density, k == range.first ? density : previous);
    previous = density;
    ++r.samples;
    double alpha = c[3];
    glm::dvec3 gradient{0.0};
    if (alpha > 0.0 && (scene_.shading.enabled || scene_.gradient_modulation)) {
      gradient = sample_gradient(fv_, p);
      alpha *= modulation(scene_.gradient_modulation, glm::length(gradient));
    }
    if (alpha > 0.0) {
      glm::dvec3 colour{c[0], c[1], c[2]};
      if (scene_.shading.enabled) colour = lighting_.shade(colour, gradient, light, view_vec);
      const double weight = (1.0 - acc[3]) * alpha;
      for (int i = 0; i < 3; ++i) acc[i] += weight * colour[i];
      acc[3] += weight;
    }
    if (acc[3] >= scene_.early_ray_termination) {
      r.terminated = k < range.last;
      break;
    }
  }
  std::copy(acc, acc + 4, r.rgba);
  return r;
}

uint8_t to_pixel(double c) {
  return static_cast<uint8_t>(std::lround(255.0 * std::clamp(c, 0.0, 1.0)));
}

RenderResult FloatRenderer::render(const Progress& progress, unsigned threads) const {
  return render_frame(view_.width, view_.height, threads, progress, [this](int x, int y) {
    const RayResult r = cast(x, y);
    PixelResult p{.rgb = {to_pixel(r.rgba[0]), to_pixel(r.rgba[1]), to_pixel(r.rgba[2])},
                  .samples = static_cast<uint64_t>(r.samples),
                  .terminated = r.terminated};
    return p;
  });
}

}  // namespace dmvr
