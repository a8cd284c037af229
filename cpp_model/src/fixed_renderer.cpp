#include "dmvr/fixed_renderer.h"

#include "dmvr/fixed/pipeline.h"
#include "dmvr/gradient.h"

namespace dmvr {

FixedVolume prepare_fixed_volume(const Volume& volume, GradientFilter filter, const Formats& f) {
  const std::vector<glm::dvec3> gradients = voxel_gradients(volume, filter);
  FixedVolume fv;
  fv.dims = {volume.dims.x, volume.dims.y, volume.dims.z};
  fv.mapping = voxel_mapping(volume, gradients, f);
  fv.words = make_voxel_words(volume, gradients, fv.mapping, f);
  return fv;
}

FixedRenderer::FixedRenderer(const Scene& scene, const Volume& volume,
                             const FixedVolume& fixed_volume, const Formats& f)
    : registers_(make_frame_registers(scene, volume, fixed_volume.mapping, f)),
      volume_(fixed_volume) {}

RenderResult FixedRenderer::render(const Progress& progress, unsigned threads) const {
  const VoxelMemory memory{volume_.dims, &volume_.words};
  return render_frame(registers_.width, registers_.height, threads, progress,
                      [&](int x, int y) { return render_ray_fixed(registers_, memory, x, y); });
}

}  // namespace dmvr
