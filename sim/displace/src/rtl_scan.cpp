#include "dmvr/displace/rtl_scan.h"

#include <string>

#include "Vdmvr_displace_scan.h"
#include "dmvr/displace/scan_driver.h"
#include "dmvr/error.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/trace.h"

namespace dmvr::displace {

FixedScanStream scan_rtl(const FixedScanInput& in, ScanStats& stats,
                         const RtlScanOptions& options) {
  dmvr::sim::TraceRequest trace;
  trace.file = options.trace_file;
  trace.start = options.trace_start;
  trace.end = options.trace_end;
  ScanDriveResult r;
  try {
    dmvr::sim::Clocked<Vdmvr_displace_scan> sim("dmvr_displace_scan", options.seed, trace);
    ScanDriveOptions drive;
    drive.texture_latency = options.texture_latency;
    drive.texture_jitter = options.texture_jitter;
    drive.seed = options.seed;
    r = drive_scan_unit(sim, in, drive);
  } catch (const dmvr::sim::Failure& e) {
    throw Error(std::string("the rtl scan unit failed: ") + e.what());
  }
  if (r.overflow)
    throw Error("the rtl scan unit's emitter overflowed: a pixel row or a triangle side of more "
                "than its 1024 points, or a region of more than 8 corners (docs/interfaces.md "
                "§12.6); the frame is refused");
  if (r.error) throw Error("the rtl scan unit raised error_o (its sides crossed different rows)");
  stats.scanned_triangles += r.scanned;
  stats.degenerate_triangles += r.degenerate;
  stats.rows += r.rows;
  stats.cycles += r.cycles;
  stats.unit_points += r.stream.points.size();
  return std::move(r.stream);
}

}  // namespace dmvr::displace
