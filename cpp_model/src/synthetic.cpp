// Synthetic volumes. Every generator is a density in [0,1] sampled at the voxel centres by
// make_from_density(), so quantisation (round to nearest) is the same for all of them.
#include "dmvr/synthetic.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "dmvr/error.h"
#include "dmvr/volume_io.h"

namespace dmvr {
namespace {

constexpr double kPi = std::numbers::pi;

void check_arguments(const std::string& who, glm::ivec3 dims, int bits) {
  checked_voxel_count(dims, who + ": dims");
  if (bits != 8 && bits != 16) {
    throw Error(who + ": bits " + std::to_string(bits) + " is not supported; use 8 or 16");
  }
}

// density(voxel index) in [0,1] (clamped) -> stored round(density * max_stored).
template <typename Density>
Volume make_from_density(const std::string& kind, glm::ivec3 dims, int bits, Density density) {
  check_arguments("make_" + kind, dims, bits);
  Volume volume;
  volume.dims = dims;
  volume.bits = bits;
  volume.name = kind + " " + dims_text(dims) + " (" + std::to_string(bits) + " bit)";
  volume.voxels.resize(volume.count());
  const double max_stored = volume.max_stored();
  for (int z = 0; z < dims.z; ++z) {
    for (int y = 0; y < dims.y; ++y) {
      for (int x = 0; x < dims.x; ++x) {
        const double d = std::clamp(density(glm::ivec3{x, y, z}), 0.0, 1.0);
        volume.voxels[volume.index(x, y, z)] = static_cast<uint16_t>(std::lround(d * max_stored));
      }
    }
  }
  return volume;
}

// An ellipsoid of the phantom: semi-axes, centre, a rotation about z and the density it adds.
struct Ellipsoid {
  glm::dvec3 semi_axes;
  glm::dvec3 centre;
  double rotation_deg;
  double added_density;
};

// Shepp-Logan geometry; densities chosen so that each feature is distinct in a transfer function:
// skull 1, brain 0.25, ventricles 0.10, features 0.35 to 0.80.
constexpr Ellipsoid kPhantom[] = {
    {{0.6900, 0.920, 0.810}, {0.00, 0.0000, 0.00}, 0.0, 1.00},     // skull (outer surface)
    {{0.6000, 0.800, 0.720}, {0.00, -0.0184, 0.00}, 0.0, -0.75},   // brain (skull thickened)
    {{0.1100, 0.310, 0.220}, {0.22, 0.0000, 0.00}, -18.0, -0.15},  // right ventricle
    {{0.1600, 0.410, 0.280}, {-0.22, 0.0000, 0.00}, 18.0, -0.15},  // left ventricle
    {{0.2100, 0.250, 0.410}, {0.00, 0.3500, -0.15}, 0.0, 0.15},    // large lesion
    {{0.0460, 0.046, 0.050}, {0.00, 0.1000, 0.25}, 0.0, 0.35},     // small features
    {{0.0460, 0.046, 0.050}, {0.00, -0.1000, 0.25}, 0.0, 0.10},
    {{0.0460, 0.023, 0.050}, {-0.08, -0.6050, 0.00}, 0.0, 0.45},
    {{0.0230, 0.023, 0.020}, {0.00, -0.6060, 0.00}, 0.0, 0.20},
    {{0.0230, 0.046, 0.020}, {0.06, -0.6050, 0.00}, 0.0, 0.55},
};

}  // namespace

double marschner_lobb(glm::dvec3 p) {
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  const double rho_r = std::cos(2.0 * kPi * kMarschnerLobbFrequency * std::cos(kPi * r / 2.0));
  return (1.0 - std::sin(kPi * p.z / 2.0) + kMarschnerLobbAlpha * (1.0 + rho_r)) /
         (2.0 * (1.0 + kMarschnerLobbAlpha));
}

// With k = 2 pi f_M and u = cos(pi r/2):
//   d rho_r / dr = sin(k u) * k * sin(pi r/2) * pi/2,   d r / dx = x / r,
// so d rho / dx = alpha * sin(k u) * k * (pi/2) * (sin(pi r/2) / r) * x / (2 (1 + alpha)).
// sin(pi r/2) / r tends to pi/2 as r -> 0, which keeps the gradient finite on the z axis.
glm::dvec3 marschner_lobb_gradient(glm::dvec3 p) {
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  const double k = 2.0 * kPi * kMarschnerLobbFrequency;
  const double scale = 1.0 / (2.0 * (1.0 + kMarschnerLobbAlpha));
  const double sin_over_r = r > 1e-9 ? std::sin(kPi * r / 2.0) / r : kPi / 2.0;
  const double radial = kMarschnerLobbAlpha * std::sin(k * std::cos(kPi * r / 2.0)) * k *
                        (kPi / 2.0) * sin_over_r * scale;
  return {radial * p.x, radial * p.y, -(kPi / 2.0) * std::cos(kPi * p.z / 2.0) * scale};
}

glm::dvec3 marschner_lobb_voxel_to_unit(glm::dvec3 voxel_pos, glm::ivec3 dims) {
  glm::dvec3 unit{};
  for (int axis = 0; axis < 3; ++axis) {
    unit[axis] = dims[axis] > 1 ? -1.0 + 2.0 * voxel_pos[axis] / (dims[axis] - 1) : 0.0;
  }
  return unit;
}

Volume make_marschner_lobb(glm::ivec3 dims, int bits) {
  return make_from_density("marschner_lobb", dims, bits, [dims](glm::ivec3 voxel) {
    return marschner_lobb(marschner_lobb_voxel_to_unit(glm::dvec3(voxel), dims));
  });
}

double sphere_radius(glm::ivec3 dims) {
  int smallest_extent = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int extent = dims[axis] - 1;
    if (extent > 0 && (smallest_extent == 0 || extent < smallest_extent)) smallest_extent = extent;
  }
  return 0.4 * smallest_extent;
}

