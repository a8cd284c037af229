#include "dmvr/rpu/registers.h"

#include <algorithm>
#include <cstddef>

#include "dmvr/fixed/space_leap.h"

namespace dmvr::rpu {

static_assert(LEAP_BITS == kLeapBits,
              "dmvr_rpu_pkg::LEAP_BITS differs from cpp_model's kLeapBits (space_leap.h)");

int hardware_subcube_log2(const FrameRegisters& regs) {
  return std::min(regs.subcube_log2, regs.formats.dim_bits);
}

std::uint64_t pack_rgba(const TfEntry& e, const Formats& f) {
  const unsigned cw = static_cast<unsigned>(f.color_bits) + 1;
  return static_cast<std::uint64_t>(e.r) | static_cast<std::uint64_t>(e.g) << cw |
         static_cast<std::uint64_t>(e.b) << (2 * cw) | static_cast<std::uint64_t>(e.a) << (3 * cw);
}

std::vector<RegisterWrite> frame_program(const FrameRegisters& regs, const RayIssue& rays) {
  const Formats& f = regs.formats;
  std::vector<RegisterWrite> out;
  const auto put = [&out](unsigned index, std::int64_t value) {
    out.push_back({index, static_cast<std::uint64_t>(value)});
  };
  const auto put3 = [&put](unsigned index, const Vec3i& v) {
    for (unsigned a = 0; a < 3; ++a) put(index + a, v[a]);
  };
  put(REG_WIDTH, regs.width);
  put(REG_HEIGHT, regs.height);
  put(REG_RAY_SLOTS, rays.slots);
  put(REG_RAY_GANG, rays.gang);
  put(REG_RAY_BURST, rays.burst);
  put(REG_SUBCUBE_LOG2, hardware_subcube_log2(regs));
  put3(REG_VOL_DIM, regs.vol_dim);
  put3(REG_ORG_00, regs.org_00);
  put3(REG_ORG_DU, regs.org_du);
  put3(REG_ORG_DV, regs.org_dv);
  put3(REG_DIR_00, regs.dir_00);
  put3(REG_DIR_DU, regs.dir_du);
  put3(REG_DIR_DV, regs.dir_dv);
  put3(REG_STEP_SCALE, regs.step_scale);
  put(REG_ERT, regs.ert);
  put(REG_MODE, std::int64_t{regs.mip} << MODE_MIP | std::int64_t{regs.shade} << MODE_SHADE |
                    std::int64_t{regs.intervals} << MODE_INTERVALS |
                    std::int64_t{regs.gmod} << MODE_GMOD |
                    std::int64_t{regs.refl_map} << MODE_REFL_MAP |
                    std::int64_t{regs.occupancy_zero} << MODE_OCCUPANCY_ZERO);
  put3(REG_LIGHT, regs.light);
  put3(REG_HALF, regs.half);
  put(REG_KA, regs.ka);
  put(REG_KD, regs.kd);
  put(REG_KS, regs.ks);
  put(REG_GRAD_THRESH2, regs.grad_thresh2);
  put(REG_GMOD_LO, regs.gmod_lo);
  put(REG_GMOD_GAIN, regs.gmod_gain);
  put(REG_GMOD_SHIFT, regs.gmod_shift);
  put(REG_INTERVAL_COUNT, regs.interval_count);
  for (unsigned i = 0; i < regs.interval.size(); ++i) {
    put(REG_INTERVAL_LO + i, regs.interval[i].lo);
    put(REG_INTERVAL_HI + i, regs.interval[i].hi);
    out.push_back({REG_INTERVAL_RGBA + i, pack_rgba(regs.interval[i].rgba, f)});
  }
  const auto table = [&](unsigned number, std::size_t index, std::uint64_t value) {
    out.push_back({REG_TABLE_DATA, value});
    out.push_back({REG_TABLE_WRITE, static_cast<std::uint64_t>(index) | number << 24});
  };
  for (std::size_t j = 0; j < regs.tf.size(); ++j) table(TABLE_TF, j, pack_rgba(regs.tf[j], f));
  for (std::size_t j = 0; j < regs.spec.size(); ++j)
    table(TABLE_SPEC, j, static_cast<std::uint64_t>(regs.spec[j]));
  for (std::size_t j = 0; j < regs.rsqrt_seed.size(); ++j)
    table(TABLE_SEED, j, static_cast<std::uint64_t>(regs.rsqrt_seed[j]));
  // The maps' entry (face·S + j)·S + i, S = 2^M + 1, goes to index i | j << 9 | face << 18.
  const std::size_t side = (std::size_t{1} << f.refl_face_bits) + 1;
  const auto map_index = [side](std::size_t e) {
    return e % side | (e / side % side) << 9 | e / (side * side) << 18;
  };
  for (std::size_t j = 0; j < regs.refl_diffuse.size(); ++j)
    table(TABLE_REFL_DIFFUSE, map_index(j), static_cast<std::uint64_t>(regs.refl_diffuse[j]));
  for (std::size_t j = 0; j < regs.refl_specular.size(); ++j)
    table(TABLE_REFL_SPECULAR, map_index(j), static_cast<std::uint64_t>(regs.refl_specular[j]));
  return out;
}

}  // namespace dmvr::rpu
