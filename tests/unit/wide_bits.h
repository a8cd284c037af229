// Beats of any width for the RTL unit tests: ports above 64 bits are Verilator VlWide arrays of
// 32-bit words. Bits holds one beat LSB first; to_port/from_port move it to and from a port of
// any width; mask, sext and pick are the tests' field helpers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <type_traits>
#include <vector>

#include "dmvr/harness/random.h"

namespace dmvr::unit {

class Bits {
 public:
  explicit Bits(unsigned width) : width_(width), words_((width + 31) / 32, 0) {}
  unsigned width() const { return width_; }
  bool operator==(const Bits&) const = default;
  const std::vector<std::uint32_t>& words() const { return words_; }
  std::vector<std::uint32_t>& words() { return words_; }

  // Bits [pos, pos + n) = value (n <= 64, value masked to n bits).
  void put(unsigned pos, unsigned n, std::uint64_t value) {
    for (unsigned i = 0; i < n; ++i) {
      const unsigned b = pos + i;
      const std::uint32_t bit = std::uint32_t{1} << (b % 32);
      if ((value >> i) & 1) {
        words_[b / 32] |= bit;
      } else {
        words_[b / 32] &= ~bit;
      }
    }
  }
  std::uint64_t get(unsigned pos, unsigned n) const {
    std::uint64_t v = 0;
    for (unsigned i = 0; i < n; ++i) {
      const unsigned b = pos + i;
      v |= std::uint64_t{(words_[b / 32] >> (b % 32)) & 1u} << i;
    }
    return v;
  }

 private:
  unsigned width_;
  std::vector<std::uint32_t> words_;
};

template <class Port>
void to_port(Port& port, const Bits& bits) {
  if constexpr (std::is_integral_v<Port>) {
    port = static_cast<Port>(bits.get(0, bits.width()));
  } else {
    for (std::size_t i = 0; i < bits.words().size(); ++i) port.at(i) = bits.words()[i];
  }
}
template <class Port>
Bits from_port(const Port& port, unsigned width) {
  Bits bits(width);
  if constexpr (std::is_integral_v<Port>) {
    bits.put(0, width, static_cast<std::uint64_t>(port));
  } else {
    for (std::size_t i = 0; i < bits.words().size(); ++i) bits.words()[i] = port.at(i);
  }
  return bits;
}

// The low n bits of v (two's complement for negative v).
inline std::uint64_t mask(std::int64_t v, unsigned n) {
  return n >= 64 ? static_cast<std::uint64_t>(v)
                 : static_cast<std::uint64_t>(v) & ((std::uint64_t{1} << n) - 1);
}

// The n-bit field v sign-extended.
inline std::int64_t sext(std::uint64_t v, unsigned n) {
  const std::uint64_t half = std::uint64_t{1} << (n - 1);
  return static_cast<std::int64_t>((v ^ half) - half);
}

// One of `special` half of the time, else uniform in [lo, hi].
inline std::int64_t pick(dmvr::sim::Rng& rng, std::initializer_list<std::int64_t> special,
                         std::int64_t lo, std::int64_t hi) {
  const unsigned n = static_cast<unsigned>(special.size());
  const unsigned k = rng.below(2 * n);
  if (k < n) return *(special.begin() + k);
  return lo + static_cast<std::int64_t>(rng.next() % static_cast<std::uint64_t>(hi - lo + 1));
}

}  // namespace dmvr::unit
