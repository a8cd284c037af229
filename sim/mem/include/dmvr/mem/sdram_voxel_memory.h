// dmvr::sim::SdramVoxelMemory<V>: the RPU's memory port answered by the verilated
// dmvr_voxel_memory (hdl/mem; model V is verilated in the config's organisation, cubic8,
// dimm4, cubic64 or linear) on its simulated SDRAMs (dmvr/mem/sdram.h), with the same calls as
// dmvr::sim::IdealMemory, so the RPU's harness drives either alike:
//   req_ready(), rsp_valid(), rsp_tag(), rsp_words() (state only) and, at each edge,
//   step(req_fire, tag, base, rsp_fire).
// load() brings the memories up (the controllers' power-up sequence) and writes the stored
// volume (dmvr::VoxelLayout: one voxel more per axis) through the host write port, one
// word per cycle, or, with back_door, straight into the SDRAMs' rows (for studies, once the
// write path is proven by tests). Every SDRAM rule is checked at every edge; a violation throws
// dmvr::sim::SdramViolation naming the cycle, memory, bank, row and rule.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dmvr/error.h"
#include "dmvr/fixed/pipeline.h"
#include "dmvr/fixed/voxel_layout.h"
#include "dmvr/harness/ideal_memory.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/trace.h"
#include "dmvr/mem/sdram.h"

namespace dmvr::sim {

// dmvr_voxel_memory's AddrDepth and CacheWords (per memory), their defaults; rtl_renderer.cpp
// checks both against the verilated models.
constexpr unsigned kAddressFifoDepth = 8;
constexpr unsigned kCacheWords = 4;
constexpr unsigned kMaxMemories = 64;      // cubic64's

struct SdramMemoryConfig {
  MemoryOrganisation organisation = MemoryOrganisation::Cubic8;  // the model's (checked)
  SdramTiming timing;              // the parts' and the controllers' timing registers
  unsigned cas_latency = 2;
  unsigned t_refi = 1562;          // cycles between refreshes: 64 ms / 4096 rows at 100 MHz
  BankMap bank_map = BankMap::Linear;
  unsigned address_fifo_limit = kAddressFifoDepth;  // cfg_addr_limit_i: 1..kAddressFifoDepth
  bool word_cache = false;         // cfg_cache_i: each memory's word cache serves repeated reads
  bool back_door = false;
};

// Per memory (the first memories() of kMaxMemories): the controller's counters, the word
// cache's hits, and per bank the SDRAM's ACTIVEs and column accesses.
struct SdramMemoryCounters {
  std::array<std::uint64_t, kMaxMemories> row_hits{}, row_misses{}, refreshes{}, stall_cycles{},
      refresh_cycles{}, cache_hits{};
  std::array<std::vector<std::uint64_t>, kMaxMemories> bank_activates, bank_accesses;
  std::uint64_t load_cycles = 0;   // from the first write to the last in its SDRAM
};

// A controller's (or the voxel memory's) timing ports, from the part's timing.
template <class V>
void set_timing_ports(V& d, const SdramTiming& t, unsigned cas_latency, unsigned t_refi) {
  d.cfg_cas_latency_i = cas_latency;
  d.cfg_t_rcd_i = t.t_rcd;
  d.cfg_t_rp_i = t.t_rp;
  d.cfg_t_ras_i = t.t_ras_min;
  d.cfg_t_rc_i = t.t_rc;
  d.cfg_t_rrd_i = t.t_rrd;
  d.cfg_t_wr_i = t.t_wr;
  d.cfg_t_rfc_i = t.t_rfc;
  d.cfg_t_mrd_i = t.t_mrd;
  d.cfg_t_refi_i = t_refi;
  d.cfg_t_init_i = t.t_init;
}

// Memory m's pins (bank at 2m, address at 12m, data at data_bits·m): m = 0 for one controller.
template <class V>
SdramPins sdram_pins(const V& d, unsigned m, unsigned data_bits) {
  SdramPins pins;
  pins.cke = (d.sd_cke_o >> m) & 1;
  pins.cs_n = (d.sd_cs_n_o >> m) & 1;
  pins.ras_n = (d.sd_ras_n_o >> m) & 1;
  pins.cas_n = (d.sd_cas_n_o >> m) & 1;
  pins.we_n = (d.sd_we_n_o >> m) & 1;
  pins.ba = static_cast<unsigned>(port_bits(d.sd_ba_o, 2 * m, 2));
  pins.a = static_cast<unsigned>(port_bits(d.sd_a_o, 12 * m, 12));
  pins.dqm = static_cast<unsigned>(port_bits(d.sd_dqm_o, data_bits / 8 * m, data_bits / 8));
  pins.dq_o = port_bits(d.sd_dq_o, data_bits * m, data_bits);
  pins.dq_oe = (d.sd_dq_oe_o >> m) & 1;
  return pins;
}

template <class V>
class SdramVoxelMemory {
 public:
  using Words = IdealMemory::Words;
  // The host write's fields (wr_data_i).
  static constexpr unsigned kMemoryBits = 6, kRowBits = 12, kBankBits = 2, kColBits = 9;

