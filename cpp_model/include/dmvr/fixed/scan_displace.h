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

// The unit's input: a frame's triangles and its settings.
struct FixedScanInput {
  std::vector<std::array<FixedScanVertex, 3>> triangles;
  FixedScanSettings settings;
};

// Scans the triangles (counter-clockwise as the base's), appending what the unit sends the
// host to `out`; join_scan_stream(out, fixed_point_bits, stats) makes the mesh.
void scan_displace_unit(const std::vector<std::array<FixedScanVertex, 3>>& triangles,
                        const FixedScanSettings& settings, FixedScanStream& out,
                        ScanStats& stats);

// The second pass through the scan unit (docs/interfaces.md §12.7: the dual pipeline's raster
// pipeline, or the single pipeline's second run): each triangle of the first pass's stream as a
// screen triangle of its points projected (sx = H.x / H.w, sy, z = H.z / H.w, rounded to
// nearest and saturated, counted in second_pass_saturated), with q one unit, u = v = 0 and H of Q =
// 0, interpolated on the screen over a map of one texel of 0. Nothing is displaced, so its span
// points are the fragments: the pixel centres inside each triangle, with z. A triangle with a
// point at H.w <= 0 is left out (counted in second_pass_dropped).
FixedScanInput fixed_second_pass(const FixedScanStream& first, int width, int height,
                                 ScanStats& stats);
// Its parts, for a stream still arriving: the settings, and one triangle of the stream (false
// when it is left out).
FixedScanSettings fixed_second_pass_settings(int width, int height);
bool fixed_second_pass_triangle(const FixedScanStream& first,
                                const std::array<std::uint32_t, 3>& triangle,
                                std::array<FixedScanVertex, 3>& out, ScanStats& stats);

inline std::array<std::uint64_t, 4> fixed_point_bits(const std::array<int64_t, 4>& p) {
  return {static_cast<std::uint64_t>(p[0]), static_cast<std::uint64_t>(p[1]),
          static_cast<std::uint64_t>(p[2]), static_cast<std::uint64_t>(p[3])};
}

}  // namespace dmvr
