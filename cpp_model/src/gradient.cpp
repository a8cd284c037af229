#include "dmvr/gradient.h"

#include <algorithm>

namespace dmvr {

std::vector<glm::dvec3> voxel_gradients(const Volume& volume, GradientFilter filter) {
  const glm::ivec3 n = volume.dims;
  auto value = [&](int x, int y, int z) {
    return static_cast<double>(volume.at(std::clamp(x, 0, n.x - 1), std::clamp(y, 0, n.y - 1),
                                         std::clamp(z, 0, n.z - 1)));
  };
  // Difference along axis a at offset (u, w) across the other two axes.
  auto difference = [&](glm::ivec3 p, int a, int du, int dw) {
    glm::ivec3 step{0}, side_u{0}, side_w{0};
    step[a] = 1;
    side_u[(a + 1) % 3] = du;
    side_w[(a + 2) % 3] = dw;
    glm::ivec3 q = p + side_u + side_w;
    return value(q.x + step.x, q.y + step.y, q.z + step.z) -
           value(q.x - step.x, q.y - step.y, q.z - step.z);
  };
  static constexpr double kSmooth[3] = {1.0, 2.0, 1.0};

  std::vector<glm::dvec3> g(volume.count());
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        glm::dvec3 grad;
        for (int a = 0; a < 3; ++a) {
          double d = 0.0;
          if (filter == GradientFilter::central) {
            d = difference({x, y, z}, a, 0, 0);
          } else {
            for (int u = -1; u <= 1; ++u)
              for (int w = -1; w <= 1; ++w)
                d += kSmooth[u + 1] * kSmooth[w + 1] * difference({x, y, z}, a, u, w);
            d /= 16.0;
          }
          grad[a] = d / (2.0 * volume.spacing[a]);
        }
        g[volume.index(x, y, z)] = grad;
      }
  return g;
}

}  // namespace dmvr
