// The fixed datapath of the scan displacement unit (docs/interfaces.md §12.5), in integers: the
// vertex set-up, the edge walker, the span interpolator, the sampler and the displacer under the
// control of scan_control.h. Its input is the geometry stage's (scan_displace.cpp): screen-space
// vertices already quantised to the formats of displace_formats.h.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dmvr/fixed/displace_formats.h"
#include "dmvr/fixed/scan_point.h"
#include "dmvr/scan_control.h"

namespace dmvr {

// One vertex as the unit receives it.
struct FixedScanVertex {
  int64_t sx, sy;  // screen position, SCREEN_BITS with SCREEN_FRAC_BITS fraction
  int64_t z;       // z/w, UNIT_BITS.UNIT_FRAC_BITS
  int64_t q;       // w_near / w in (0, 1], at least one unit (w_near = 1 in parallel projection)
  int64_t u, v;    // texture coordinates in [0, 1), UNIT_FRAC_BITS
  std::array<int64_t, 4> maximal;  // H of Q over the base point's w (displace_formats.h)
};

struct FixedScanSettings {
  int width = 0, height = 0;  // the image
  bool perspective = true;    // texture coordinates over w, else linear on the screen
  FixedMapPort map;
};

// The edge walker (hdl/displace/dmvr_displace_edge_walker.sv): an edge's ends in its
// canonical order (lexicographic on sy, sx, then the attributes), b's u unwrapped towards a's
// (the short way round a wrapping map, u·q moving by q, or by 1 in screen interpolation).
void fixed_unwrap(const FixedSample& a, FixedSample& b, bool perspective, bool wrap_u);
void fixed_edge_ends(FixedSample& a, FixedSample& b, bool perspective, bool wrap_u);
// Its crossings of rows and columns strictly between the ends, in order along the edge.
struct FixedEdgeCrossing {
  FixedPointJob job;
  int row, column;  // the row crossed (column -1) or the column (row -1)
};
std::vector<FixedEdgeCrossing> fixed_edge_walk(const FixedSample& a, const FixedSample& b,
                                               int width, int height);

using FixedScanStream = ScanStream<std::array<int64_t, 4>>;
using FixedDisplacedMesh = ScanMesh<std::array<int64_t, 4>>;

// Scans the triangles (counter-clockwise as the base's), appending what the unit sends the
// host to `out`; join_scan_stream(out, fixed_point_bits, stats) makes the mesh.
void scan_displace_unit(const std::vector<std::array<FixedScanVertex, 3>>& triangles,
                        const FixedScanSettings& settings, FixedScanStream& out,
                        ScanStats& stats);

inline std::array<std::uint64_t, 4> fixed_point_bits(const std::array<int64_t, 4>& p) {
  return {static_cast<std::uint64_t>(p[0]), static_cast<std::uint64_t>(p[1]),
          static_cast<std::uint64_t>(p[2]), static_cast<std::uint64_t>(p[3])};
}

}  // namespace dmvr
