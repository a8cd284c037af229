// dmvr::sim::Rng: a small, portable, seeded random source for test stimulus (xoshiro256**,
// seeded through splitmix64). std:: distributions differ between standard libraries, so the
// harness does its own integer arithmetic: the same seed gives the same run everywhere.
#pragma once

#include <cstdint>

namespace dmvr::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& word : state_) {
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31);
    }
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, n), n >= 1 (multiply-shift; the bias is below 2^-32 for n < 2^32).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }

  // True with probability percent/100.
  bool percent(unsigned percent) { return below(100) < percent; }

  // Uniform value of `width` bits (1..64).
  std::uint64_t bits(unsigned width) {
    const std::uint64_t v = next();
    return width >= 64 ? v : (v & ((std::uint64_t{1} << width) - 1));
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4];
};

}  // namespace dmvr::sim
