// The `rtl` model: a frame rendered by the verilated dmvr_rpu (hdl/raycast/dmvr_rpu.sv), driven
// only through what the hardware exposes: the host programs the registers and tables of
// docs/interfaces.md §8.9 from the fixed model's set-up (make_frame_registers, the voxel words of
// prepare_fixed_volume), an ideal memory (dmvr/harness/ideal_memory.h) or the SDRAM voxel memory
// (dmvr/mem/sdram_voxel_memory.h, the volume downloaded through its write port first) answers
// the memory port, and the frame-out stream fills the image. Counts come from the RPU's counter
// registers and the memory controllers'.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dmvr/fixed/voxel_layout.h"
#include "dmvr/formats.h"
#include "dmvr/render_frame.h"
#include "dmvr/rpu/registers.h"
#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr::rpu {

struct RtlOptions {
  std::string config = "default";  // must be one of rtl_configs(); `formats` must be its widths
  bool sdram = false;              // dmvr_voxel_memory on simulated SDRAMs, else the ideal one
  unsigned memory_latency = 8;     // ideal memory: cycles from request to response, >= 1
  unsigned memory_jitter = 0;      // ideal memory: 0..jitter random extra cycles per request
  bool memory_reorder = false;     // ideal memory: responses in random order
  MemoryOrganisation organisation = MemoryOrganisation::Cubic8;  // sdram: rtl_organisations()
  unsigned cas_latency = 2;        // sdram: 2 or 3
  bool xy_bank_map = false;        // sdram: the xy bank map instead of the linear one
  unsigned address_fifo_limit = 8; // sdram: words per address FIFO, 1..8 (sim::kAddressFifoDepth)
  // The volume by the back door: into the SDRAMs' rows (sdram), not through wr_*, and when
  // leaping, the sub-cube ranges as TABLE_RANGES writes (either memory), not through dl_*.
  bool back_door = false;
  bool word_cache = false;         // sdram: each memory's word cache serves repeated reads
  // How the rays in flight issue: 16 in gangs of 8, bursts of 8 (docs/rays.md says why).
  RayIssue rays{16, 8, 8};
  std::uint64_t seed = 1;          // reordering and the RTL's random initial values
  // FST trace: of the cycles [trace_start, trace_end), or, with trace_pixel_x >= 0, of the
  // cycles from the caster's start of that pixel's ray to its pixel out (found by a first,
  // untraced run of the same frame: the simulation is deterministic).
  std::string trace_file;
  std::uint64_t trace_start = 0;
  std::uint64_t trace_end = std::numeric_limits<std::uint64_t>::max();
  int trace_pixel_x = -1, trace_pixel_y = -1;
};

// The configurations verilated into this build (DMVR_RTL_CONFIGS).
const std::vector<std::string>& rtl_configs();
// The voxel memory's organisations in RTL (dmvr_voxel_memory's Organisation parameter).
const std::vector<MemoryOrganisation>& rtl_organisations();

// Throws dmvr::Error for a configuration that is not built, a trace pixel outside the image,
// and when the RTL fails (an assertion, or no pixel for a long time: the watchdog names the
// cycle).
RenderResult render_rtl(const Scene& scene, const Volume& volume, const Formats& formats,
                        const RtlOptions& options, const Progress& progress = {});

}  // namespace dmvr::rpu
