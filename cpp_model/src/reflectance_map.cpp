#include "dmvr/reflectance_map.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace dmvr {

ReflectanceMap::ReflectanceMap(const ShadingSpec& shading, glm::dvec3 light, glm::dvec3 view,
                               int face_bits)
    : face_bits_(face_bits) {
  const int size = (1 << face_bits) + 1;
  const glm::dvec3 half_sum = light + view;
  const bool has_half = glm::length(half_sum) > 0.0;
  const glm::dvec3 half = has_half ? glm::normalize(half_sum) : glm::dvec3(0.0);
  entries_.resize(std::size_t(6 * size * size));
  for (int face = 0; face < 6; ++face) {
    const int a = face / 2, b = (a + 1) % 3, c = (a + 2) % 3;
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        glm::dvec3 n(0.0);
        n[a] = face % 2 ? -1.0 : 1.0;
        n[b] = -1.0 + 2.0 * i / (size - 1);
        n[c] = -1.0 + 2.0 * j / (size - 1);
        n = glm::normalize(n);
        Factors& e = entries_[std::size_t((face * size + j) * size + i)];
        e.diffuse = shading.ambient + shading.diffuse * std::max(0.0, glm::dot(n, light));
        const double n_dot_h = has_half ? glm::dot(n, half) : 0.0;
        e.specular = n_dot_h > 0.0 ? shading.specular * std::pow(n_dot_h, shading.shininess) : 0.0;
      }
  }
}

ReflectanceMap::Factors ReflectanceMap::lookup(glm::dvec3 gradient) const {
  const glm::dvec3 n = -gradient;
  int a = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(n[k]) > std::abs(n[a])) a = k;
  const int b = (a + 1) % 3, c = (a + 2) % 3, face = 2 * a + (n[a] < 0.0);
  const int cells = 1 << face_bits_, size = cells + 1;
  auto cell = [&](double coordinate, int& index) {
    const double x = std::clamp((coordinate / std::abs(n[a]) + 1.0) * 0.5 * cells, 0.0,
                                double(cells));
    index = std::min(int(x), cells - 1);
    return x - index;
  };
  int i, j;
  const double fu = cell(n[b], i), fv = cell(n[c], j);
  auto at = [&](int di, int dj) {
    return entries_[std::size_t((face * size + j + dj) * size + i + di)];
  };
  const Factors e00 = at(0, 0), e10 = at(1, 0), e01 = at(0, 1), e11 = at(1, 1);
  auto blend = [&](double Factors::*field) {
    return (1 - fv) * ((1 - fu) * e00.*field + fu * e10.*field) +
           fv * ((1 - fu) * e01.*field + fu * e11.*field);
  };
  return {blend(&Factors::diffuse), blend(&Factors::specular)};
}

}  // namespace dmvr
