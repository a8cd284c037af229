// dmvr::View: the camera of a scene resolved against its volume (DESIGN §6), and the ray of
// each pixel. The ray starts on the origin plane: perpendicular to the view axis, tangent to the
// box's bounding sphere on the eye side (at the eye when the eye is closer), so every sample of
// the box lies at t >= 0 and no ray origin is far from the volume. Samples sit at t = k·step.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr {

struct Ray {
  glm::dvec3 origin;     // world space, on the origin plane
  glm::dvec3 direction;  // world space, unit length
};

struct View {
  Projection projection = Projection::perspective;
  int width = 0, height = 0;
  glm::dvec3 box_centre{0.0};
  double box_radius = 0.0;
  glm::dvec3 eye{0.0};
  glm::dvec3 forward{0.0, 0.0, -1.0}, right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0};  // orthonormal
  // Perspective: half extents of the image at unit distance (tan of the half angles).
  // Parallel: half extents of the image in world units (half-height = box radius).
  double half_width = 0.0, half_height = 0.0;
  // Distance from the eye (perspective) or the target (parallel) to the origin plane along
  // forward; negative for parallel views, whose plane lies before the target.
  double origin_distance = 0.0;
  glm::dvec3 target{0.0};

  // Pixel (0,0) is the top-left; the ray passes through the pixel's centre.
  Ray pixel_ray(int px, int py) const;
  // Screen coordinates in [-1, 1] of a pixel centre (x right, y up).
  glm::dvec2 ndc(int px, int py) const;
};

View make_view(const CameraSpec& camera, const Volume& volume);
// The same around any bounding sphere (a displacement scene's surface).
View make_view(const CameraSpec& camera, const glm::dvec3& centre, double radius);

// World extent and bounding sphere of the box [0, (n-1)·s].
glm::dvec3 box_extent(const Volume& volume);
double bounding_radius(const Volume& volume);

}  // namespace dmvr
