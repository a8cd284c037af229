#include "dmvr/view.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace dmvr {

glm::dvec3 box_extent(const Volume& volume) {
  return glm::dvec3(volume.dims - 1) * volume.spacing;
}

double bounding_radius(const Volume& volume) {
  double min_spacing = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  return std::max(0.5 * glm::length(box_extent(volume)), 0.5 * min_spacing);
}

View make_view(const CameraSpec& camera, const Volume& volume) {
  return make_view(camera, 0.5 * box_extent(volume), bounding_radius(volume));
}

View make_view(const CameraSpec& camera, const glm::dvec3& centre, double radius) {
  View v;
  v.projection = camera.projection;
  v.width = camera.width;
  v.height = camera.height;
  v.box_centre = centre;
  v.box_radius = radius;

  glm::dvec3 up_hint = camera.up;
  if (camera.has_orbit) {
    const double az = camera.azimuth_deg * std::numbers::pi / 180.0;
    const double el = camera.elevation_deg * std::numbers::pi / 180.0;
    glm::dvec3 offset{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    v.target = v.box_centre;
    v.eye = v.box_centre + camera.distance * v.box_radius * offset;
    up_hint = {0.0, 1.0, 0.0};
  } else {
    v.target = camera.target;
    v.eye = camera.eye;
  }
  v.forward = glm::normalize(v.target - v.eye);
  v.right = glm::normalize(glm::cross(v.forward, up_hint));
  v.up = glm::cross(v.right, v.forward);

  const double aspect = static_cast<double>(v.width) / v.height;
  // The origin plane touches the bounding sphere on the eye side.
  if (v.projection == Projection::perspective) {
    v.half_height = std::tan(0.5 * camera.fov_deg * std::numbers::pi / 180.0);
    v.half_width = v.half_height * aspect;
    v.origin_distance =
        std::max(0.0, glm::dot(v.box_centre - v.eye, v.forward) - v.box_radius);
  } else {
    v.half_height = v.box_radius;
    v.half_width = v.box_radius * aspect;
    v.origin_distance = glm::dot(v.box_centre - v.target, v.forward) - v.box_radius;
  }
  return v;
}

glm::dvec2 View::ndc(int px, int py) const {
  return {(px + 0.5) / width * 2.0 - 1.0, 1.0 - (py + 0.5) / height * 2.0};
}

Ray View::pixel_ray(int px, int py) const {
  const glm::dvec2 s = ndc(px, py);
  const glm::dvec3 offset = s.x * half_width * right + s.y * half_height * up;
  if (projection == Projection::perspective) {
    // forward·d = 1, so eye + origin_distance·d lies on the origin plane.
    const glm::dvec3 d = forward + offset;
    return {eye + origin_distance * d, glm::normalize(d)};
  }
  return {target + offset + origin_distance * forward, forward};
}

}  // namespace dmvr
