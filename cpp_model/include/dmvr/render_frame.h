// What every model returns for a frame, and the frame loop they share: rows handed out to
// threads, per-pixel results gathered, architectural counts summed. The image does not depend on
// the number of threads.
#pragma once

#include <cstdint>
#include <functional>

#include "dmvr/image.h"
#include "dmvr/pixel_result.h"

namespace dmvr {

struct RenderStats {
  double wall_seconds = 0.0;
  uint64_t rays = 0, samples = 0, terminated_rays = 0;
};

struct RenderResult {
  Image image;
  RenderStats stats;
};

using Progress = std::function<void(int rows_done, int rows)>;

// threads = 0: one per core. progress, when set, is called from the calling thread.
RenderResult render_frame(int width, int height, unsigned threads, const Progress& progress,
                          const std::function<PixelResult(int px, int py)>& pixel);

}  // namespace dmvr
