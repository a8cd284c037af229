// Synthetic volumes (DESIGN §6): Marschner-Lobb, a soft-edged sphere, a CT-like head phantom and
// a constant volume, all deterministic. Sizes must be at least 1 on every axis and bits 8 or 16;
// anything else is a dmvr::Error naming the function.
#pragma once

#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

#include "dmvr/volume.h"

namespace dmvr {

// Marschner-Lobb on [-1,1]^3, range [0,1]:
//   rho = (1 - sin(pi z/2) + alpha (1 + cos(2 pi f_M cos(pi r/2)))) / (2 (1 + alpha)),
//   r = sqrt(x^2 + y^2).
inline constexpr double kMarschnerLobbFrequency = 6.0;  // f_M
inline constexpr double kMarschnerLobbAlpha = 0.25;
double marschner_lobb(glm::dvec3 p);
glm::dvec3 marschner_lobb_gradient(glm::dvec3 p);  // analytic, finite on the z axis (r = 0)

// Voxel-space position (0..n-1 per axis, fractions allowed) to [-1,1]: -1 + 2 v/(n-1), and 0 on
// an axis of size 1. The same mapping places the phantom.
glm::dvec3 marschner_lobb_voxel_to_unit(glm::dvec3 voxel_pos, glm::ivec3 dims);
// Samples marschner_lobb() at the voxel centres: stored = round(rho * max_stored). Spacing 1.
Volume make_marschner_lobb(glm::ivec3 dims, int bits);

// A solid sphere centred in the box [0,n-1]^3 (voxel units), value max_stored inside and 0
// outside, with a linear ramp kSphereEdgeWidth voxels wide centred on the radius (the stored
// value is half of max_stored at distance sphere_radius()).
// Radius: 0.4 * the smallest extent n-1 among the axes longer than one voxel (0 if none is).
inline constexpr double kSphereEdgeWidth = 3.0;
double sphere_radius(glm::ivec3 dims);
glm::dvec3 sphere_centre(glm::ivec3 dims);
Volume make_sphere(glm::ivec3 dims, int bits);

// A CT-like head phantom in the style of the 3D Shepp-Logan phantom: a bright skull shell
// (density 1) around soft brain (0.25), two darker ventricles and small features of distinct
// densities. phantom_density() takes a point of [-1,1]^3 (y up the head); with edge_width > 0
// (in the same units) each ellipsoid's edge ramps linearly over that width, centred on its
// surface. make_phantom() samples it at the voxel centres through marschner_lobb_voxel_to_unit()
// with edges kSphereEdgeWidth voxels wide, stored = round(d * max_stored). The skull is thicker
// than Shepp-Logan's so that coarse grids still hold fully dense voxels.
double phantom_density(glm::dvec3 p, double edge_width = 0.0);
Volume make_phantom(glm::ivec3 dims, int bits);

// Every voxel holds value, which must fit in bits.
Volume make_constant(glm::ivec3 dims, int bits, uint16_t value);

// By name, for scenes: "sphere", "phantom" or "marschner_lobb".
Volume make_synthetic(const std::string& kind, glm::ivec3 dims, int bits);

}  // namespace dmvr
