// dmvr_rpu (the default configuration's verilated model) through its register port alone: a
// start that would leap is refused (STATUS_BAD_START, no frame) unless the sub-cube ranges
// were cleared for the frame's SUBCUBE_LOG2 and VOL_DIM, and never in MIP mode, above DIM_BITS
// or for a grid the map cannot hold (docs/interfaces.md §8.9, §11). The frames run are one ray
// that misses the volume (a zero direction), so no memory is needed.
#include <gtest/gtest.h>

#if __has_include("Vdmvr_rpu_default.h")
#include <cstdint>

#include "Vdmvr_rpu_default.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/rpu/register_port.h"
#include "dmvr/rpu/registers.h"

namespace {

using namespace dmvr::rpu;

class Rpu {
 public:
  Rpu() : sim_("dmvr_rpu[default]", 1, {}) {
    sim_->reg_we_i = 0;
    sim_->req_ready_i = 0;
    sim_->rsp_valid_i = 0;
    sim_->dl_valid_i = 0;
    sim_->pix_ready_i = 1;
    sim_.reset();
    write(REG_WIDTH, 1);
    write(REG_HEIGHT, 1);
    write(REG_RAY_SLOTS, 1);
    for (unsigned a = 0; a < 3; ++a) write(REG_VOL_DIM + a, 64);
  }
  void write(unsigned index, std::uint64_t value) { write_register(sim_, index, value); }
  std::uint64_t status() { return read_word(sim_, 2 * REG_CONTROL); }
  // Clears the ranges and waits for the clear to end.
  void clear() {
    write_word(sim_, 2 * REG_CONTROL, 1u << CONTROL_CLEAR_RANGES);
    ASSERT_TRUE((status() >> STATUS_RANGES_BUSY) & 1);
    for (int i = 0; i < 100000 && ((status() >> STATUS_RANGES_BUSY) & 1); ++i) {
    }
    ASSERT_FALSE((status() >> STATUS_RANGES_BUSY) & 1);
  }
  // Starts a frame: true if it ran (to its one pixel), false if the start was refused.
  bool frame() {
    write_word(sim_, 2 * REG_CONTROL, 1u << CONTROL_START);
    if (!sim_->busy_o) {
      EXPECT_TRUE((status() >> STATUS_BAD_START) & 1);
      return false;
    }
    for (int i = 0; i < 100000 && sim_->busy_o; ++i) sim_.tick();
    EXPECT_FALSE(sim_->busy_o) << "the frame did not end";
    EXPECT_FALSE((status() >> STATUS_BAD_START) & 1);
    return true;
  }

 private:
  dmvr::sim::Clocked<Vdmvr_rpu_default> sim_;
};

TEST(RtlRegisters, LeapingStartsNeedRangesOfTheirGrid) {
  Rpu rpu;
  EXPECT_TRUE(rpu.frame()) << "without leaping no ranges are needed";
  rpu.write(REG_SUBCUBE_LOG2, 4);
  EXPECT_FALSE(rpu.frame()) << "ranges never cleared";
  rpu.clear();
  EXPECT_TRUE(rpu.frame());
  for (unsigned a = 0; a < 3; ++a) rpu.write(REG_VOL_DIM + a, 64);
  EXPECT_TRUE(rpu.frame()) << "the same grid written again";
  rpu.write(REG_VOL_DIM + 1, 63);
  EXPECT_FALSE(rpu.frame()) << "ranges of another volume size";
  rpu.write(REG_VOL_DIM + 1, 64);
  EXPECT_TRUE(rpu.frame());
  rpu.write(REG_SUBCUBE_LOG2, 5);
  EXPECT_FALSE(rpu.frame()) << "ranges of another sub-cube size";
  rpu.write(REG_SUBCUBE_LOG2, 4);
  rpu.write(REG_MODE, 1u << MODE_MIP);
  EXPECT_FALSE(rpu.frame()) << "MIP takes every sample";
  rpu.write(REG_MODE, 0);
  EXPECT_TRUE(rpu.frame());
}

TEST(RtlRegisters, LeapingStartsNeedAGridTheHardwareHolds) {
  Rpu rpu;
  rpu.write(REG_SUBCUBE_LOG2, 1);  // 32^3 sub-cubes: 15 bits of map address
  rpu.clear();
  EXPECT_FALSE(rpu.frame()) << "a grid larger than the map";
  rpu.write(REG_SUBCUBE_LOG2, 11);  // above DIM_BITS 10
  rpu.clear();
  EXPECT_FALSE(rpu.frame()) << "sub-cubes above DIM_BITS";
  rpu.write(REG_SUBCUBE_LOG2, 2);  // 16^3: the 12 bits the map has
  rpu.clear();
  EXPECT_TRUE(rpu.frame());
}

}  // namespace
#endif