  // `voxels` must outlive the memory; tag_bits and dim_bits are the RPU's.
  SdramVoxelMemory(const std::string& name, std::uint64_t seed, const VoxelMemory& voxels,
                   const SdramMemoryConfig& config, unsigned tag_bits, unsigned dim_bits,
                   TraceRequest trace = {})
      : voxels_(voxels), config_(config), tag_bits_(tag_bits), dim_bits_(dim_bits),
        layout_(layout_config(config), voxels.dims), memories_(layout_.memories()),
        word_bits_(layout_.word_bits()), sim_(name, seed, std::move(trace)) {
    V& d = sim_.dut();
    if (config.organisation == MemoryOrganisation::Linear && config.bank_map != BankMap::Linear) {
      throw Error(name + ": the linear baseline has no bank map (its rows follow the words)");
    }
    for (unsigned m = 0; m < memories_; ++m) {
      std::string memory_name = "m";  // (not "m" + ...: a GCC 12 -Wrestrict false positive)
      memory_name += std::to_string(m);
      sdrams_.push_back(std::make_unique<Sdram>(
          memory_name, SdramGeometry{4, 1u << kRowBits, 1u << kColBits, word_bits_},
          config.timing));
    }
    set_timing_ports(d, config.timing, config.cas_latency, config.t_refi);
    d.cfg_bank_map_i = config.bank_map == BankMap::Xy;
    // The layout's extent: blocks per axis, or the linear baseline's words per line and slice.
    const Vec3i& extent = config.organisation == MemoryOrganisation::Linear
                              ? layout_.local_dims()
                              : layout_.blocks();
    d.cfg_blocks_x_i = static_cast<unsigned>(extent[0]);
    d.cfg_blocks_y_i = static_cast<unsigned>(extent[1]);
    if (config.address_fifo_limit < 1 || config.address_fifo_limit > kAddressFifoDepth) {
      throw Error("address FIFO limit " + std::to_string(config.address_fifo_limit) +
                  ": must be 1.." + std::to_string(kAddressFifoDepth));
    }
    d.cfg_addr_limit_i = config.address_fifo_limit;
    d.cfg_cache_i = config.word_cache;
    d.req_valid_i = 0;
    d.rsp_ready_i = 0;
    d.wr_valid_i = 0;
    sim_.reset();  // the SDRAMs' clock starts after the controllers' reset
    const auto model_organisation = static_cast<MemoryOrganisation>(d.organisation_o);
    if (model_organisation != config.organisation || memories_ > kMaxMemories) {
      throw Error(name + ": the model is verilated for organisation " +
                  to_string(model_organisation) + ", not " + to_string(config.organisation));
    }
    frame_start_ = counters();
  }

  // Power-up, then the volume into the memories.
  void load() {
    V& d = sim_.dut();
    while (!d.ready_o) {
      edge();
      if (sim_.cycle() > 2ull * config_.timing.t_init + 10000) {
        fail(sim_.name(), sim_.cycle(), "the SDRAM controllers did not finish power-up");
      }
    }
    const std::uint64_t start = sim_.cycle();
    std::uint64_t written = 0;
    layout_.for_each_word(voxels_, [&](const WordLocation& w, std::uint64_t word) {
      ++written;
      if (config_.back_door) {
        sdrams_[w.memory]->poke(w.bank, w.row, w.column, word);
        return;
      }
      unsigned pos = 0;
      for (const auto& [value, bits] : std::array<std::pair<std::uint64_t, unsigned>, 5>{
               {{w.memory, kMemoryBits}, {w.bank, kBankBits}, {w.row, kRowBits},
                {w.column, kColBits}, {word, word_bits_}}}) {
        set_port_bits(d.wr_data_i, pos, bits, value);
        pos += bits;
      }
      d.wr_valid_i = 1;
      sim_.eval();
      while (!d.wr_ready_o) edge();
      edge();
      d.wr_valid_i = 0;
    });
    // Until the last write has left the address FIFOs for its SDRAM.
    const auto in_sdram = [&] {
      std::uint64_t words = 0;
      for (const auto& sdram : sdrams_) words += sdram->counters().write_words;
      return words;
    };
    const std::uint64_t deadline = sim_.cycle() + 100000;
    while (!config_.back_door && in_sdram() < written) {
      edge();
      if (sim_.cycle() > deadline) {
        fail(sim_.name(), sim_.cycle(), "volume download: writes did not reach the SDRAMs");
      }
    }
    load_cycles_ = sim_.cycle() - start;
  }

  bool req_ready() const { return sim_.dut().req_ready_o; }
  bool rsp_valid() const { return sim_.dut().rsp_valid_o; }
  std::uint64_t rsp_tag() const { return port_bits(sim_.dut().rsp_data_o, 0, tag_bits_); }
  const Words& rsp_words() const { return words_; }

