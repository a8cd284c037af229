// dmvr synth UNIT [--family xc7|xcv] [--config NAME] [--ray-slots R] [--json OUT.json]: Yosys
// synthesis of a unit's RTL (today `rpu`, hdl/raycast/dmvr_rpu.sv, with RaySlots = R when
// given) for a Xilinx family, hierarchy kept, and a
// table per sub-unit of LUTs, flip-flops, block RAM and multipliers (DSP48E1 on xc7; Virtex-E
// has none, its multipliers are LUTs), with the total against the XCV2000E (38,400 LUT4, 160
// block RAMs) for xcv. Needs yosys on the PATH; the configuration's package is the one the build
// generated (cmake/DmvrConfigs.cmake).
#pragma once

#include <string>

namespace dmvr {

struct SynthArgs {
  std::string unit, family = "xcv", config = "default", json_out;
  unsigned ray_slots = 0;  // 0: dmvr_rpu's default
};

int run_synth(const SynthArgs& args);

}  // namespace dmvr
