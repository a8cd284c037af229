// The host's side of dmvr_rpu's register port (docs/interfaces.md §8.9) on a verilated model:
// a 32-bit word per cycle, read back the cycle after its address; register r is words 2r
// (bits 31..0) and 2r + 1 (bits 63..32).
#pragma once

#include <cstdint>

#include "dmvr/harness/simulation.h"

namespace dmvr::rpu {

template <class V>
void write_word(sim::Clocked<V>& rpu, unsigned address, std::uint32_t value) {
  rpu->reg_we_i = 1;
  rpu->reg_addr_i = address;
  rpu->reg_wdata_i = value;
  rpu.tick();
  rpu->reg_we_i = 0;
}

template <class V>
std::uint32_t read_word(sim::Clocked<V>& rpu, unsigned address) {
  rpu->reg_addr_i = address;
  rpu.tick();
  return rpu->reg_rdata_o;
}

template <class V>
void write_register(sim::Clocked<V>& rpu, unsigned index, std::uint64_t value) {
  write_word(rpu, 2 * index, static_cast<std::uint32_t>(value));
  write_word(rpu, 2 * index + 1, static_cast<std::uint32_t>(value >> 32));
}

template <class V>
std::uint64_t read_register(sim::Clocked<V>& rpu, unsigned index) {
  return read_word(rpu, 2 * index) | std::uint64_t{read_word(rpu, 2 * index + 1)} << 32;
}

}  // namespace dmvr::rpu
