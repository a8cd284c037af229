// The cycle-accurate SDRAM of sdram.h: command decode, bank state, data beats and the rules.
#include "dmvr/mem/sdram.h"

#include <algorithm>
#include <stdexcept>

namespace dmvr::sim {

namespace {

bool is_power_of_two(unsigned v) { return v != 0 && (v & (v - 1)) == 0; }

constexpr unsigned kA10 = 1u << 10;

}  // namespace

const char* rule_name(SdramRule rule) {
  switch (rule) {
    case SdramRule::Initialisation: return "initialisation";
    case SdramRule::ModeRegister: return "mode register";
    case SdramRule::Trcd: return "tRCD";
    case SdramRule::Trp: return "tRP";
    case SdramRule::TrasMin: return "tRAS min";
    case SdramRule::TrasMax: return "tRAS max";
    case SdramRule::Trc: return "tRC";
    case SdramRule::Trrd: return "tRRD";
    case SdramRule::Twr: return "tWR";
    case SdramRule::Trfc: return "tRFC";
    case SdramRule::Tmrd: return "tMRD";
    case SdramRule::Refresh: return "refresh";
    case SdramRule::ActivateOpenBank: return "activate of an open bank";
    case SdramRule::AccessClosedBank: return "access to a closed bank";
    case SdramRule::RefreshBankOpen: return "refresh with a bank open";
    case SdramRule::BusContention: return "data-bus contention";
    case SdramRule::WriteDataUndriven: return "write data not driven";
    case SdramRule::Address: return "address";
    case SdramRule::Unsupported: return "unsupported";
  }
  return "?";
}

namespace {

std::string where(int bank, long row) {
  std::string s;
  if (bank >= 0) s += "bank " + std::to_string(bank) + " ";
  if (row >= 0) s += "row " + std::to_string(row) + " ";
  return s;
}

}  // namespace

SdramViolation::SdramViolation(const std::string& memory, std::uint64_t cycle_, int bank_,
                               long row_, SdramRule rule_, const std::string& what)
    : Failure("sdram " + memory + ": cycle " + std::to_string(cycle_) + ": " +
              where(bank_, row_) + rule_name(rule_) + ": " + what),
      cycle(cycle_), bank(bank_), row(row_), rule(rule_) {}

Sdram::Sdram(std::string name, const SdramGeometry& geometry, const SdramTiming& timing)
    : name_(std::move(name)), geometry_(geometry), timing_(timing) {
  const SdramGeometry& g = geometry_;
  if (!is_power_of_two(g.banks) || !is_power_of_two(g.columns) || g.columns > 1024 ||
      g.rows == 0 || g.data_bits < 8 || g.data_bits > 64 || g.data_bits % 8 != 0) {
    throw std::invalid_argument("sdram " + name_ +
                                ": geometry needs banks and columns (<= 1024) powers of two, "
                                "rows > 0 and 8..64 data bits in bytes");
  }
  if (timing_.t_rc < timing_.t_ras_min || timing_.t_ras_max < timing_.t_ras_min ||
      timing_.t_ref == 0) {
    throw std::invalid_argument("sdram " + name_ + ": timing needs t_ras_min <= t_rc, "
                                "t_ras_min <= t_ras_max and t_ref > 0");
  }
  data_mask_ = g.data_bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << g.data_bits) - 1;
  banks_.resize(g.banks);
  counters_.bank_activates.assign(g.banks, 0);
  counters_.bank_columns.assign(g.banks, 0);
  refreshed_.assign(g.rows, 0);
}

void Sdram::violate(SdramRule rule, int bank, long row, const std::string& what) const {
  throw SdramViolation(name_, static_cast<std::uint64_t>(now_), bank, row, rule, what);
}

void Sdram::require_gap(std::int64_t since, unsigned gap, SdramRule rule, int bank, long row,
                        const char* what) const {
  if (now_ - since < static_cast<std::int64_t>(gap)) {
    violate(rule, bank, row, std::string(what) + " " + std::to_string(now_ - since) +
                                 " cycles after, needs " + std::to_string(gap));
  }
}

void Sdram::clock(const SdramPins& pins) {
  if (init_ == Init::Wait) {
    powered_ = pins.cke ? powered_ + 1 : 0;
  } else if (!pins.cke) {
    violate(SdramRule::Unsupported, -1, -1,
            "CKE low after power-up (power-down and self refresh are not modelled)");
  }
  if (init_ != Init::Wait &&
      now_ - refreshed_[refresh_row_] > static_cast<std::int64_t>(timing_.t_ref)) {
    violate(SdramRule::Refresh, -1, refresh_row_,
            "not refreshed for " + std::to_string(now_ - refreshed_[refresh_row_]) +
                " cycles, t_ref " + std::to_string(timing_.t_ref));
  }
  advance_banks();
  if (pins.cke && !pins.cs_n) command(pins);
  move_data(pins);
  ++now_;
}

