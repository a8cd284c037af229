// The `rtl` model of a displacement scene's scan unit: the verilated dmvr_displace_scan
// (hdl/displace) through a frame (dmvr/displace/scan_driver.h), its streams joined on the host
// as the fixed model's are. Its counts are the unit's counters and its clock cycles.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "dmvr/scan_displace.h"

namespace dmvr::displace {

struct RtlScanOptions {
  unsigned texture_latency = 2;  // the texture memory's cycles from request to response, >= 1
  unsigned texture_jitter = 0;   // 0..jitter more per request
  std::uint64_t seed = 1;        // the RTL's random initial values and the jitter
  std::string trace_file;  // FST trace of the cycles [trace_start, trace_end)
  std::uint64_t trace_start = 0;
  std::uint64_t trace_end = std::numeric_limits<std::uint64_t>::max();
};

// The unit's stream for the input; scanned, degenerate and rows from its counters and its
// cycles into `stats`. Throws dmvr::Error when the unit raises error_o or overflow_o (a row,
// side or region larger than it holds) or an assertion fails.
FixedScanStream scan_rtl(const FixedScanInput& in, ScanStats& stats,
                         const RtlScanOptions& options = {});

}  // namespace dmvr::displace
