#include "dmvr/fixed/classify.h"

#include "dmvr/fixed_ops.h"

namespace dmvr {

int64_t classify_index(int64_t density, const Formats& f) {
  return sat_u(asr_rnd(density, f.weight_bits), f.density_bits);
}

TfEntry classify(int64_t density, const FrameRegisters& regs) {
  return regs.tf[static_cast<std::size_t>(classify_index(density, regs.formats))];
}

}  // namespace dmvr
