// Exact floor and ceiling of an integer quotient: the clipping divider of DESIGN §2.1. Written
// as the restoring shift-subtract division the RTL's sequential divider performs (one quotient
// bit per step), since the datapath files use no `/` or `%`. Integers only.
#pragma once

#include <bit>
#include <cstdint>

namespace dmvr {

struct UnsignedQuotient {
  uint64_t quotient, remainder;
};

// n / d for d != 0, `bits` quotient bits, most significant bit first; needs n < d·2^bits (true
// for n < 2^bits). The bits of n above the quotient's are the initial remainder (below d).
constexpr UnsignedQuotient divide_restoring(uint64_t n, uint64_t d, int bits = 64) {
  uint64_t q = 0, r = bits >= 64 ? 0 : n >> bits;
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

// |n| / |d| in only as many steps as the quotient can have bits, bitlen(n) - bitlen(d) + 1
// (n < 2^bitlen(n) <= d·2^(bitlen(n) - bitlen(d) + 1)); the clipping runs six per ray.
constexpr UnsignedQuotient divide_magnitudes(int64_t n, int64_t d) {
  const uint64_t un = static_cast<uint64_t>(n < 0 ? -n : n);
  const uint64_t ud = static_cast<uint64_t>(d < 0 ? -d : d);
  const int bits = static_cast<int>(std::bit_width(un)) - static_cast<int>(std::bit_width(ud)) + 1;
  return divide_restoring(un, ud, bits > 0 ? bits : 0);
}

// floor(n / d) and ceil(n / d), d != 0, |n| and |d| below 2^62.
constexpr int64_t div_floor(int64_t n, int64_t d) {
  const bool negative = (n < 0) != (d < 0);
  const UnsignedQuotient u = divide_magnitudes(n, d);
  const int64_t q = static_cast<int64_t>(u.quotient);
  return negative ? -q - (u.remainder != 0) : q;
}

constexpr int64_t div_ceil(int64_t n, int64_t d) {
  const bool negative = (n < 0) != (d < 0);
  const UnsignedQuotient u = divide_magnitudes(n, d);
  const int64_t q = static_cast<int64_t>(u.quotient);
  return negative ? -q : q + (u.remainder != 0);
}

}  // namespace dmvr
