#include "dmvr/scene_volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "dmvr/error.h"
#include "dmvr/synthetic.h"
#include "dmvr/volume_io.h"

namespace dmvr {

Volume load_scene_volume(const Scene& scene) {
  if (scene.surface)
    throw Error(scene.path.string() + ": is a displacement scene; it has no volume");
  Volume volume = scene.volume.file.empty()
                      ? make_synthetic(scene.volume.synthetic, scene.volume.size,
                                       scene.volume.bits)
                      : load_volume(scene.volume.file);
  if (scene.volume.resample) volume = resample_volume(volume, *scene.volume.resample);
  return volume;
}

Volume resample_volume(const Volume& volume, glm::ivec3 dims) {
  Volume out;
  out.dims = dims;
  out.bits = volume.bits;
  out.name = volume.name + " resampled to " + std::to_string(dims.x) + "x" +
             std::to_string(dims.y) + "x" + std::to_string(dims.z);
  // Per axis and output index: the lower source index and the weight of the upper one.
  struct Tap {
    int lo, hi;
    double w;
  };
  std::array<std::vector<Tap>, 3> taps;
  for (int a = 0; a < 3; ++a) {
    const int n = volume.dims[a], m = dims[a];
    out.spacing[a] = n > 1 ? volume.spacing[a] * (n - 1) / (m - 1) : volume.spacing[a];
    for (int i = 0; i < m; ++i) {
      const double x = n > 1 ? double(i) * (n - 1) / (m - 1) : 0.0;
      const int lo = std::min(static_cast<int>(x), n - 1);
      taps[a].push_back({lo, std::min(lo + 1, n - 1), x - lo});
    }
  }
  out.voxels.resize(out.count());
  std::size_t k = 0;
  for (const Tap& z : taps[2]) {
    for (const Tap& y : taps[1]) {
      for (const Tap& x : taps[0]) {
        const auto row = [&](int yy, int zz) {
          return (1 - x.w) * volume.at(x.lo, yy, zz) + x.w * volume.at(x.hi, yy, zz);
        };
        const auto plane = [&](int zz) { return (1 - y.w) * row(y.lo, zz) + y.w * row(y.hi, zz); };
        const double v = (1 - z.w) * plane(z.lo) + z.w * plane(z.hi);
        out.voxels[k++] = static_cast<uint16_t>(std::lround(v));
      }
    }
  }
  return out;
}

}  // namespace dmvr
