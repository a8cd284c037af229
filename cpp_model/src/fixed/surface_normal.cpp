#include "dmvr/fixed/surface_normal.h"

#include "dmvr/fixed/rsqrt.h"
#include "dmvr/fixed_ops.h"

namespace dmvr {

SurfaceNormal surface_normal(const int64_t gradient[3], const FrameRegisters& regs) {
  const Formats& f = regs.formats;
  SurfaceNormal out;
  for (int a = 0; a < 3; ++a) out.g2 += gradient[a] * gradient[a];
  if (out.g2 == 0) return out;
  const RsqrtResult r = rsqrt(static_cast<uint64_t>(out.g2), f, regs.rsqrt_seed);
  int64_t dot = 0;
  for (int a = 0; a < 3; ++a) {
    out.n[a] = -asr_rnd(gradient[a] * r.y, static_cast<unsigned>(f.rsqrt_frac + r.k - f.normal_frac));
    dot -= gradient[a] * out.n[a];
  }
  out.magnitude = asr_rnd(dot, static_cast<unsigned>(f.normal_frac));
  return out;
}

}  // namespace dmvr
