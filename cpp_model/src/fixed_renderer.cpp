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
      volume_(fixed_volume) {
  if (registers_.subcube_log2 > 0) {
    const SubcubeGrid grid = subcube_grid(volume_.dims, registers_.subcube_log2);
    leap_ = occupancy_map(subcube_ranges(volume_.words, volume_.dims, grid, f), grid, registers_);
  }
}

RenderResult FixedRenderer::render(const Progress& progress, unsigned threads) const {
  const VoxelMemory memory{volume_.dims, &volume_.words};
  const OccupancyMap* leap = leap_ ? &*leap_ : nullptr;
  RenderResult result =
      render_frame(registers_.width, registers_.height, threads, progress, [&](int x, int y) {
        return render_ray_fixed(registers_, memory, x, y, leap);
      });
  if (leap)
    result.stats.leap = LeapStats{1u << leap->grid.log2_size,
                                  static_cast<uint64_t>(leap->grid.size()),
                                  static_cast<uint64_t>(leap->empty_subcubes)};
  return result;
}

}  // namespace dmvr
