// Post-classification by the host-loaded table (docs/interfaces.md §8.5): the interpolated
// density u(D).W picks the nearest entry, index sat_u(asr_rnd(density, W), D). TF[j] holds the
// scene's transfer function at stored density j·2^s_d (colour u(C+1).C, opacity u(A+1).A, the
// step correction applied by the host for compositing, none for MIP). Integers only.
#pragma once

#include <cstdint>

#include "dmvr/fixed/frame_registers.h"

namespace dmvr {

// Table index of an interpolated density (u(D).W): the nearest entry, saturated.
int64_t classify_index(int64_t density, const Formats& f);

TfEntry classify(int64_t density, const FrameRegisters& regs);

}  // namespace dmvr