glm::dvec3 sphere_centre(glm::ivec3 dims) { return (glm::dvec3(dims) - 1.0) / 2.0; }

Volume make_sphere(glm::ivec3 dims, int bits) {
  const double radius = sphere_radius(dims);
  const glm::dvec3 centre = sphere_centre(dims);
  return make_from_density("sphere", dims, bits, [radius, centre](glm::ivec3 voxel) {
    const glm::dvec3 d = glm::dvec3(voxel) - centre;
    const double distance = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return (radius + kSphereEdgeWidth / 2.0 - distance) / kSphereEdgeWidth;  // clamped later
  });
}

double phantom_density(glm::dvec3 p, double edge_width) {
  double density = 0.0;
  for (const Ellipsoid& e : kPhantom) {
    const double angle = e.rotation_deg * kPi / 180.0;
    const glm::dvec3 d = p - e.centre;
    // Rotate the point by -angle into the ellipsoid's own axes.
    const double u = std::cos(angle) * d.x + std::sin(angle) * d.y;
    const double v = -std::sin(angle) * d.x + std::cos(angle) * d.y;
    const glm::dvec3 q{u / e.semi_axes.x, v / e.semi_axes.y, d.z / e.semi_axes.z};
    const double f = glm::dot(q, q) - 1.0;
    if (edge_width <= 0.0) {
      if (f <= 0.0) density += e.added_density;
      continue;
    }
    // f / |grad f| approximates the signed distance to the surface near it.
    const double grad = 2.0 * glm::length(q / e.semi_axes);
    const double distance = grad > 0.0 ? f / grad : -1.0;
    density += e.added_density * std::clamp(0.5 - distance / edge_width, 0.0, 1.0);
  }
  return std::clamp(density, 0.0, 1.0);
}

Volume make_phantom(glm::ivec3 dims, int bits) {
  // Edges ramp over kSphereEdgeWidth voxels of the finest axis: hard edges would show as
  // terraces and moire under shading.
  double voxel = 2.0;
  for (int a = 0; a < 3; ++a)
    if (dims[a] > 1) voxel = std::min(voxel, 2.0 / (dims[a] - 1));
  const double edge_width = kSphereEdgeWidth * voxel;
  return make_from_density("phantom", dims, bits, [dims, edge_width](glm::ivec3 voxel_index) {
    return phantom_density(marschner_lobb_voxel_to_unit(glm::dvec3(voxel_index), dims), edge_width);
  });
}

Volume make_constant(glm::ivec3 dims, int bits, uint16_t value) {
  check_arguments("make_constant", dims, bits);
  Volume volume;
  volume.dims = dims;
  volume.bits = bits;
  if (value > volume.max_stored()) {
    throw Error("make_constant: value " + std::to_string(value) + " does not fit in " +
                std::to_string(bits) + " bits");
  }
  volume.name = "constant " + std::to_string(value) + " " + dims_text(dims) + " (" +
                std::to_string(bits) + " bit)";
  volume.voxels.assign(volume.count(), value);
  return volume;
}

Volume make_synthetic(const std::string& kind, glm::ivec3 dims, int bits) {
  if (kind == "sphere") return make_sphere(dims, bits);
  if (kind == "phantom") return make_phantom(dims, bits);
  if (kind == "marschner_lobb") return make_marschner_lobb(dims, bits);
  throw Error("unknown synthetic volume '" + kind +
              "'; the accepted names are sphere, phantom and marschner_lobb");
}

}  // namespace dmvr
