// The register map of dmvr_rpu (docs/interfaces.md §8.9): the C++ mirror of
// hdl/pkg/dmvr_rpu_pkg.sv, static_assert-ed against the verilated package wherever a model is
// built (check_register_map), and the host's programming of a frame from dmvr::FrameRegisters.
#pragma once

#include <cstdint>
#include <vector>

#include "dmvr/fixed/frame_registers.h"

namespace dmvr::rpu {

// X(NAME, value) for every constant of dmvr_rpu_pkg, in its order.
#define DMVR_RPU_PKG_CONSTANTS(X) \
  X(REG_ADDR_BITS, 8) \
  X(REG_CONTROL, 0) \
  X(REG_WIDTH, 1) \
  X(REG_HEIGHT, 2) \
  X(REG_VOL_DIM, 3) \
  X(REG_ORG_00, 6) \
  X(REG_ORG_DU, 9) \
  X(REG_ORG_DV, 12) \
  X(REG_DIR_00, 15) \
  X(REG_DIR_DU, 18) \
  X(REG_DIR_DV, 21) \
  X(REG_STEP_SCALE, 24) \
  X(REG_ERT, 27) \
  X(REG_MODE, 28) \
  X(REG_LIGHT, 29) \
  X(REG_HALF, 32) \
  X(REG_KA, 35) \
  X(REG_KD, 36) \
  X(REG_KS, 37) \
  X(REG_GRAD_THRESH2, 38) \
  X(REG_GMOD_LO, 39) \
  X(REG_GMOD_GAIN, 40) \
  X(REG_GMOD_SHIFT, 41) \
  X(REG_INTERVAL_COUNT, 42) \
  X(REG_INTERVAL_LO, 43) \
  X(REG_INTERVAL_HI, 51) \
  X(REG_INTERVAL_RGBA, 59) \
  X(REG_TABLE_DATA, 67) \
  X(REG_TABLE_WRITE, 68) \
  X(REG_RAY_SLOTS, 69) \
  X(REG_RAY_GANG, 70) \
  X(REG_RAY_BURST, 71) \
  X(REG_SUBCUBE_LOG2, 72) \
  X(REG_CYCLES, 80) \
  X(REG_SAMPLES, 81) \
  X(REG_RAYS, 82) \
  X(REG_TERMINATED, 83) \
  X(REG_DISCARDED, 84) \
  X(REG_PIXELS, 85) \
  X(REG_STALLS, 86) \
  X(REG_ISSUED, 94) \
  X(REG_IDLES, 95) \
  X(REG_SKIPPED, 103) \
  X(REG_EMPTY_SUBCUBES, 104) \
  X(REG_MAP_CYCLES, 105) \
  X(NUM_REGS, 106) \
  X(RAY_SLOTS_MAX, 32) \
  X(LEAP_BITS, 8) \
  X(MAP_ADDR_BITS, 12) \
  X(MODE_MIP, 0) \
  X(MODE_SHADE, 1) \
  X(MODE_INTERVALS, 2) \
  X(MODE_GMOD, 3) \
  X(MODE_REFL_MAP, 4) \
  X(MODE_OCCUPANCY_ZERO, 5) \
  X(CONTROL_START, 0) \
  X(CONTROL_CLEAR_RANGES, 1) \
  X(STATUS_BUSY, 0) \
  X(STATUS_WRITE_WHILE_BUSY, 1) \
  X(STATUS_BAD_START, 2) \
  X(STATUS_RANGES_BUSY, 3) \
  X(TABLE_TF, 0) \
  X(TABLE_SPEC, 1) \
  X(TABLE_SEED, 2) \
  X(TABLE_REFL_DIFFUSE, 3) \
  X(TABLE_REFL_SPECULAR, 4) \
  X(TABLE_RANGES, 5) \
  X(STREAM_SAMPLE, 0) \
  X(STREAM_MEM_REQ, 1) \
  X(STREAM_VOXELS, 2) \
  X(STREAM_INTERP, 3) \
  X(STREAM_REDUCED, 4) \
  X(STREAM_CLASSIFIED, 5) \
  X(STREAM_SHADED, 6) \
  X(STREAM_PIXEL, 7) \
  X(STREAMS, 8)

#define DMVR_RPU_PKG_DEFINE(name, value) inline constexpr unsigned name = value;
DMVR_RPU_PKG_CONSTANTS(DMVR_RPU_PKG_DEFINE)
#undef DMVR_RPU_PKG_DEFINE

// Pkg is the verilated package class (e.g. Vdmvr_rpu_default_dmvr_rpu_pkg).
template <class Pkg>
constexpr bool register_map_matches() {
#define DMVR_RPU_PKG_MATCH(name, value) && Pkg::name == name
  return true DMVR_RPU_PKG_CONSTANTS(DMVR_RPU_PKG_MATCH);
#undef DMVR_RPU_PKG_MATCH
}

// One 64-bit register write: register `index` (words 2·index, 2·index + 1).
struct RegisterWrite {
  unsigned index = 0;
  std::uint64_t value = 0;
};

// SUBCUBE_LOG2 for a leaping frame: its L, capped at DIM_BITS (larger sub-cubes hold the whole
// volume too, as one sub-cube).
int hardware_subcube_log2(const FrameRegisters& regs);

// How the caster issues the rays in flight (docs/interfaces.md §8.10).
struct RayIssue {
  unsigned slots = 1;  // RAY_SLOTS: rays in flight, 1..RAY_SLOTS_MAX
  unsigned gang = 0;   // RAY_GANG: rays per gang, 0 (no gangs)..slots
  unsigned burst = 1;  // RAY_BURST: beats of one ray in a row, 1..255
};

// Everything the host writes before a frame's start, in order: the frame registers and
// RAY_SLOTS, RAY_GANG and RAY_BURST, then every table entry (REG_TABLE_DATA, then
// REG_TABLE_WRITE with index | table << 24). Signed values are written in two's complement; the
// hardware takes each register's low bits.
std::vector<RegisterWrite> frame_program(const FrameRegisters& regs, const RayIssue& rays);

// A TF or interval entry as the hardware packs it: r, g, b (C + 1 bits each), a, LSB first.
std::uint64_t pack_rgba(const TfEntry& e, const Formats& f);

}  // namespace dmvr::rpu
