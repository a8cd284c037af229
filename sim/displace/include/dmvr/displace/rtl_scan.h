// The `rtl` model of a displacement scene's scan unit: the verilated dmvr_displace_scan
// (hdl/displace) through a frame (dmvr/displace/scan_driver.h), its streams joined on the host
// as the fixed model's are. Its counts are the unit's counters and its clock cycles.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "dmvr/scan_displace.h"

namespace dmvr::displace {

// What the frame's cycles cover (docs/interfaces.md §12.7): the displacement unit alone, or with
// the second pass over its mesh, run after it on the same unit (single) or at the same time on
// a raster unit of its own (dual, dmvr_displace_raster). The image is the rasteriser's always.
enum class ScanPipeline { unit, single, dual };

struct RtlScanOptions {
  ScanPipeline pipeline = ScanPipeline::unit;
  unsigned texture_latency = 2;  // the texture memory's cycles from request to response, >= 1
  unsigned texture_jitter = 0;   // 0..jitter more per request
  std::uint64_t seed = 1;        // the RTL's random initial values and the jitter
  std::string trace_file;  // FST trace of the cycles [trace_start, trace_end); dual: the raster
                           // unit's in FILE.raster.fst beside it
  std::uint64_t trace_start = 0;
  std::uint64_t trace_end = std::numeric_limits<std::uint64_t>::max();
};

// The unit's stream for the input; scanned, degenerate and rows from its counters and the
// frame's cycles into `stats` (with a second pass also its first_pass_cycles, fragments and
// input counts). Throws dmvr::Error when a unit raises error_o or overflow_o (a row, side or
// region larger than it holds) or an assertion fails.
FixedScanStream scan_rtl(const FixedScanInput& in, ScanStats& stats,
                         const RtlScanOptions& options = {});

}  // namespace dmvr::displace