  // The clock edge: what moved on the port (as both sides showed it before the edge).
  void step(bool req_fire, std::uint64_t tag, const Vec3i& base, bool rsp_fire) {
    V& d = sim_.dut();
    d.req_valid_i = req_fire;
    d.rsp_ready_i = rsp_fire;
    if (req_fire) {
      set_port_bits(d.req_data_i, 0, tag_bits_, tag);
      for (unsigned a = 0; a < 3; ++a) {
        set_port_bits(d.req_data_i, tag_bits_ + a * dim_bits_, dim_bits_,
                      static_cast<std::uint64_t>(base[a]));
      }
      set_port_bits(d.req_data_i, tag_bits_ + 3 * dim_bits_, kMemLevelBits, 0);
    }
    edge();
  }

  // Since reset (the controllers' counters wrap at 2^32).
  SdramMemoryCounters counters() const {
    SdramMemoryCounters c;
    c.load_cycles = load_cycles_;
    const V& d = sim_.dut();
    for (unsigned m = 0; m < memories_; ++m) {
      c.row_hits[m] = port_bits(d.row_hits_o, 32 * m, 32);
      c.row_misses[m] = port_bits(d.row_misses_o, 32 * m, 32);
      c.refreshes[m] = port_bits(d.refreshes_o, 32 * m, 32);
      c.stall_cycles[m] = port_bits(d.stall_cycles_o, 32 * m, 32);
      c.refresh_cycles[m] = port_bits(d.refresh_cycles_o, 32 * m, 32);
      c.cache_hits[m] = port_bits(d.cache_hits_o, 32 * m, 32);
      c.bank_activates[m] = sdrams_[m]->counters().bank_activates;
      c.bank_accesses[m] = sdrams_[m]->counters().bank_columns;
    }
    return c;
  }
  // Counting for a frame: frame_counters() are the counts since start_frame().
  void start_frame() { frame_start_ = counters(); }
  SdramMemoryCounters frame_counters() const {
    SdramMemoryCounters c = counters();
    const auto since = [](std::uint64_t now, std::uint64_t then) {
      return (now - then) & 0xffffffffu;  // modulo the counters' 32 bits
    };
    for (unsigned m = 0; m < memories_; ++m) {
      c.row_hits[m] = since(c.row_hits[m], frame_start_.row_hits[m]);
      c.row_misses[m] = since(c.row_misses[m], frame_start_.row_misses[m]);
      c.refreshes[m] = since(c.refreshes[m], frame_start_.refreshes[m]);
      c.stall_cycles[m] = since(c.stall_cycles[m], frame_start_.stall_cycles[m]);
      c.refresh_cycles[m] = since(c.refresh_cycles[m], frame_start_.refresh_cycles[m]);
      c.cache_hits[m] = since(c.cache_hits[m], frame_start_.cache_hits[m]);
      for (std::size_t b = 0; b < c.bank_activates[m].size(); ++b) {
        c.bank_activates[m][b] -= frame_start_.bank_activates[m][b];
        c.bank_accesses[m][b] -= frame_start_.bank_accesses[m][b];
      }
    }
    return c;
  }
  unsigned memories() const { return memories_; }
  const Sdram& sdram(unsigned m) const { return *sdrams_.at(m); }
  const VoxelLayout& layout() const { return layout_; }
  const SdramMemoryConfig& config() const { return config_; }
  std::uint64_t cycle() const { return sim_.cycle(); }

 private:
  static VoxelLayoutConfig layout_config(const SdramMemoryConfig& config) {
    VoxelLayoutConfig c;
    c.organisation = config.organisation;
    c.bank_map = config.bank_map;
    return c;
  }

  // One cycle: dq from the SDRAMs, the memory's outputs to their pins, the edge for all.
  void edge() {
    V& d = sim_.dut();
    for (unsigned m = 0; m < memories_; ++m) {
      set_port_bits(d.sd_dq_i, word_bits_ * m, word_bits_, sdrams_[m]->dq());
    }
    sim_.eval();
    for (unsigned m = 0; m < memories_; ++m) sdrams_[m]->clock(sdram_pins(d, m, word_bits_));
    sim_.rising_edge();
    for (unsigned i = 0; i < 8; ++i) {
      words_[i] = static_cast<std::uint32_t>(port_bits(d.rsp_data_o, tag_bits_ + 32 * i, 32));
    }
  }

  const VoxelMemory& voxels_;
  SdramMemoryConfig config_;
  unsigned tag_bits_, dim_bits_;
  VoxelLayout layout_;
  unsigned memories_, word_bits_;
  Clocked<V> sim_;
  std::vector<std::unique_ptr<Sdram>> sdrams_;
  Words words_{};
  std::uint64_t load_cycles_ = 0;
  SdramMemoryCounters frame_start_;
};

}  // namespace dmvr::sim
