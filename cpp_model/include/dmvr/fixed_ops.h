// The C++ twins of the operations of hdl/pkg/dmvr_fixed_pkg.sv: same names, same results on
// every operand in the stated ranges (tests/unit/fixed/test_dmvr_fixed_pkg.cpp checks them
// against the verilated package). Integers only: usable in -mgeneral-regs-only datapath files.
// Rounding and overflow are part of each name: _rnd rounds half up, _trn truncates towards
// minus infinity, _sat clamps.
#pragma once

#include <cstdint>

namespace dmvr {

// floor(x / 2^sh + 1/2); |x| < 2^62, sh <= 62.
constexpr int64_t asr_rnd(int64_t x, unsigned sh) {
  return sh == 0 ? x : (x + (int64_t{1} << (sh - 1))) >> sh;
}

// floor(x / 2^sh); sh <= 63.
constexpr int64_t asr_trn(int64_t x, unsigned sh) { return x >> sh; }

// Clamp to [0, 2^bits - 1]; bits <= 62.
constexpr int64_t sat_u(int64_t x, unsigned bits) {
  const int64_t hi = (int64_t{1} << bits) - 1;
  return x < 0 ? 0 : x > hi ? hi : x;
}

// Clamp to [-2^(bits-1), 2^(bits-1) - 1]; 1 <= bits <= 62.
constexpr int64_t sat_s(int64_t x, unsigned bits) {
  const int64_t hi = (int64_t{1} << (bits - 1)) - 1;
  return x < -hi - 1 ? -hi - 1 : x > hi ? hi : x;
}

// asr_rnd(a * b, sh); |a * b| < 2^62.
constexpr int64_t mul_rnd(int64_t a, int64_t b, unsigned sh) { return asr_rnd(a * b, sh); }

// sat_u(mul_rnd(a, b, sh), bits).
constexpr int64_t mul_rnd_sat_u(int64_t a, int64_t b, unsigned sh, unsigned bits) {
  return sat_u(mul_rnd(a, b, sh), bits);
}

}  // namespace dmvr
