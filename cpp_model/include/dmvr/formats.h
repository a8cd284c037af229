// dmvr::Formats: the fixed-point widths, at run time. The C++ mirror of hdl/pkg/dmvr_fixed_pkg.sv
// (defaults) and of the packages generated from hdl/configs/NAME.json; docs/interfaces.md §7.
// Integers only: datapath files include it under -mgeneral-regs-only.
#pragma once

namespace dmvr {

// The one list of widths: key (JSON and C++), package constant, smallest and largest value.
#define DMVR_FORMAT_FIELDS(X)                 \
  X(dim_bits, DIM_BITS, 1, 12)                \
  X(pos_int, POS_INT, 3, 16)                  \
  X(pos_frac, POS_FRAC, 4, 30)                \
  X(weight_bits, WEIGHT_BITS, 1, 16)          \
  X(density_bits, DENSITY_BITS, 1, 16)        \
  X(gradient_bits, GRADIENT_BITS, 2, 12)      \
  X(color_bits, COLOR_BITS, 1, 16)            \
  X(alpha_bits, ALPHA_BITS, 1, 16)            \
  X(accum_bits, ACCUM_BITS, 1, 30)            \
  X(dir_frac, DIR_FRAC, 8, 26)                \
  X(rsqrt_frac, RSQRT_FRAC, 12, 28)           \
  X(rsqrt_seed_bits, RSQRT_SEED_BITS, 3, 12)  \
  X(newton_steps, NEWTON_STEPS, 0, 4)         \
  X(normal_frac, NORMAL_FRAC, 6, 24)          \
  X(spec_index_bits, SPEC_INDEX_BITS, 2, 12)  \
  X(tf_frac_bits, TF_FRAC_BITS, 0, 16)        \
  X(refl_face_bits, REFL_FACE_BITS, 1, 8)

struct Formats {
#define DMVR_FORMAT_MEMBER(key, constant, lo, hi) int key = 0;
  DMVR_FORMAT_FIELDS(DMVR_FORMAT_MEMBER)
#undef DMVR_FORMAT_MEMBER
  bool operator==(const Formats&) const = default;
};

// The defaults of hdl/pkg/dmvr_fixed_pkg.sv (and hdl/configs/default.json).
inline constexpr Formats kDefaultFormats = {
    .dim_bits = 10,
    .pos_int = 12,
    .pos_frac = 20,
    .weight_bits = 8,
    .density_bits = 8,
    .gradient_bits = 8,
    .color_bits = 8,
    .alpha_bits = 12,
    .accum_bits = 16,
    .dir_frac = 22,
    .rsqrt_frac = 28,
    .rsqrt_seed_bits = 8,
    .newton_steps = 2,
    .normal_frac = 14,
    .spec_index_bits = 8,
    .tf_frac_bits = 8,
    .refl_face_bits = 5,
};

}  // namespace dmvr
