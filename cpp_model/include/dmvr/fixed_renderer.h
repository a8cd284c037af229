// The `fixed` model: the host set-up of docs/interfaces.md §8.1 and §8.4, then the integer
// pipeline (fixed/pipeline.h) for every pixel; with space leaping, the sub-cube ranges of the
// loaded volume and the frame's occupancy map first (fixed/space_leap.h).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/space_leap.h"
#include "dmvr/formats.h"
#include "dmvr/render_frame.h"
#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr {

// The volume as downloaded to the voxel memory: words and how they were made.
struct FixedVolume {
  Vec3i dims{};
  VoxelMapping mapping;
  std::vector<uint32_t> words;
};
FixedVolume prepare_fixed_volume(const Volume& volume, GradientFilter filter, const Formats& f);

class FixedRenderer {
 public:
  FixedRenderer(const Scene& scene, const Volume& volume, const FixedVolume& fixed_volume,
                const Formats& f);
  RenderResult render(const Progress& progress = {}, unsigned threads = 0) const;
  const FrameRegisters& registers() const { return registers_; }

 private:
  FrameRegisters registers_;
  const FixedVolume& volume_;
  std::optional<OccupancyMap> leap_;
};

}  // namespace dmvr
