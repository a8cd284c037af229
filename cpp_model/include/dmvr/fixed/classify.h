// Post-classification (docs/interfaces.md §8.5). Table mode: the interpolated density u(D+W).W
// indexes the host-loaded table TF[2^D], TF[j] the scene's transfer function at stored density
// j·R_v/(2^D - 1) (colour u(C+1).C, opacity u(A+1).A, step-corrected for compositing); with
// tf_frac_bits = 0 the nearest entry, otherwise linear between two entries. Interval mode: the
// first of the INTERVAL registers that the densities between the ray's previous sample and this
// one touch. Then the opacity may be modulated by the gradient magnitude. Integers only.
#pragma once

#include <cstdint>

#include "dmvr/fixed/frame_registers.h"

namespace dmvr {

// Table index of an interpolated density (u(D+W).W): the nearest entry, saturated.
int64_t classify_index(int64_t density, const Formats& f);

// density and previous u(D+W).W; previous = density for a ray's first sample and for MIP.
// Table mode ignores previous. Nearest entry: TF[classify_index(density)]. Interpolated (T =
// tf_frac_bits > 0): j = density >> W, f = (density mod 2^W) >> (W - T), each field
// TF[j] + asr_rnd((TF[j+1] - TF[j])·f, T), TF[j] alone at j = 2^D - 1. Interval mode: the first
// i < INTERVAL_COUNT with min(previous, density) <= HI_i and max(previous, density) >= LO_i gives
// its RGBA; none gives zero.
TfEntry classify(int64_t density, int64_t previous, const FrameRegisters& regs);

// Gradient-magnitude modulation of an opacity (u(A+1).A) by |g| (u.W): without GMOD the opacity;
// with it asr_rnd(alpha·m, NF), m = min(2^NF, max(0, asr_rnd((|g| - GMOD_LO)·GMOD_GAIN,
// GMOD_SHIFT))).
int64_t modulate_opacity(int64_t alpha, int64_t magnitude, const FrameRegisters& regs);

}  // namespace dmvr
