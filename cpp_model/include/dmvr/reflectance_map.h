// The reflectance map of the illumination variant (DESIGN §2.2, docs/interfaces.md §8.6): a cube
// map over the normal's direction whose entries hold the lighting of that normal, so the
// hardware needs no normalisation and no dot products per sample, only a lookup and a bilinear
// blend. Built by the host per frame; the float model looks it up in double precision, the
// fixed host rounds its entries.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "dmvr/scene.h"

namespace dmvr {

// Face f = 2·a + (n_a < 0) of the normal n's major axis a (the largest |n_a|, ties to the lower
// axis); face coordinates u = n_b/|n_a|, v = n_c/|n_a| with b = (a+1) mod 3, c = (a+2) mod 3.
// Each face has a grid of (2^face_bits + 1)^2 entries at u, v = -1 + 2i/2^face_bits; entry
// (f, i, j) is entries()[(f·(S+1) + j)·(S+1) + i], S = 2^face_bits. Four neighbouring entries
// have different (i mod 2, j mod 2), so four interleaved memories give them in one cycle.
class ReflectanceMap {
 public:
  struct Factors {
    double diffuse = 0.0;   // ka + kd·max(0, N·L)
    double specular = 0.0;  // ks·max(0, N·H)^n
  };
  // light, view: unit vectors towards the light and the eye (as the hardware's LIGHT, HALF).
  ReflectanceMap(const ShadingSpec& shading, glm::dvec3 light, glm::dvec3 view, int face_bits);
  // Bilinear in the face of the normal -gradient/|gradient| (gradient non-zero).
  Factors lookup(glm::dvec3 gradient) const;
  const std::vector<Factors>& entries() const { return entries_; }
  int face_bits() const { return face_bits_; }

 private:
  int face_bits_;
  std::vector<Factors> entries_;
};

}  // namespace dmvr
