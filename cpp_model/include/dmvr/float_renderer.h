// The `float` model: the hardware's algorithm (DESIGN §2.1-§2.2) in double precision, the
// accuracy reference of the fixed model. Same lattice, same clamped neighbours, same trilinear
// interpolation of density and of per-voxel gradients, same lighting, same tables (their sizes
// from the configuration's Formats); the scene's `exact` switches replace what the hardware
// approximates (constant view vector, table specular power, table transfer function,
// reflectance map).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "dmvr/formats.h"
#include "dmvr/image.h"
#include "dmvr/reflectance_map.h"
#include "dmvr/render_frame.h"
#include "dmvr/scene.h"
#include "dmvr/transfer_function.h"
#include "dmvr/view.h"
#include "dmvr/volume.h"

namespace dmvr {

// The volume as the float model reads it: stored values plus precomputed gradients.
struct FloatVolume {
  const Volume* volume = nullptr;
  std::vector<glm::dvec3> gradients;
};
FloatVolume prepare_float_volume(const Volume& volume, GradientFilter filter);

// Lattice indices k of the samples p = origin + k·step·direction inside the closed box
// [0, n-1] (voxel index space); empty when first > last.
struct SampleRange {
  int64_t first = 0, last = -1;
  int64_t count() const { return last >= first ? last - first + 1 : 0; }
};
// step in world units. A zero direction component keeps the ray if it lies inside that slab.
SampleRange clip_ray(const Ray& ray, const Volume& volume, double step);

// Trilinear interpolation at a voxel-space position (clamped to the box).
double sample_density(const FloatVolume& fv, glm::dvec3 voxel_pos);
glm::dvec3 sample_gradient(const FloatVolume& fv, glm::dvec3 voxel_pos);

// Phong lighting of DESIGN §2.2: c = c_tf·(ka + kd·max(0, N·L)) + ks·max(0, N·H)^n, clamped,
// N = -g/|g|; only ambient below the gradient threshold. With a reflectance map, its bilinear
// lookup gives the two factors instead.
struct Lighting {
  ShadingSpec spec;
  bool analytic_specular = false;
  std::vector<double> specular_table;  // x^n at x = i/(size-1), linearly interpolated
  std::optional<ReflectanceMap> map;
  double specular_power(double n_dot_h) const;
  glm::dvec3 shade(glm::dvec3 colour, glm::dvec3 gradient, glm::dvec3 light,
                   glm::dvec3 view) const;
};
// The specular power table of docs/interfaces.md §8.6: x^shininess at x = i/2^index_bits, for
// i = 0..2^index_bits.
std::vector<double> specular_table(double shininess, int index_bits);

struct RayResult {
  double rgba[4] = {0, 0, 0, 0};  // premultiplied colour and accumulated opacity
  int64_t samples = 0;            // composited (every lattice sample for MIP)
  bool terminated = false;        // stopped by early ray termination before its last sample
};

class FloatRenderer {
 public:
  // `hardware`: the configuration whose tables the model uses (its widths play no other part).
  FloatRenderer(const Scene& scene, const FloatVolume& volume,
                const Formats& hardware = kDefaultFormats);
  RayResult cast(int px, int py) const;
  // Rows are shared out to threads; the image does not depend on their number.
  RenderResult render(const Progress& progress = {}, unsigned threads = 0) const;
  const View& view() const { return view_; }

 private:
  const Scene& scene_;
  const FloatVolume& fv_;
  View view_;
  // The sample's RGBA, opacity corrected for the step (composite); `previous` is the density of
  // the ray's sample before (interval classification).
  Rgba classify(double density, double previous) const;

  TransferFunction tf_;
  TransferTable table_;
  bool interpolate_table_;
  Lighting lighting_;
  double step_world_;
  glm::dvec3 light_dir_;  // towards the light; for a headlight, equal to the view vector
};

// Final pixel value: round(255·C), C clamped to [0, 1].
uint8_t to_pixel(double c);

}  // namespace dmvr
