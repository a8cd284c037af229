// What every model returns for a frame, and the frame loop they share: rows handed out to
// threads, per-pixel results gathered, architectural counts summed. The image does not depend on
// the number of threads.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dmvr/image.h"
#include "dmvr/pixel_result.h"

namespace dmvr {

// What a cycle-level model (rtl) adds: clock cycles of the frame, and per stream between the
// units (in pipeline order) the cycles in which a beat waited (valid, not ready) and in which
// none was offered.
struct StreamCycles {
  std::string stream;
  uint64_t stall = 0, idle = 0;
};
// The SDRAM voxel memory over one frame (rtl --memory sdram): per memory, the controller's
// counts (docs/interfaces.md §10.3), the word cache's hits and, per SDRAM bank, ACTIVEs and
// column accesses (READ + WRITE).
struct MemoryUnitStats {
  uint64_t row_hits = 0, row_misses = 0, refreshes = 0, stall_cycles = 0, refresh_cycles = 0,
           cache_hits = 0;
  std::vector<uint64_t> bank_activates, bank_accesses;
};
struct MemoryStats {
  std::string organisation;
  uint64_t load_cycles = 0;  // the volume download before the frame (not in `cycles`)
  bool back_door = false;    // the volume went straight into the rows: no load_cycles
  unsigned address_fifo_limit = 0;
  bool word_cache = false;
  std::vector<MemoryUnitStats> memories;
};
struct HardwareStats {
  unsigned ray_slots = 1;          // rays in flight at most
  unsigned ray_gang = 0;           // rays per gang (0: none)
  unsigned ray_burst = 1;          // beats of one ray in a row
  uint64_t cycles = 0;
  uint64_t discarded_samples = 0;  // issued after early ray termination, dropped
  // Space leaping: the map's build at the frame's start (in `cycles`), and the ranges'
  // download before the frame (not in `cycles`; 0 by the back door).
  uint64_t map_build_cycles = 0, ranges_load_cycles = 0;
  std::vector<StreamCycles> streams;
  std::optional<MemoryStats> memory;
};

// Space leaping over one frame: the occupancy map's sub-cubes (docs/interfaces.md §11).
struct LeapStats {
  unsigned subcube_size = 0;  // voxels per axis
  uint64_t subcubes = 0, empty_subcubes = 0;
};

struct RenderStats {
  double wall_seconds = 0.0;
  uint64_t rays = 0, samples = 0, terminated_rays = 0;
  uint64_t skipped_samples = 0;  // leaped over by space leaping
  std::optional<LeapStats> leap;
  std::optional<HardwareStats> hardware;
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
