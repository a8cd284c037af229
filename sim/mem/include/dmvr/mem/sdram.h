// dmvr::sim::Sdram: a cycle-accurate SDR SDRAM on its pins (DESIGN §3, docs/interfaces.md §10).
// One object is what one controller's command bus reaches: the chips of a memory (or of a DIMM)
// in parallel, `data_bits` wide. Commands are decoded at every rising edge, read data leaves
// after the CAS latency of the mode register, rows are allocated when first written, and every
// rule below is checked as it happens: a violation throws SdramViolation naming the cycle, the
// memory, the bank, the row and the rule, so the run stops at the first one.
//
// Use, every cycle (one clock with the controller):
//   ctrl.dq_i = sdram.dq();  eval the controller;  pins = its outputs;
//   sdram.clock(pins);       and the controller's rising edge.
// dq() is what the SDRAM drives in the cycle before the coming edge (0 when it drives
// nothing); clock() takes what the controller drives in that cycle, sampled at the edge.
//
// Modelled: ACTIVE, READ and WRITE (with or without auto precharge, A10), PRECHARGE (one bank
// or all, A10), AUTO REFRESH, MODE REGISTER SET (burst length 1, 2, 4, 8, sequential or
// interleaved, CAS latency 2 or 3, burst or single writes), BURST TERMINATE, NOP and DESELECT;
// DQM with read latency 2 and write latency 0. CKE may be low only before the first command
// (the power-up wait counts edges with CKE high); power-down, self refresh and full-page
// bursts are reported as unsupported rather than modelled.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

#include "dmvr/harness/failure.h"

namespace dmvr::sim {

struct SdramGeometry {
  unsigned banks = 4;        // BA selects one, a power of two
  unsigned rows = 4096;      // row address A0.. at ACTIVE; one AUTO REFRESH refreshes one row
  unsigned columns = 512;    // column address A0.. at READ/WRITE (below A10), a power of two
  unsigned data_bits = 32;   // DQ width, 8..64 in bytes: one DQM bit per byte
};

// In clock cycles (the defaults: a PC100-class 64 Mbit part at 100 MHz, 10 ns per cycle).
struct SdramTiming {
  unsigned t_rcd = 2;             // ACTIVE to READ/WRITE, same bank (20 ns)
  unsigned t_rp = 2;              // PRECHARGE to ACTIVE or AUTO REFRESH (20 ns)
  unsigned t_ras_min = 5;         // ACTIVE to PRECHARGE, same bank (50 ns)
  unsigned t_ras_max = 12000;     // longest a row stays open (120 us)
  unsigned t_rc = 7;              // ACTIVE to ACTIVE, same bank (70 ns)
  unsigned t_rrd = 2;             // ACTIVE to ACTIVE, different banks (20 ns)
  unsigned t_wr = 2;              // last write data to PRECHARGE (20 ns)
  unsigned t_rfc = 7;             // AUTO REFRESH to any command (70 ns)
  unsigned t_mrd = 2;             // MODE REGISTER SET to any command
  std::uint64_t t_ref = 6400000;  // every row refreshed within this many cycles (64 ms)
  unsigned t_init = 10000;        // NOP cycles after power-up before the first command (100 us)
  unsigned init_refreshes = 2;    // AUTO REFRESHes the power-up sequence needs
};

// What the controller drives in one cycle (the standard SDR pin names; dq split in two).
struct SdramPins {
  bool cke = true;
  bool cs_n = true, ras_n = true, cas_n = true, we_n = true;
  unsigned ba = 0;
  unsigned a = 0;               // A0.. (A10: auto precharge at READ/WRITE, all banks at PRECHARGE)
  unsigned dqm = 0;             // one bit per byte of dq
  std::uint64_t dq_o = 0;
  bool dq_oe = false;
};

enum class SdramRule {
  Initialisation,     // power-up wait, PRECHARGE ALL, refreshes and MODE REGISTER SET first
  ModeRegister,       // an unsupported mode, or MODE REGISTER SET with a bank open
  Trcd, Trp, TrasMin, TrasMax, Trc, Trrd, Twr, Trfc, Tmrd,
  Refresh,            // a row not refreshed within t_ref
  ActivateOpenBank,   // ACTIVE to a bank with a row open
  AccessClosedBank,   // READ or WRITE to a bank without an open row (or closing by auto precharge)
  RefreshBankOpen,    // AUTO REFRESH with a bank open
  BusContention,      // controller drives dq while the SDRAM does (or did, the cycle before)
  WriteDataUndriven,  // a write data cycle with dq_oe low and a byte not masked
  Address,            // row or column outside the geometry
  Unsupported,        // CKE low after power-up, a full-page burst
};

const char* rule_name(SdramRule rule);

class SdramViolation : public Failure {
 public:
  SdramViolation(const std::string& memory, std::uint64_t cycle, int bank, long row,
                 SdramRule rule, const std::string& what);
  std::uint64_t cycle;
  int bank;   // -1: not about one bank
  long row;   // -1: no row concerned
  SdramRule rule;
};

struct SdramCounters {
  std::uint64_t activates = 0, precharges = 0, refreshes = 0, mode_sets = 0;
  std::uint64_t read_words = 0, write_words = 0;  // beats on dq (masked ones included)
  std::uint64_t unwritten_reads = 0;              // words read that were never written
  std::vector<std::uint64_t> bank_activates, bank_columns;  // per bank: ACTIVE, READ + WRITE
};

class Sdram {
 public:
  // `name` identifies the memory in violations ("m3", "dimm1").
  Sdram(std::string name, const SdramGeometry& geometry, const SdramTiming& timing);