// Auto precharges that begin at this edge; rows open longer than t_ras_max.
void Sdram::advance_banks() {
  for (unsigned b = 0; b < banks_.size(); ++b) {
    Bank& bank = banks_[b];
    if (bank.auto_precharge == now_) {
      bank.open = false;
      bank.auto_precharge = -1;
      bank.precharged = now_;
      ++counters_.precharges;
    }
    if (bank.open && now_ - bank.activated > static_cast<std::int64_t>(timing_.t_ras_max)) {
      violate(SdramRule::TrasMax, static_cast<int>(b), bank.row,
              "row open " + std::to_string(now_ - bank.activated) + " cycles, t_ras_max " +
                  std::to_string(timing_.t_ras_max));
    }
  }
}

void Sdram::command(const SdramPins& pins) {
  const unsigned code = (pins.ras_n ? 4u : 0u) | (pins.cas_n ? 2u : 0u) | (pins.we_n ? 1u : 0u);
  if (code == 7) return;  // NOP
  if (init_ == Init::Wait && powered_ <= timing_.t_init) {
    violate(SdramRule::Initialisation, -1, -1,
            "command after " + std::to_string(powered_ - 1) + " of the " +
                std::to_string(timing_.t_init) + " power-up NOP cycles with CKE high");
  }
  require_gap(last_refresh_, timing_.t_rfc, SdramRule::Trfc, -1, -1, "command");
  require_gap(last_mode_set_, timing_.t_mrd, SdramRule::Tmrd, -1, -1, "command");
  const bool precharge_all = code == 2 && (pins.a & kA10);
  if (init_ == Init::Wait && !precharge_all) {
    violate(SdramRule::Initialisation, -1, -1, "the first command must be PRECHARGE ALL");
  }
  if (init_ != Init::Done && (code == 3 || code == 5 || code == 4 || code == 6)) {
    violate(SdramRule::Initialisation, pins.ba, -1,
            "ACTIVE, READ, WRITE or BURST TERMINATE before the power-up sequence "
            "(PRECHARGE ALL, " + std::to_string(timing_.init_refreshes) +
                " AUTO REFRESH, MODE REGISTER SET) is complete");
  }
  const unsigned bank = pins.ba & (geometry_.banks - 1);
  switch (code) {
    case 3: activate(bank, pins.a); break;
    case 5: read_write(bank, pins.a & (geometry_.columns - 1), false, pins.a & kA10); break;
    case 4: read_write(bank, pins.a & (geometry_.columns - 1), true, pins.a & kA10); break;
    case 2:
      if (precharge_all) {
        for (unsigned b = 0; b < banks_.size(); ++b) precharge(b);
        if (init_ == Init::Wait) {
          init_ = Init::Precharged;
          std::fill(refreshed_.begin(), refreshed_.end(), now_);
        }
      } else {
        precharge(bank);
      }
      break;
    case 1: refresh(); break;
    case 0: mode_register_set(pins.a); break;
    case 6:  // BURST TERMINATE: reads end CL - 1 beats on, writes now
      cancel_beats(now_ + cas_latency_, -1, true, false);
      cancel_beats(now_, -1, false, true);
      break;
  }
  if (init_ == Init::Precharged && mode_set_ && init_refreshes_ >= timing_.init_refreshes) {
    init_ = Init::Done;
  }
}

void Sdram::activate(unsigned b, unsigned row) {
  Bank& bank = banks_[b];
  const int bi = static_cast<int>(b);
  if (row >= geometry_.rows) {
    violate(SdramRule::Address, bi, row, "row outside the " + std::to_string(geometry_.rows));
  }
  if (bank.open || bank.auto_precharge >= 0) {
    violate(SdramRule::ActivateOpenBank, bi, row,
            "row " + std::to_string(bank.row) +
                (bank.open && bank.auto_precharge < 0 ? " is open" : " is auto-precharging"));
  }
  require_gap(bank.precharged, timing_.t_rp, SdramRule::Trp, bi, row, "ACTIVE");
  require_gap(bank.activated, timing_.t_rc, SdramRule::Trc, bi, row, "ACTIVE");
  require_gap(last_activate_, timing_.t_rrd, SdramRule::Trrd, bi, row,
              "ACTIVE after another bank's");
  bank.open = true;
  bank.row = row;
  bank.activated = last_activate_ = now_;
  ++counters_.activates;
  ++counters_.bank_activates[b];
}

