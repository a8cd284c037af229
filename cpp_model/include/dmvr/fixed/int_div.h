// Exact floor and ceiling of an integer quotient: the clipping divider of DESIGN §2.1. Written
// as the restoring shift-subtract division the RTL's sequential divider performs (one quotient
// bit per step), since the datapath files use no `/` or `%`. Integers only.
#pragma once

#include <cstdint>

namespace dmvr {

struct UnsignedQuotient {
  uint64_t quotient, remainder;
};

// n / d for d != 0, `bits` quotient bits (n < 2^bits), most significant bit first.
constexpr UnsignedQuotient divide_restoring(uint64_t n, uint64_t d, int bits = 64) {
  uint64_t q = 0, r = 0;
  for (int i = bits - 1; i >= 0; --i) {
    r = (r << 1) | ((n >> i) & 1u);
    q <<= 1;
    if (r >= d) {
      r -= d;
      q |= 1u;
    }
  }
  return {q, r};
}

// floor(n / d) and ceil(n / d), d != 0, |n| and |d| below 2^62.
constexpr int64_t div_floor(int64_t n, int64_t d) {
  const bool negative = (n < 0) != (d < 0);
  const UnsignedQuotient u = divide_restoring(static_cast<uint64_t>(n < 0 ? -n : n),
                                              static_cast<uint64_t>(d < 0 ? -d : d));
  const int64_t q = static_cast<int64_t>(u.quotient);
  return negative ? -q - (u.remainder != 0) : q;
}

constexpr int64_t div_ceil(int64_t n, int64_t d) {
  const bool negative = (n < 0) != (d < 0);
  const UnsignedQuotient u = divide_restoring(static_cast<uint64_t>(n < 0 ? -n : n),
                                              static_cast<uint64_t>(d < 0 ? -d : d));
  const int64_t q = static_cast<int64_t>(u.quotient);
  return negative ? -q : q + (u.remainder != 0);
}

}  // namespace dmvr