  std::uint64_t dq() const { return drive_value_; }
  bool dq_driven() const { return drive_mask_ != 0; }
  void clock(const SdramPins& pins);

  // The value a word reads as before it is written (so that reliance on it shows).
  static constexpr std::uint64_t kUnwritten = 0xdeadbeefdeadbeefULL;

  // Back door, for studies once the write path is proven: no timing, no counters.
  void poke(unsigned bank, unsigned row, unsigned column, std::uint64_t value);
  std::uint64_t peek(unsigned bank, unsigned row, unsigned column) const;

  std::uint64_t cycle() const { return static_cast<std::uint64_t>(now_); }  // edges so far
  bool initialised() const { return init_ == Init::Done; }
  unsigned cas_latency() const { return cas_latency_; }
  unsigned burst_length() const { return burst_length_; }
  std::size_t allocated_rows() const { return storage_.size(); }
  const SdramCounters& counters() const { return counters_; }
  const SdramGeometry& geometry() const { return geometry_; }
  const SdramTiming& timing() const { return timing_; }
  const std::string& name() const { return name_; }

 private:
  static constexpr std::int64_t kNever = -(std::int64_t{1} << 40);

  struct Bank {
    bool open = false;
    unsigned row = 0;
    std::int64_t activated = kNever;       // edge of the last ACTIVE
    std::int64_t precharged = kNever;      // edge the last precharge began (tRP from there)
    std::int64_t auto_precharge = -1;      // edge an auto precharge begins, -1: none pending
    std::int64_t last_write = kNever;      // edge of the last write data beat
  };
  struct Beat {                            // one word of a burst, at its edge on dq
    std::int64_t edge;
    unsigned bank, row, column;
    bool write;
  };
  struct Row {
    std::vector<std::uint64_t> words;
    std::vector<bool> written;
  };
  enum class Init { Wait, Precharged, Done };

  [[noreturn]] void violate(SdramRule rule, int bank, long row, const std::string& what) const;
  void require_gap(std::int64_t since, unsigned gap, SdramRule rule, int bank, long row,
                   const char* what) const;
  void command(const SdramPins& pins);
  void activate(unsigned bank, unsigned row);
  void read_write(unsigned bank, unsigned column, bool write, bool auto_precharge);
  void precharge(unsigned bank);
  void refresh();
  void mode_register_set(unsigned a);
  void move_data(const SdramPins& pins);
  void advance_banks();
  void cancel_beats(std::int64_t from_edge, int bank, bool reads, bool writes);
  unsigned burst_column(unsigned start, unsigned i) const;
  std::uint64_t byte_mask(unsigned dqm) const;
  Row& allocate(unsigned bank, unsigned row);
  const Row* find(unsigned bank, unsigned row) const;

  std::string name_;
  SdramGeometry geometry_;
  SdramTiming timing_;
  std::uint64_t data_mask_;

  std::int64_t now_ = 0;                   // the edge being processed, then edges so far
  Init init_ = Init::Wait;
  std::uint64_t powered_ = 0;              // edges with CKE high so far, in the power-up wait
  unsigned init_refreshes_ = 0;
  bool mode_set_ = false;
  unsigned cas_latency_ = 0, burst_length_ = 0;
  bool interleaved_ = false, single_writes_ = false;
  std::int64_t last_activate_ = kNever, last_refresh_ = kNever, last_mode_set_ = kNever;
  std::vector<Bank> banks_;
  std::deque<Beat> beats_;                 // scheduled data beats, in edge order
  unsigned dqm_last_ = 0;                  // DQM at the previous edge (read latency 2)
  std::uint64_t drive_value_ = 0, drive_mask_ = 0;  // what dq carries before the next edge
  std::int64_t last_driven_ = kNever;      // last edge the SDRAM drove dq for
  std::vector<std::int64_t> refreshed_;    // per row, the edge of its last refresh
  unsigned refresh_row_ = 0;               // the next row AUTO REFRESH refreshes
  std::unordered_map<std::uint64_t, Row> storage_;  // by bank * rows + row
  SdramCounters counters_;
};

}  // namespace dmvr::sim
