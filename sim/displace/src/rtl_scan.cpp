#include "dmvr/displace/rtl_scan.h"

#include <algorithm>
#include <string>

#include "Vdmvr_displace_raster.h"
#include "Vdmvr_displace_scan.h"
#include "dmvr/displace/scan_driver.h"
#include "dmvr/error.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/trace.h"

namespace dmvr::displace {
namespace {

void check_flags(const ScanDriveResult& r, const char* unit) {
  if (r.overflow)
    throw Error(std::string("the rtl ") + unit +
                "'s emitter overflowed: a pixel row or a triangle side of more than its 1024 "
                "points, or a region of more than 8 corners (docs/interfaces.md §12.6); the "
                "frame is refused");
  if (r.error)
    throw Error(std::string("the rtl ") + unit +
                " raised error_o (its sides crossed different rows)");
}

}  // namespace

FixedScanStream scan_rtl(const FixedScanInput& in, ScanStats& stats,
                         const RtlScanOptions& options) {
  dmvr::sim::TraceRequest trace;
  trace.file = options.trace_file;
  trace.start = options.trace_start;
  trace.end = options.trace_end;
  ScanDriveOptions drive;
  drive.texture_latency = options.texture_latency;
  drive.texture_jitter = options.texture_jitter;
  drive.seed = options.seed;
  TwoPassResult r;
  try {
    dmvr::sim::Clocked<Vdmvr_displace_scan> sim("dmvr_displace_scan", options.seed, trace);
    switch (options.pipeline) {
      case ScanPipeline::unit:
        r.first = drive_scan_unit(sim, in, drive);
        r.cycles = r.first.cycles;
        break;
      case ScanPipeline::single: r = drive_single_pipeline(sim, in, drive); break;
      case ScanPipeline::dual: {
        dmvr::sim::TraceRequest raster_trace = trace;
        if (!trace.file.empty()) {
          const std::size_t dot = trace.file.rfind(".fst");
          raster_trace.file = dot == std::string::npos
                                  ? trace.file + ".raster"
                                  : trace.file.substr(0, dot) + ".raster.fst";
        }
        dmvr::sim::Clocked<Vdmvr_displace_raster> raster("dmvr_displace_raster",
                                                         options.seed + 1, raster_trace);
        r = drive_dual_pipeline(sim, raster, in, drive);
        break;
      }
    }
  } catch (const dmvr::sim::Failure& e) {
    throw Error(std::string("the rtl scan unit failed: ") + e.what());
  }
  check_flags(r.first, "scan unit");
  stats.scanned_triangles += r.first.scanned;
  stats.degenerate_triangles += r.first.degenerate;
  stats.rows += r.first.rows;
  stats.cycles += r.cycles;
  stats.unit_points += r.first.stream.points.size();
  if (options.pipeline != ScanPipeline::unit) {
    check_flags(r.second, options.pipeline == ScanPipeline::dual ? "raster unit"
                                                                 : "scan unit's second pass");
    stats.first_pass_cycles += r.first.cycles;
    stats.second_pass_dropped += r.counts.second_pass_dropped;
    stats.second_pass_saturated += r.counts.second_pass_saturated;
    stats.fragments += options.pipeline == ScanPipeline::dual
                           ? r.fragments.size()
                           : static_cast<std::size_t>(std::count_if(
                                 r.second.stream.points.begin(), r.second.stream.points.end(),
                                 [](const auto& p) { return p.role == ScanRole::span; }));
  }
  return std::move(r.first.stream);
}

}  // namespace dmvr::displace
