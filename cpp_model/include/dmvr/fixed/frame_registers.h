// dmvr::FrameRegisters: what the host hands the ray processing unit per frame (docs/interfaces.md
// §8.1): integer registers and tables only. make_frame_registers() (host side, may use floating
// point) fills them from a scene; the datapath units read them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dmvr/formats.h"

namespace dmvr {

using Vec3i = std::array<int64_t, 3>;

// One TF table entry: colour channels u(C+1).C and opacity u(A+1).A (1.0 is 2^C, 2^A).
struct TfEntry {
  int64_t r = 0, g = 0, b = 0, a = 0;
  bool operator==(const TfEntry&) const = default;
};

// One interval of interval classification: bounds u(D+W+1).W in interpolated-density units.
struct IntervalRegister {
  int64_t lo = 0, hi = 0;
  TfEntry rgba;
};

struct FrameRegisters {
  Formats formats;
  int width = 0, height = 0;   // pixels
  Vec3i vol_dim{};             // n_x, n_y, n_z
  Vec3i org_00{}, org_du{}, org_dv{};  // s(pos_int+F).F, voxel space
  Vec3i dir_00{}, dir_du{}, dir_dv{};  // s(U+3).U, world space, unnormalised
  Vec3i step_scale{};                  // u(F+5).F: step / spacing_i
  int64_t ert = 0;                     // u(Q+1).Q
  bool mip = false;
  bool shade = false;
  Vec3i light{}, half{};               // s(NF+2).NF unit vectors
  int64_t ka = 0, kd = 0, ks = 0;      // u(NF+1).NF
  int64_t grad_thresh2 = 0;            // squared, in the interpolated gradient's units (2W frac)
  bool intervals = false;              // interval classification instead of the TF table
  int interval_count = 0;              // 1..8 of `interval`
  std::array<IntervalRegister, 8> interval{};
  bool gmod = false;                   // gradient-magnitude modulation of opacity
  int64_t gmod_lo = 0;                 // u(G+W+3).W, |g| units
  int64_t gmod_gain = 0;               // u20
  int gmod_shift = 0;                  // 0..40
  std::vector<TfEntry> tf;             // 2^D entries
  std::vector<int64_t> spec;           // 2^P + 1 entries, u(NF+1).NF
  bool refl_map = false;               // illumination from the reflectance map (§8.6)
  std::vector<int64_t> refl_diffuse;   // 6·(2^M + 1)^2 entries, u(NF+2).NF
  std::vector<int64_t> refl_specular;  // the same, u(NF+1).NF
  std::vector<int64_t> rsqrt_seed;     // 3 * 2^(S-2) entries, u(R+1).R
  int subcube_log2 = 0;                // space leaping over sub-cubes of 2^L voxels (§11); 0 off
  bool occupancy_zero = false;         // empty sub-cubes: all voxels 0, not the classification
};

}  // namespace dmvr
