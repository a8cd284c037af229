// The fixed datapath of the scan displacement unit (docs/interfaces.md §12.5), in integers: the
// vertex set-up, the edge walker, the span interpolator, the sampler and the displacer under the
// control of scan_control.h. Its input is the geometry stage's (scan_displace.cpp): screen-space
// vertices already quantised to the formats of displace_formats.h.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dmvr/fixed/displace_formats.h"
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

// The displacement map as the sampler's texture port reads it.
struct FixedMapPort {
  const std::uint16_t* texels = nullptr;  // width * height, row-major from the top
  int width = 0, height = 0;
  bool wrap_u = false;
};

struct FixedScanSettings {
  int width = 0, height = 0;  // the image
  bool perspective = true;    // texture coordinates over w, else linear on the screen
  FixedMapPort map;
};

using FixedDisplacedMesh = ScanMesh<std::array<int64_t, 4>>;

// Scans the triangles (counter-clockwise as the base's), appending to `out`.
void scan_displace_unit(const std::vector<std::array<FixedScanVertex, 3>>& triangles,
                        const FixedScanSettings& settings, FixedDisplacedMesh& out,
                        ScanStats& stats);

}  // namespace dmvr
