// Fields of Verilator ports of any width: CData..QData up to 64 bits, VlWide<N> (32-bit words)
// above.
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>

namespace dmvr::sim {

// Bits [pos, pos + n) of a port, n <= 64.
template <class Port>
std::uint64_t port_bits(const Port& port, unsigned pos, unsigned n) {
  if constexpr (std::is_integral_v<Port>) {
    const std::uint64_t v = static_cast<std::uint64_t>(port) >> pos;
    return n >= 64 ? v : v & ((std::uint64_t{1} << n) - 1);
  } else {  // a VlWide of 32-bit words, a word's share at a time
    std::uint64_t v = 0;
    for (unsigned got = 0; got < n;) {
      const unsigned b = pos + got, off = b % 32, take = std::min(n - got, 32 - off);
      const std::uint64_t bits = (std::uint64_t{port.at(b / 32)} >> off) &
                                 ((std::uint64_t{1} << take) - 1);
      v |= bits << got;
      got += take;
    }
    return v;
  }
}

// Sets bits [pos, pos + n) of a port to value (masked to n bits), n <= 64.
template <class Port>
void set_port_bits(Port& port, unsigned pos, unsigned n, std::uint64_t value) {
  if constexpr (std::is_integral_v<Port>) {
    const std::uint64_t mask = (n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1) << pos;
    const std::uint64_t v = (static_cast<std::uint64_t>(port) & ~mask) | ((value << pos) & mask);
    port = static_cast<Port>(v);
  } else {  // a VlWide of 32-bit words, a word's share at a time
    for (unsigned done = 0; done < n;) {
      const unsigned b = pos + done, off = b % 32, take = std::min(n - done, 32 - off);
      const std::uint32_t mask =
          static_cast<std::uint32_t>(((std::uint64_t{1} << take) - 1) << off);
      const std::uint32_t bits = static_cast<std::uint32_t>((value >> done) << off);
      port.at(b / 32) = (port.at(b / 32) & ~mask) | (bits & mask);
      done += take;
    }
  }
}

// A field of n bits as a signed value.
inline std::int64_t sign_extend(std::uint64_t v, unsigned n) {
  const std::uint64_t half = std::uint64_t{1} << (n - 1);
  return static_cast<std::int64_t>((v ^ half) - half);
}

}  // namespace dmvr::sim