void Sdram::read_write(unsigned b, unsigned column, bool write, bool auto_precharge) {
  Bank& bank = banks_[b];
  const int bi = static_cast<int>(b);
  if (!bank.open || bank.auto_precharge >= 0) {
    violate(SdramRule::AccessClosedBank, bi, bank.open ? bank.row : -1,
            std::string(write ? "WRITE" : "READ") +
                (bank.open ? " while auto-precharging" : " without an open row"));
  }
  require_gap(bank.activated, timing_.t_rcd, SdramRule::Trcd, bi, bank.row,
              write ? "WRITE" : "READ");
  // A new column command ends the bursts in flight: writes at once, reads where its own
  // data would start (READ) or at once (WRITE: its data takes the bus).
  cancel_beats(now_, -1, false, true);
  cancel_beats(write ? now_ : now_ + cas_latency_, -1, true, false);
  ++counters_.bank_columns[b];
  const unsigned beats = write && single_writes_ ? 1 : burst_length_;
  const std::int64_t first = write ? now_ : now_ + cas_latency_;
  for (unsigned i = 0; i < beats; ++i) {
    beats_.push_back({first + i, b, bank.row, burst_column(column, i), write});
  }
  if (auto_precharge) {
    // Reads precharge from the edge after the last column is taken, writes t_wr after the
    // last data; tRAS must have passed by then.
    bank.auto_precharge = write ? now_ + beats - 1 + timing_.t_wr : now_ + beats;
    if (bank.auto_precharge - bank.activated < static_cast<std::int64_t>(timing_.t_ras_min)) {
      violate(SdramRule::TrasMin, bi, bank.row,
              "auto precharge " + std::to_string(bank.auto_precharge - bank.activated) +
                  " cycles after ACTIVE, needs " + std::to_string(timing_.t_ras_min));
    }
  }
}

void Sdram::precharge(unsigned b) {
  Bank& bank = banks_[b];
  const int bi = static_cast<int>(b);
  if (bank.auto_precharge >= 0) {
    violate(SdramRule::AccessClosedBank, bi, bank.row, "PRECHARGE while auto-precharging");
  }
  if (!bank.open) return;  // precharging an idle bank is a NOP
  require_gap(bank.activated, timing_.t_ras_min, SdramRule::TrasMin, bi, bank.row,
              "PRECHARGE");
  // Write data at this edge and after is ignored; tWR counts from the last data written.
  cancel_beats(now_, bi, false, true);
  require_gap(bank.last_write, timing_.t_wr, SdramRule::Twr, bi, bank.row,
              "PRECHARGE after write data");
  cancel_beats(now_ + cas_latency_, bi, true, false);
  bank.open = false;
  bank.precharged = now_;
  ++counters_.precharges;
}

void Sdram::refresh() {
  for (unsigned b = 0; b < banks_.size(); ++b) {
    const Bank& bank = banks_[b];
    if (bank.open || bank.auto_precharge >= 0) {
      violate(SdramRule::RefreshBankOpen, static_cast<int>(b), bank.row, "AUTO REFRESH");
    }
    require_gap(bank.precharged, timing_.t_rp, SdramRule::Trp, static_cast<int>(b), -1,
                "AUTO REFRESH");
  }
  if (init_ == Init::Precharged) ++init_refreshes_;
  refreshed_[refresh_row_] = now_;
  refresh_row_ = (refresh_row_ + 1) % geometry_.rows;
  last_refresh_ = now_;
  ++counters_.refreshes;
}

void Sdram::mode_register_set(unsigned a) {
  for (unsigned b = 0; b < banks_.size(); ++b) {
    const Bank& bank = banks_[b];
    if (bank.open || bank.auto_precharge >= 0) {
      violate(SdramRule::ModeRegister, static_cast<int>(b), bank.row,
              "MODE REGISTER SET with a bank open");
    }
    require_gap(bank.precharged, timing_.t_rp, SdramRule::Trp, static_cast<int>(b), -1,
                "MODE REGISTER SET");
  }
  const unsigned bl = a & 7, cl = (a >> 4) & 7, op = (a >> 7) & 3;
  if (bl == 7) violate(SdramRule::Unsupported, -1, -1, "full-page bursts are not modelled");
  if (bl > 3) violate(SdramRule::ModeRegister, -1, -1, "reserved burst length code " +
                                                          std::to_string(bl));
  if (cl != 2 && cl != 3) {
    violate(SdramRule::ModeRegister, -1, -1, "CAS latency " + std::to_string(cl) +
                                                 " (2 or 3)");
  }
  if (op != 0) violate(SdramRule::ModeRegister, -1, -1, "operating mode A8..A7 must be 0");
  burst_length_ = 1u << bl;
  interleaved_ = (a >> 3) & 1;
  cas_latency_ = cl;
  single_writes_ = (a >> 9) & 1;
  mode_set_ = true;
  last_mode_set_ = now_;
  ++counters_.mode_sets;
}

