// Illumination and combiner (docs/interfaces.md §8.6): Phong shading of the classified colour by
// the surface normal (surface_normal.h), the per-frame LIGHT and HALF vectors and the SPEC power
// table; then the combiner pairs the sample colour with the (modulated) TF opacity.
// Integers only.
#pragma once

#include <cstdint>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/surface_normal.h"

namespace dmvr {

// Colour channels u(C+1).C in [0, 2^C].
struct Colour {
  int64_t c[3] = {0, 0, 0};
  bool operator==(const Colour&) const = default;
};

// The sample colour. Without SHADE: the TF colour. With it: g2 = 0 or g2 < GRAD_THRESH2 gives
// the ambient colour asr_rnd(c·KA, NF); otherwise, with the normal N,
// ndl = max(0, asr_rnd(N·LIGHT, NF)), ndh = min(2^NF, max(0, asr_rnd(N·HALF, NF))),
// spec = SPEC[i] + asr_rnd((SPEC[i+1] - SPEC[i])·f, NF - P) with i = ndh >> (NF - P),
// f = ndh mod 2^(NF-P) (f = 0 at i = 2^P), and per channel
// min(2^C, asr_rnd(c·(KA + asr_rnd(KD·ndl, NF)), NF) + asr_rnd(KS·spec, 2·NF - C)).
// (The clamp of ndh to 2^NF keeps the table index in range when rounding makes |N| or |HALF|
// slightly exceed 1; a shift 2·NF - C < 0 is an exact left shift.)
Colour illuminate(const TfEntry& tf, const SurfaceNormal& normal, const FrameRegisters& regs);

// The colour from the two lighting factors, diffuse (ambient included) u.NF and specular u.2NF:
// per channel min(2^C, asr_rnd(c·diffuse, NF) + asr_rnd(specular, 2·NF - C)). Both variants
// of the illumination end here.
Colour light_colour(const Colour& c, int64_t diffuse, int64_t specular, const Formats& f);

// The combiner: sample colour and TF opacity (u(A+1).A) on to compositing.
struct ShadedSample {
  Colour colour;
  int64_t alpha = 0;
  bool operator==(const ShadedSample&) const = default;
};

ShadedSample combine(const TfEntry& tf, const Colour& colour);

}  // namespace dmvr
