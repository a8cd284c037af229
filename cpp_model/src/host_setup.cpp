#include "dmvr/fixed/host_setup.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <glm/geometric.hpp>

#include "dmvr/error.h"
#include "dmvr/float_renderer.h"
#include "dmvr/fixed/voxel_word.h"
#include "dmvr/gradient.h"
#include "dmvr/reflectance_map.h"
#include "dmvr/fixed_ops.h"
#include "dmvr/transfer_function.h"
#include "dmvr/view.h"

namespace dmvr {
namespace {

int bit_length(uint64_t v) {
  int n = 0;
  for (; v != 0; v >>= 1) ++n;
  return n;
}

int64_t to_fixed(double v, int frac) { return std::llround(std::ldexp(v, frac)); }

Vec3i to_fixed(glm::dvec3 v, int frac) {
  return {to_fixed(v.x, frac), to_fixed(v.y, frac), to_fixed(v.z, frac)};
}

}  // namespace

int64_t density_range(const Volume& volume) {
  const uint16_t vmax = *std::max_element(volume.voxels.begin(), volume.voxels.end());
  return (int64_t{1} << std::max(1, bit_length(vmax))) - 1;
}

VoxelMapping voxel_mapping(const Volume& volume, const std::vector<glm::dvec3>& gradients,
                           const Formats& f) {
  VoxelMapping m;
  m.density_range = density_range(volume);
  double gmax = 0.0;
  for (const glm::dvec3& g : gradients)
    gmax = std::max({gmax, std::abs(g.x), std::abs(g.y), std::abs(g.z)});
  if (gmax > 0.0) {
    // The largest e with gmax · 2^e <= 2^(G-1) - 1.
    const double limit = std::ldexp(1.0, f.gradient_bits - 1) - 1.0;
    int e = static_cast<int>(std::floor(std::log2(limit / gmax)));
    while (std::ldexp(gmax, e + 1) <= limit) ++e;
    while (std::ldexp(gmax, e) > limit) --e;
    m.gradient_exponent = e;
  }
  return m;
}

std::vector<uint32_t> make_voxel_words(const Volume& volume,
                                       const std::vector<glm::dvec3>& gradients,
                                       const VoxelMapping& mapping, const Formats& f) {
  std::vector<uint32_t> words(volume.count());
  for (std::size_t i = 0; i < words.size(); ++i) {
    VoxelFields v;
    // round(v·(2^D - 1)/R_v), half up, in integers; v <= R_v keeps it within D bits.
    const int64_t entries = (int64_t{1} << f.density_bits) - 1, range = mapping.density_range;
    v.density = (2 * int64_t{volume.voxels[i]} * entries + range) / (2 * range);
    for (int a = 0; a < 3; ++a)
      v.gradient[a] = sat_s(std::llround(std::ldexp(gradients[i][a], mapping.gradient_exponent)),
                            f.gradient_bits);
    words[i] = pack_voxel(v, f);
  }
  return words;
}

std::vector<int64_t> make_rsqrt_seed(const Formats& f) {
  const int S = f.rsqrt_seed_bits, R = f.rsqrt_frac;
  std::vector<int64_t> seed(3u << (S - 2));
  for (std::size_t j = 0; j < seed.size(); ++j) {
    const double m = (double(j) + double(1 << (S - 2)) + 0.5) * std::ldexp(1.0, 2 - S);
    seed[j] = std::llround(std::ldexp(1.0, R) / std::sqrt(m));
  }
  return seed;
}

FrameRegisters make_frame_registers(const Scene& scene, const Volume& volume,
                                    const VoxelMapping& mapping, const Formats& f) {
  for (int a = 0; a < 3; ++a)
    if (volume.dims[a] > (1 << f.dim_bits))
      throw Error(volume.name + ": " + std::to_string(volume.dims[a]) +
                  " voxels along an axis exceed the configuration's dim_bits = " +
                  std::to_string(f.dim_bits));
  FrameRegisters r;
  r.formats = f;
  r.width = scene.camera.width;
  r.height = scene.camera.height;
  r.vol_dim = {volume.dims.x, volume.dims.y, volume.dims.z};

  const View view = make_view(scene.camera, volume);
  const glm::dvec3 per_px = (2.0 / view.width) * view.half_width * view.right;
  const glm::dvec3 per_py = (-2.0 / view.height) * view.half_height * view.up;
  const glm::dvec3 inv_spacing = 1.0 / volume.spacing;
  // Origins: pixel_ray() is affine in the pixel index; its derivatives, in voxel space.
  const Ray first = view.pixel_ray(0, 0);
  const double origin_scale =
      view.projection == Projection::perspective ? view.origin_distance : 1.0;
  r.org_00 = to_fixed(first.origin * inv_spacing, f.pos_frac);
  r.org_du = to_fixed(origin_scale * per_px * inv_spacing, f.pos_frac);
  r.org_dv = to_fixed(origin_scale * per_py * inv_spacing, f.pos_frac);
  // Directions: unnormalised, scaled so the largest component over the corners is 1.
  glm::dvec3 d00 = view.forward, du{0.0}, dv{0.0};
  if (view.projection == Projection::perspective) {
    d00 = view.forward + view.ndc(0, 0).x * view.half_width * view.right +
          view.ndc(0, 0).y * view.half_height * view.up;
    du = per_px;
    dv = per_py;
  }
  double largest = 0.0;
  for (int cy : {0, view.height - 1})
    for (int cx : {0, view.width - 1}) {
      const glm::dvec3 d = d00 + double(cx) * du + double(cy) * dv;
      largest = std::max({largest, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
    }
  r.dir_00 = to_fixed(d00 / largest, f.dir_frac);
  r.dir_du = to_fixed(du / largest, f.dir_frac);
  r.dir_dv = to_fixed(dv / largest, f.dir_frac);

  const double min_spacing = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  r.step_scale = to_fixed(scene.step * min_spacing * inv_spacing, f.pos_frac);
  r.ert = to_fixed(scene.early_ray_termination, f.accum_bits);
  r.mip = scene.mode == RenderMode::mip;

  r.shade = scene.shading.enabled;
  const glm::dvec3 view_vec = -view.forward;
  const glm::dvec3 light =
      scene.shading.light_dir ? glm::normalize(*scene.shading.light_dir) : view_vec;
  const glm::dvec3 half_sum = light + view_vec;
  const glm::dvec3 half = glm::length(half_sum) > 0 ? glm::normalize(half_sum) : glm::dvec3(0);
  r.light = to_fixed(light, f.normal_frac);
  r.half = to_fixed(half, f.normal_frac);
  r.ka = to_fixed(scene.shading.ambient, f.normal_frac);
  r.kd = to_fixed(scene.shading.diffuse, f.normal_frac);
  r.ks = to_fixed(scene.shading.specular, f.normal_frac);
  // The threshold in interpolated-gradient units (2^e per stored unit, W fraction bits),
  // squared and rounded up, so that |g| below the threshold stays below it.
  const double threshold = std::ldexp(scene.shading.gradient_threshold,
                                      mapping.gradient_exponent + f.weight_bits);
  r.grad_thresh2 = static_cast<int64_t>(std::min(std::ceil(threshold * threshold), 0x1p62));

  auto entry = [&](const Rgba& c) -> TfEntry {
    return {to_fixed(c[0], f.color_bits), to_fixed(c[1], f.color_bits),
            to_fixed(c[2], f.color_bits), to_fixed(c[3], f.alpha_bits)};
  };
  const TransferTable table(TransferFunction(scene.transfer_function, volume.max_stored()),
                            f.density_bits, mapping.density_range, scene.step, r.mip);
  for (const Rgba& c : table.entries()) r.tf.push_back(entry(c));

  // Interval bounds in interpolated-density units, saturated just above the largest density.
  r.intervals = !scene.intervals.empty();
  r.interval_count = static_cast<int>(scene.intervals.size());
  const double per_stored = std::ldexp(double((int64_t{1} << f.density_bits) - 1), f.weight_bits) /
                            double(mapping.density_range);
  const int64_t above_all = ((int64_t{1} << f.density_bits) - 1) * (int64_t{1} << f.weight_bits) + 1;
  for (std::size_t i = 0; i < scene.intervals.size(); ++i) {
    const ClassInterval& in = scene.intervals[i];
    r.interval[i].lo = std::min<int64_t>(above_all, std::llround(in.lo * per_stored));
    r.interval[i].hi = std::min<int64_t>(above_all, std::llround(in.hi * per_stored));
    r.interval[i].rgba = entry(classify_intervals({in}, in.lo, in.lo, scene.step, r.mip));
  }

  // Gradient-magnitude modulation: m = (|g| - LO)·GAIN·2^-SHIFT in u.NF, |g| in gradient units.
  if (scene.gradient_modulation) {
    const GradientModulation& gm = *scene.gradient_modulation;
    const int units = mapping.gradient_exponent + f.weight_bits;
    const int64_t beyond_all = int64_t{1} << (f.gradient_bits + f.weight_bits + 2);
    const double range = std::ldexp(gm.high - gm.low, units);
    r.gmod = true;
    r.gmod_lo = std::min<int64_t>(beyond_all, std::llround(std::ldexp(gm.low, units)));
    constexpr int64_t kGainLimit = int64_t{1} << 20;
    constexpr int kMaxShift = 40;
    auto gain = [&](int shift) -> int64_t {
      return std::llround(std::ldexp(1.0, f.normal_frac + shift) / range);
    };
    r.gmod_shift = kMaxShift;  // the largest shift whose gain fits 20 bits
    while (r.gmod_shift > 0 && gain(r.gmod_shift) >= kGainLimit) --r.gmod_shift;
    r.gmod_gain = std::min(kGainLimit - 1, gain(r.gmod_shift));
  }

  for (double s : specular_table(scene.shading.shininess, f.spec_index_bits))
    r.spec.push_back(to_fixed(s, f.normal_frac));
  r.refl_map = scene.hardware.reflectance_map;
  if (r.refl_map) {
    const ReflectanceMap map(scene.shading, light, view_vec, f.refl_face_bits);
    for (const ReflectanceMap::Factors& e : map.entries()) {
      r.refl_diffuse.push_back(to_fixed(e.diffuse, f.normal_frac));
      r.refl_specular.push_back(to_fixed(e.specular, f.normal_frac));
    }
  }
  r.rsqrt_seed = make_rsqrt_seed(f);
  if (scene.hardware.space_leaping)
    r.subcube_log2 = std::countr_zero(static_cast<unsigned>(scene.hardware.subcube_size));
  r.occupancy_zero = scene.hardware.occupancy_zero;
  return r;
}

FrameRegisters make_frame_registers(const Scene& scene, const Volume& volume, const Formats& f) {
  return make_frame_registers(
      scene, volume, voxel_mapping(volume, voxel_gradients(volume, scene.volume.gradient), f), f);
}

}  // namespace dmvr