// The column of beat i of a burst: it wraps inside the burst-aligned block of columns.
unsigned Sdram::burst_column(unsigned start, unsigned i) const {
  const unsigned span = burst_length_ - 1;
  const unsigned offset = interleaved_ ? ((start & span) ^ i) : ((start + i) & span);
  return (start & ~span) | offset;
}

std::uint64_t Sdram::byte_mask(unsigned dqm) const {
  std::uint64_t mask = 0;
  for (unsigned byte = 0; byte < geometry_.data_bits / 8; ++byte) {
    if (!((dqm >> byte) & 1)) mask |= std::uint64_t{0xff} << (8 * byte);
  }
  return mask;
}

void Sdram::cancel_beats(std::int64_t from_edge, int bank, bool reads, bool writes) {
  std::erase_if(beats_, [&](const Beat& beat) {
    return beat.edge >= from_edge && (bank < 0 || beat.bank == static_cast<unsigned>(bank)) &&
           (beat.write ? writes : reads);
  });
}

// Data at this edge (write beats, contention), then what dq carries before the next edge.
void Sdram::move_data(const SdramPins& pins) {
  if (pins.dq_oe && (drive_mask_ != 0 || last_driven_ == now_ - 1)) {
    violate(SdramRule::BusContention, -1, -1,
            drive_mask_ != 0 ? "controller and SDRAM drive dq in the same cycle"
                             : "controller drives dq the cycle after SDRAM read data "
                               "(one turnaround cycle needed)");
  }
  if (drive_mask_ != 0) last_driven_ = now_;
  while (!beats_.empty() && beats_.front().edge <= now_) {
    const Beat beat = beats_.front();
    beats_.pop_front();
    if (!beat.write || beat.edge < now_) continue;  // read beats left at the last edge
    ++counters_.write_words;
    const std::uint64_t bytes = byte_mask(pins.dqm);
    if (bytes == 0) continue;
    if (!pins.dq_oe) {
      violate(SdramRule::WriteDataUndriven, static_cast<int>(beat.bank), beat.row,
              "column " + std::to_string(beat.column));
    }
    Row& row = allocate(beat.bank, beat.row);
    row.words[beat.column] = (row.words[beat.column] & ~bytes) | (pins.dq_o & bytes);
    row.written[beat.column] = true;
    banks_[beat.bank].last_write = now_;
  }
  drive_value_ = drive_mask_ = 0;
  if (!beats_.empty() && !beats_.front().write && beats_.front().edge == now_ + 1) {
    const Beat& beat = beats_.front();
    ++counters_.read_words;
    const Row* row = find(beat.bank, beat.row);
    std::uint64_t word = kUnwritten & data_mask_;
    if (row && row->written[beat.column]) {
      word = row->words[beat.column];
    } else {
      ++counters_.unwritten_reads;
    }
    drive_mask_ = byte_mask(dqm_last_);  // DQM two edges before the data's edge
    drive_value_ = word & drive_mask_;
  }
  dqm_last_ = pins.dqm;
}

Sdram::Row& Sdram::allocate(unsigned bank, unsigned row) {
  Row& r = storage_[std::uint64_t{bank} * geometry_.rows + row];
  if (r.words.empty()) {
    r.words.assign(geometry_.columns, kUnwritten & data_mask_);
    r.written.assign(geometry_.columns, false);
  }
  return r;
}

const Sdram::Row* Sdram::find(unsigned bank, unsigned row) const {
  const auto it = storage_.find(std::uint64_t{bank} * geometry_.rows + row);
  return it == storage_.end() ? nullptr : &it->second;
}

void Sdram::poke(unsigned bank, unsigned row, unsigned column, std::uint64_t value) {
  if (bank >= geometry_.banks || row >= geometry_.rows || column >= geometry_.columns) {
    throw std::out_of_range("sdram " + name_ + ": poke outside the geometry");
  }
  Row& r = allocate(bank, row);
  r.words[column] = value & data_mask_;
  r.written[column] = true;
}

std::uint64_t Sdram::peek(unsigned bank, unsigned row, unsigned column) const {
  if (bank >= geometry_.banks || row >= geometry_.rows || column >= geometry_.columns) {
    throw std::out_of_range("sdram " + name_ + ": peek outside the geometry");
  }
  const Row* r = find(bank, row);
  return r && r->written[column] ? r->words[column] : kUnwritten & data_mask_;
}

}  // namespace dmvr::sim
