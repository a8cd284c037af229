// The simulated SDRAM's own tests (sim/mem/include/dmvr/mem/sdram.h): every rule it checks is
// broken once by a sequence that must be reported as exactly that rule, next to the legal
// sequence one cycle later that must pass; data moves with the CAS latency, burst order and DQM
// of the mode register; and random legal traffic from an independent scheduler, with refresh
// at a random phase over many refresh periods, never trips a rule and reads back what it wrote.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"
#include "dmvr/mem/sdram.h"

namespace {

using dmvr::sim::Sdram;
using dmvr::sim::SdramGeometry;
using dmvr::sim::SdramPins;
using dmvr::sim::SdramRule;
using dmvr::sim::SdramTiming;
using dmvr::sim::SdramViolation;

constexpr unsigned kA10 = 1u << 10;

// A small part for the tests: the default timing, few rows, a short power-up wait.
SdramGeometry small_geometry() { return {4, 16, 32, 32}; }
SdramTiming test_timing() {
  SdramTiming t;
  t.t_init = 20;
  t.t_rc = 9;  // above t_ras_min + t_rp, so tRC is its own rule
  return t;
}

// MODE REGISTER SET operand: burst length code, interleaved, CAS latency, single writes.
unsigned mode(unsigned burst_length, unsigned cas_latency, bool interleaved = false,
              bool single_writes = false) {
  unsigned bl_code = 0;
  while ((1u << bl_code) < burst_length) ++bl_code;
  return bl_code | (interleaved ? 8u : 0u) | cas_latency << 4 | (single_writes ? 1u << 9 : 0u);
}

SdramPins command(bool ras, bool cas, bool we, unsigned ba = 0, unsigned a = 0) {
  SdramPins p;
  p.cs_n = false;
  p.ras_n = !ras;
  p.cas_n = !cas;
  p.we_n = !we;
  p.ba = ba;
  p.a = a;
  return p;
}
SdramPins nop() { return SdramPins{}; }
SdramPins act(unsigned bank, unsigned row) { return command(true, false, false, bank, row); }
SdramPins rd(unsigned bank, unsigned col, bool ap = false) {
  return command(false, true, false, bank, col | (ap ? kA10 : 0));
}
SdramPins wr(unsigned bank, unsigned col, bool ap = false) {
  return command(false, true, true, bank, col | (ap ? kA10 : 0));
}
SdramPins pre(unsigned bank) { return command(true, false, true, bank, 0); }
SdramPins pre_all() { return command(true, false, true, 0, kA10); }
SdramPins ref() { return command(true, true, false); }
SdramPins mrs(unsigned a) { return command(true, true, true, 0, a); }
SdramPins bst() { return command(false, false, true); }

// Drives one SDRAM cycle by cycle: a command per cycle, write data at the edges it is due,
// and what the SDRAM drives recorded per edge.
class Bus {
 public:
  explicit Bus(Sdram& sdram) : sdram_(sdram) {}

  // One cycle ending in an edge: `pins` plus the write data due at that edge.
  void cycle(SdramPins pins = nop()) {
    const std::int64_t e = edge();
    if (const auto it = data_.find(e); it != data_.end()) {
      pins.dq_o = it->second;
      pins.dq_oe = true;
      data_.erase(it);
    }
    pins.dqm |= dqm_.count(e) ? dqm_[e] : 0;
    if (sdram_.dq_driven()) read_[e] = sdram_.dq();
    sdram_.clock(pins);
  }
  void nops(unsigned n) {
    for (unsigned i = 0; i < n; ++i) cycle();
  }
  // WRITE at the next edge with `words` as its burst (one per edge from there).
  void write(unsigned bank, unsigned col, const std::vector<std::uint64_t>& words,
             bool ap = false) {
    for (std::size_t i = 0; i < words.size(); ++i) data_[edge() + static_cast<int>(i)] = words[i];
    cycle(wr(bank, col, ap));
  }
  void mask_at(std::int64_t e, unsigned dqm) { dqm_[e] = dqm; }
  // The word the SDRAM drove for edge e, if it drove one.
  std::optional<std::uint64_t> read_at(std::int64_t e) const {
    const auto it = read_.find(e);
    if (it == read_.end()) return std::nullopt;
    return it->second;
  }
  std::int64_t edge() const { return static_cast<std::int64_t>(sdram_.cycle()); }

  // The power-up sequence: the wait, PRECHARGE ALL, the refreshes, then the mode.
  void power_up(unsigned mode_bits) {
    const SdramTiming& t = sdram_.timing();
    nops(t.t_init);
    cycle(pre_all());
    nops(t.t_rp - 1);
    for (unsigned i = 0; i < t.init_refreshes; ++i) {
      cycle(ref());
      nops(t.t_rfc - 1);
    }
    cycle(mrs(mode_bits));
    nops(t.t_mrd - 1);
  }

 private:
  Sdram& sdram_;
  std::map<std::int64_t, std::uint64_t> data_, read_;
  std::map<std::int64_t, unsigned> dqm_;
};

// Runs `sequence` on a powered-up SDRAM; returns the rule it broke, or nullopt.
std::optional<SdramRule> broken_rule(const std::function<void(Bus&)>& sequence,
                                     SdramTiming timing = test_timing(),
                                     unsigned mode_bits = mode(1, 2),
                                     bool power_up = true) {
  Sdram sdram("m0", small_geometry(), timing);
  Bus bus(sdram);
  try {
    if (power_up) bus.power_up(mode_bits);
    sequence(bus);
  } catch (const SdramViolation& v) {
    return v.rule;
  }
  return std::nullopt;
}

// Each rule: the sequence with gap g breaks it below the minimum and passes at it.
struct GapCase {
  const char* name;
  SdramRule rule;
  unsigned minimum;                              // the smallest legal gap
  std::function<void(Bus&, unsigned gap)> run;   // issue the two commands `gap` cycles apart
};

void PrintTo(const GapCase& c, std::ostream* os) { *os << c.name; }

class GapRule : public testing::TestWithParam<GapCase> {};

TEST_P(GapRule, ReportedBelowTheMinimumOnly) {
  const GapCase& c = GetParam();
  ASSERT_GE(c.minimum, 1u);
  EXPECT_EQ(broken_rule([&](Bus& bus) { c.run(bus, c.minimum - 1); }), c.rule)
      << c.name << " one cycle short";
  EXPECT_EQ(broken_rule([&](Bus& bus) { c.run(bus, c.minimum); }), std::nullopt)
      << c.name << " at its minimum";
}

// `first`, gap - 1 NOPs, `second` (gap >= 1; gap 0 puts nothing between them but is one cycle,
// so both must be one command: the tests use gap >= 1 only where gap - 1 is the short case).
void apart(Bus& bus, const SdramPins& first, unsigned gap, const SdramPins& second) {
  bus.cycle(first);
  bus.nops(gap - 1);
  bus.cycle(second);
}

const SdramTiming kT = test_timing();

INSTANTIATE_TEST_SUITE_P(
    Sdram, GapRule,
    testing::Values(
        GapCase{"tRCD", SdramRule::Trcd, kT.t_rcd,
                [](Bus& b, unsigned g) { apart(b, act(1, 3), g, rd(1, 0)); }},
        GapCase{"tRCD write", SdramRule::Trcd, kT.t_rcd,
                [](Bus& b, unsigned g) {
                  b.cycle(act(1, 3));
                  b.nops(g - 1);
                  b.write(1, 0, {7});
                }},
        GapCase{"tRP", SdramRule::Trp, kT.t_rp,
                [](Bus& b, unsigned g) {
                  b.cycle(act(2, 1));
                  b.nops(kT.t_rc);  // so that tRC is met whatever the gap
                  apart(b, pre(2), g, act(2, 1));
                }},
        GapCase{"tRP before refresh", SdramRule::Trp, kT.t_rp,
                [](Bus& b, unsigned g) {
                  b.cycle(act(2, 1));
                  b.nops(kT.t_ras_min - 1);
                  apart(b, pre(2), g, ref());
                }},
        GapCase{"tRAS min", SdramRule::TrasMin, kT.t_ras_min,
                [](Bus& b, unsigned g) { apart(b, act(0, 5), g, pre(0)); }},
        GapCase{"tRAS min, precharge all", SdramRule::TrasMin, kT.t_ras_min,
                [](Bus& b, unsigned g) { apart(b, act(3, 5), g, pre_all()); }},
        GapCase{"tRAS min, read with auto precharge", SdramRule::TrasMin,
                kT.t_ras_min - 1,  // the read's own cycle completes tRAS
                [](Bus& b, unsigned g) { apart(b, act(0, 5), g, rd(0, 1, true)); }},
        GapCase{"tRC", SdramRule::Trc, kT.t_rc,
                [](Bus& b, unsigned g) {
                  b.cycle(act(1, 2));
                  b.nops(kT.t_ras_min - 1);
                  b.cycle(pre(1));
                  b.nops(g - kT.t_ras_min - 1);
                  b.cycle(act(1, 2));
                }},
        GapCase{"tRRD", SdramRule::Trrd, kT.t_rrd,
                [](Bus& b, unsigned g) { apart(b, act(0, 1), g, act(1, 1)); }},
        GapCase{"tWR", SdramRule::Twr, kT.t_wr,
                [](Bus& b, unsigned g) {
                  b.cycle(act(0, 4));
                  b.nops(kT.t_ras_min);
                  b.write(0, 3, {0x1234});  // data at this edge
                  b.nops(g - 1);
                  b.cycle(pre(0));
                }},
        GapCase{"tRFC", SdramRule::Trfc, kT.t_rfc,
                [](Bus& b, unsigned g) { apart(b, ref(), g, act(0, 0)); }},
        GapCase{"tMRD", SdramRule::Tmrd, kT.t_mrd,
                [](Bus& b, unsigned g) { apart(b, mrs(mode(2, 3)), g, act(0, 0)); }},
        GapCase{"read turnaround", SdramRule::BusContention, 4,  // data at +2, idle at +3
                [](Bus& b, unsigned g) {
                  b.cycle(act(0, 0));
                  b.nops(kT.t_rcd - 1);
                  b.cycle(rd(0, 0));
                  b.nops(g - 1);
                  b.write(0, 1, {5});
                }}),
    [](const testing::TestParamInfo<GapCase>& info) {
      std::string name;
      for (const char ch : std::string(info.param.name)) {
        name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      }
      return name;
    });

TEST(Sdram, RasMaxReportedWhenARowStaysOpenTooLong) {
  SdramTiming t = test_timing();
  t.t_ras_max = 40;
  const auto open_for = [](unsigned cycles) {
    return [cycles](Bus& b) {
      b.cycle(act(1, 1));
      b.nops(cycles - 1);
      b.cycle(pre(1));
    };
  };
  EXPECT_EQ(broken_rule(open_for(41), t), SdramRule::TrasMax);
  EXPECT_EQ(broken_rule(open_for(40), t), std::nullopt);
}

TEST(Sdram, InitialisationOrder) {
  const SdramTiming t = test_timing();
  const auto early = [&](Bus& b) {
    b.nops(t.t_init - 1);
    b.cycle(pre_all());
  };
  EXPECT_EQ(broken_rule(early, t, 0, false), SdramRule::Initialisation);
  const auto on_time = [&](Bus& b) {
    b.nops(t.t_init);
    b.cycle(pre_all());
  };
  EXPECT_EQ(broken_rule(on_time, t, 0, false), std::nullopt);
  // CKE low at first restarts the wait.
  const auto cke_low = [&](Bus& b) {
    b.nops(t.t_init);
    SdramPins low;
    low.cke = false;
    b.cycle(low);
    b.nops(t.t_init - 1);
    b.cycle(pre_all());
  };
  EXPECT_EQ(broken_rule(cke_low, t, 0, false), SdramRule::Initialisation);
  // The first command must be PRECHARGE ALL; nothing may access a bank before the refreshes
  // and the mode register set, which may come in either order.
  EXPECT_EQ(broken_rule([&](Bus& b) { b.nops(t.t_init); b.cycle(ref()); }, t, 0, false),
            SdramRule::Initialisation);
  const auto sequence = [&](bool mode_first, unsigned refreshes) {
    return [=](Bus& b) {
      b.nops(t.t_init);
      b.cycle(pre_all());
      b.nops(t.t_rp - 1);
      if (mode_first) apart(b, mrs(mode(1, 2)), t.t_mrd, nop());
      for (unsigned i = 0; i < refreshes; ++i) apart(b, ref(), t.t_rfc, nop());
      if (!mode_first) apart(b, mrs(mode(1, 2)), t.t_mrd, nop());
      b.cycle(act(0, 0));
    };
  };
  EXPECT_EQ(broken_rule(sequence(true, t.init_refreshes), t, 0, false), std::nullopt);
  EXPECT_EQ(broken_rule(sequence(false, t.init_refreshes), t, 0, false), std::nullopt);
  EXPECT_EQ(broken_rule(sequence(true, t.init_refreshes - 1), t, 0, false),
            SdramRule::Initialisation);
  EXPECT_EQ(broken_rule(sequence(false, t.init_refreshes - 1), t, 0, false),
            SdramRule::Initialisation);
}

TEST(Sdram, BankStateRules) {
  EXPECT_EQ(broken_rule([](Bus& b) { apart(b, act(0, 1), kT.t_rc, act(0, 2)); }),
            SdramRule::ActivateOpenBank);
  EXPECT_EQ(broken_rule([](Bus& b) { b.cycle(rd(2, 0)); }), SdramRule::AccessClosedBank);
  EXPECT_EQ(broken_rule([](Bus& b) { b.write(2, 0, {1}); }), SdramRule::AccessClosedBank);
  // After a read with auto precharge the bank is closing: no more column commands to it.
  EXPECT_EQ(broken_rule([](Bus& b) {
              apart(b, act(0, 1), kT.t_ras_min, rd(0, 0, true));
              b.cycle(rd(0, 1));
            }),
            SdramRule::AccessClosedBank);
  EXPECT_EQ(broken_rule([](Bus& b) { apart(b, act(3, 1), kT.t_ras_min, ref()); }),
            SdramRule::RefreshBankOpen);
  EXPECT_EQ(broken_rule([](Bus& b) { apart(b, act(3, 1), kT.t_ras_min, mrs(mode(1, 2))); }),
            SdramRule::ModeRegister);
  // Auto precharge closes the bank by itself: t_rp after it, the bank activates again.
  EXPECT_EQ(broken_rule([](Bus& b) {
              apart(b, act(0, 1), kT.t_ras_min, rd(0, 0, true));
              b.nops(kT.t_rc);
              b.cycle(act(0, 2));
            }),
            std::nullopt);
  // Precharging an idle bank is a NOP.
  EXPECT_EQ(broken_rule([](Bus& b) { b.cycle(pre(1)); b.cycle(pre(1)); }), std::nullopt);
}

TEST(Sdram, ModeRegisterValues) {
  const auto set = [](unsigned a) { return [a](Bus& b) { b.cycle(mrs(a)); }; };
  EXPECT_EQ(broken_rule(set(mode(4, 3, true))), std::nullopt);
  EXPECT_EQ(broken_rule(set(1u << 4)), SdramRule::ModeRegister);          // CAS latency 1
  EXPECT_EQ(broken_rule(set(4u | 2u << 4)), SdramRule::ModeRegister);     // burst code 4
  EXPECT_EQ(broken_rule(set(mode(1, 2) | 1u << 7)), SdramRule::ModeRegister);  // test mode
  EXPECT_EQ(broken_rule(set(7u | 2u << 4)), SdramRule::Unsupported);      // full page
}

TEST(Sdram, AddressAndUnsupported) {
  EXPECT_EQ(broken_rule([](Bus& b) { b.cycle(act(0, 16)); }), SdramRule::Address);
  EXPECT_EQ(broken_rule([](Bus& b) { b.cycle(act(0, 15)); }), std::nullopt);
  SdramPins low;
  low.cke = false;
  EXPECT_EQ(broken_rule([&](Bus& b) { b.cycle(low); }), SdramRule::Unsupported);
}

TEST(Sdram, WriteDataMustBeDrivenUnlessMasked) {
  const auto write_undriven = [](unsigned dqm) {
    return [dqm](Bus& b) {
      apart(b, act(0, 0), kT.t_rcd, nop());
      SdramPins w = wr(0, 0);
      w.dqm = dqm;
      b.cycle(w);
    };
  };
  EXPECT_EQ(broken_rule(write_undriven(0)), SdramRule::WriteDataUndriven);
  EXPECT_EQ(broken_rule(write_undriven(0x2)), SdramRule::WriteDataUndriven);
  EXPECT_EQ(broken_rule(write_undriven(0xf)), std::nullopt);
}

TEST(Sdram, ContentionInTheSameCycle) {
  EXPECT_EQ(broken_rule([](Bus& b) {
              apart(b, act(0, 0), kT.t_rcd, rd(0, 0));
              b.nops(1);
              SdramPins drive;
              drive.dq_oe = true;
              b.cycle(drive);  // the edge the read data is due
            }),
            SdramRule::BusContention);
  // Masked by DQM two edges ahead, the read data leaves the bus free.
  EXPECT_EQ(broken_rule([](Bus& b) {
              apart(b, act(0, 0), kT.t_rcd, nop());
              b.mask_at(b.edge(), 0xf);
              b.cycle(rd(0, 0));  // data due two edges on
              b.nops(1);
              SdramPins drive;
              drive.dq_oe = true;
              b.cycle(drive);
            }),
            std::nullopt);
}

TEST(Sdram, ViolationNamesCycleMemoryBankRowAndRule) {
  Sdram sdram("dimm2", small_geometry(), test_timing());
  Bus bus(sdram);
  bus.power_up(mode(1, 2));
  bus.cycle(act(3, 11));
  const std::int64_t at = bus.edge();
  try {
    bus.cycle(rd(3, 0));
    FAIL() << "no violation";
  } catch (const SdramViolation& v) {
    EXPECT_EQ(v.rule, SdramRule::Trcd);
    EXPECT_EQ(v.cycle, static_cast<std::uint64_t>(at));
    EXPECT_EQ(v.bank, 3);
    EXPECT_EQ(v.row, 11);
    const std::string what = v.what();
    EXPECT_EQ(what, "sdram dimm2: cycle " + std::to_string(at) +
                        ": bank 3 row 11 tRCD: READ 1 cycles after, needs 2");
  }
}

// Reading back: data for edge e + CL after a READ at e, nothing before; the burst order.
class SdramData : public testing::TestWithParam<unsigned> {};  // CAS latency

TEST_P(SdramData, ReadDataAfterTheCasLatency) {
  const unsigned cl = GetParam();
  Sdram sdram("m1", small_geometry(), test_timing());
  Bus bus(sdram);
  bus.power_up(mode(1, cl));
  EXPECT_EQ(sdram.cas_latency(), cl);
  EXPECT_EQ(sdram.allocated_rows(), 0u);
  apart(bus, act(2, 9), kT.t_rcd, nop());
  bus.write(2, 17, {0xcafef00d});
  bus.nops(1);
  const std::int64_t e = bus.edge();
  bus.cycle(rd(2, 17));
  bus.nops(cl + 1);
  EXPECT_EQ(bus.read_at(e + cl), 0xcafef00du);
  EXPECT_FALSE(bus.read_at(e + cl - 1).has_value());
  EXPECT_FALSE(bus.read_at(e + cl + 1).has_value());
  EXPECT_EQ(sdram.allocated_rows(), 1u);
  EXPECT_EQ(sdram.peek(2, 9, 17), 0xcafef00du);
  EXPECT_EQ(sdram.counters().read_words, 1u);
  EXPECT_EQ(sdram.counters().write_words, 1u);
  // A word never written reads as the poison value and is counted.
  const std::int64_t e2 = bus.edge();
  bus.cycle(rd(2, 18));
  bus.nops(cl + 1);
  EXPECT_EQ(bus.read_at(e2 + cl), Sdram::kUnwritten & 0xffffffffu);
  EXPECT_EQ(sdram.counters().unwritten_reads, 1u);
}

INSTANTIATE_TEST_SUITE_P(Sdram, SdramData, testing::Values(2u, 3u),
                         [](const testing::TestParamInfo<unsigned>& info) {
                           return "cl" + std::to_string(info.param);
                         });

TEST(Sdram, BurstOrder) {
  struct Case {
    unsigned length, start;
    bool interleaved;
    std::vector<unsigned> columns;
  };
  const std::vector<Case> cases = {
      {2, 5, false, {5, 4}},          {4, 1, false, {1, 2, 3, 0}},
      {4, 1, true, {1, 0, 3, 2}},     {4, 6, false, {6, 7, 4, 5}},
      {8, 3, true, {3, 2, 1, 0, 7, 6, 5, 4}}, {8, 13, false, {13, 14, 15, 8, 9, 10, 11, 12}},
  };
  for (const Case& c : cases) {
    Sdram sdram("m2", small_geometry(), test_timing());
    Bus bus(sdram);
    bus.power_up(mode(c.length, 3, c.interleaved));
    for (unsigned col = 0; col < 32; ++col) sdram.poke(1, 4, col, 100 + col);
    apart(bus, act(1, 4), kT.t_rcd, nop());
    const std::int64_t e = bus.edge();
    bus.cycle(rd(1, c.start));
    bus.nops(3 + c.length);
    for (unsigned i = 0; i < c.length; ++i) {
      EXPECT_EQ(bus.read_at(e + 3 + i), 100u + c.columns[i])
          << "BL " << c.length << " start " << c.start << " beat " << i;
    }
    EXPECT_FALSE(bus.read_at(e + 3 + c.length).has_value());
    // A write burst in the same order.
    bus.write(1, c.start, std::vector<std::uint64_t>(c.length, 0));
    bus.nops(c.length);
    for (unsigned i = 0; i < c.length; ++i) EXPECT_EQ(sdram.peek(1, 4, c.columns[i]), 0u);
  }
}

TEST(Sdram, BurstsEndByReadPrechargeAndTerminate) {
  Sdram sdram("m3", small_geometry(), test_timing());
  Bus bus(sdram);
  bus.power_up(mode(8, 2));
  for (unsigned col = 0; col < 32; ++col) sdram.poke(0, 2, col, col);
  apart(bus, act(0, 2), kT.t_rcd, nop());
  std::int64_t e = bus.edge();
  bus.cycle(rd(0, 0));
  bus.nops(2);
  bus.cycle(rd(0, 16));  // at e + 3: beats 0..2 of the first burst, then the second
  bus.nops(12);
  const std::vector<std::uint64_t> want = {0, 1, 2, 16, 17, 18, 19, 20, 21, 22, 23};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(bus.read_at(e + 2 + i), want[i]) << i;
  EXPECT_FALSE(bus.read_at(e + 2 + want.size()).has_value());
  e = bus.edge();
  bus.cycle(rd(0, 8));
  bus.cycle(bst());  // the last beat is the one CL - 1 after the terminate
  bus.nops(6);
  EXPECT_EQ(bus.read_at(e + 2), 8u);
  EXPECT_FALSE(bus.read_at(e + 3).has_value());
  e = bus.edge();
  bus.cycle(rd(0, 24));
  bus.nops(2);
  bus.cycle(pre(0));  // at e + 3: beats up to e + 3 + CL - 1
  bus.nops(8);
  EXPECT_EQ(bus.read_at(e + 4), 26u);
  EXPECT_FALSE(bus.read_at(e + 5).has_value());
  // A write burst cut by a terminate writes the beats before it only.
  apart(bus, act(0, 3), kT.t_rp, nop());
  bus.nops(kT.t_rcd);
  bus.write(0, 0, {10, 11, 12, 13, 14, 15, 16, 17});
  bus.nops(2);
  bus.cycle(bst());
  bus.nops(4);
  EXPECT_EQ(sdram.peek(0, 3, 2), 12u);
  EXPECT_EQ(sdram.peek(0, 3, 3), Sdram::kUnwritten & 0xffffffffu);
}

TEST(Sdram, DataMask) {
  Sdram sdram("m4", small_geometry(), test_timing());
  Bus bus(sdram);
  bus.power_up(mode(4, 2));
  apart(bus, act(1, 1), kT.t_rcd, nop());
  bus.write(1, 0, {0x11111111, 0x22222222, 0x33333333, 0x44444444});
  bus.nops(5);
  // Write DQM at the data's own edge keeps those bytes.
  bus.mask_at(bus.edge() + 1, 0x5);
  bus.write(1, 0, {0xaaaaaaaa, 0xbbbbbbbb, 0xcccccccc, 0xdddddddd});
  bus.nops(5);
  EXPECT_EQ(sdram.peek(1, 1, 0), 0xaaaaaaaau);
  EXPECT_EQ(sdram.peek(1, 1, 1), 0xbb22bb22u);
  // Read DQM two edges before the data hides the beat.
  const std::int64_t e = bus.edge();
  bus.mask_at(e + 2, 0xf);
  bus.cycle(rd(1, 0));
  bus.nops(7);
  EXPECT_EQ(bus.read_at(e + 2), 0xaaaaaaaau);
  EXPECT_FALSE(bus.read_at(e + 4).has_value());
  EXPECT_EQ(bus.read_at(e + 5), 0xddddddddu);
}

TEST(Sdram, RefreshWithinTref) {
  SdramTiming t = test_timing();
  t.t_ref = 400;  // 16 rows: one refresh every 25 cycles on average
  // Refreshes spread evenly, or in bursts, keep every row refreshed; a late one is reported
  // with the row whose time ran out.
  const auto refresh_every = [&](unsigned period, unsigned burst, unsigned cycles) {
    return [=](Bus& b) {
      for (unsigned c = 0; c < cycles; c += period) {
        for (unsigned i = 0; i < burst; ++i) apart(b, ref(), t.t_rfc, nop());
        b.nops(period - burst * (t.t_rfc + 1));
      }
    };
  };
  EXPECT_EQ(broken_rule(refresh_every(24, 1, 4000), t), std::nullopt);
  EXPECT_EQ(broken_rule(refresh_every(390, 16, 4000), t), std::nullopt);
  EXPECT_EQ(broken_rule(refresh_every(30, 1, 4000), t), SdramRule::Refresh);
  try {
    Sdram sdram("m5", small_geometry(), t);
    Bus bus(sdram);
    bus.power_up(mode(1, 2));
    bus.nops(1000);
    FAIL() << "no violation";
  } catch (const SdramViolation& v) {
    EXPECT_EQ(v.rule, SdramRule::Refresh);
    EXPECT_EQ(v.row, static_cast<long>(t.init_refreshes));  // the power-up refreshed 0 and 1
  }
}

// Random legal traffic. The scheduler below is written from the datasheet rules on its own
// (earliest-time bookkeeping per command), not from the model, so a rule the model checks too
// strictly shows here, as one it checks too loosely shows in the tests above.
class LegalScheduler {
 public:
  LegalScheduler(Bus& bus, const SdramTiming& t, unsigned burst, unsigned cl, dmvr::sim::Rng& rng)
      : bus_(bus), t_(t), burst_(burst), cl_(cl), rng_(rng), banks_(4) {}

  // Interval between refreshes, with the phase of the first one random in [0, interval).
  void run(std::uint64_t cycles, unsigned refresh_interval, Sdram& sdram) {
    std::int64_t next_refresh = bus_.edge() + rng_.below(refresh_interval);
    const std::int64_t end = bus_.edge() + static_cast<std::int64_t>(cycles);
    while (bus_.edge() < end) {
      if (bus_.edge() >= next_refresh) {
        refresh();
        next_refresh += refresh_interval;
        continue;
      }
      const unsigned b = rng_.below(4), row = rng_.below(16), col = rng_.below(32) & ~(burst_ - 1);
      const bool write = rng_.percent(50);
      Bank& bank = banks_[b];
      if (bank.open && bank.row != row) close(b);
      if (!bank.open) {
        wait_until(std::max({bank.act_ok, last_act_ + t_.t_rrd, refresh_done_}));
        bus_.cycle(act(b, row));
        bank = {true, row, bus_.edge() - 1 + t_.t_rcd, bus_.edge() - 1 + t_.t_rc,
                bus_.edge() - 1 + t_.t_ras_min};
        last_act_ = bus_.edge() - 1;
      }
      const std::int64_t column_ok = std::max(bank.column_ok, bursts_done_);
      if (write) {
        wait_until(std::max(column_ok, last_read_data_ + 2));
        std::vector<std::uint64_t> words(burst_);
        for (auto& w : words) w = rng_.bits(32);
        const std::int64_t e = bus_.edge();
        bus_.write(b, col, words);
        for (unsigned i = 0; i < burst_; ++i) shadow_[{b, row, col + i}] = words[i];
        bank.pre_ok = std::max(bank.pre_ok, e + burst_ - 1 + t_.t_wr);
        bursts_done_ = e + burst_;
      } else {
        wait_until(column_ok);
        const std::int64_t e = bus_.edge();
        bus_.cycle(rd(b, col));
        for (unsigned i = 0; i < burst_; ++i) expected_[e + cl_ + i] = lookup(b, row, col + i);
        last_read_data_ = e + cl_ + burst_ - 1;
        bank.pre_ok = std::max(bank.pre_ok, e + burst_);  // the burst completes first
        bursts_done_ = e + burst_;
      }
      bus_.nops(rng_.below(3));
    }
    bus_.nops(cl_ + burst_ + 1);
    for (const auto& [edge, word] : expected_) {
      ASSERT_EQ(bus_.read_at(edge), word) << "read data at edge " << edge;
    }
    EXPECT_EQ(sdram.counters().unwritten_reads, unwritten_);
  }

 private:
  struct Bank {
    bool open = false;
    unsigned row = 0;
    std::int64_t column_ok = 0, act_ok = 0, pre_ok = 0;
  };
  void wait_until(std::int64_t edge) {
    while (bus_.edge() < edge) bus_.cycle();
  }
  void close(unsigned b) {
    Bank& bank = banks_[b];
    wait_until(bank.pre_ok);
    bus_.cycle(pre(b));
    bank.open = false;
    bank.act_ok = std::max(bank.act_ok, bus_.edge() - 1 + t_.t_rp);
  }
  void refresh() {
    for (unsigned b = 0; b < 4; ++b) {
      if (banks_[b].open) close(b);
    }
    std::int64_t ok = refresh_done_;
    for (const Bank& bank : banks_) ok = std::max(ok, bank.act_ok);
    wait_until(ok);
    bus_.cycle(ref());
    refresh_done_ = bus_.edge() - 1 + t_.t_rfc;
    for (Bank& bank : banks_) bank.act_ok = std::max(bank.act_ok, refresh_done_);
  }
  std::uint64_t lookup(unsigned b, unsigned row, unsigned col) {
    const auto it = shadow_.find({b, row, col});
    if (it != shadow_.end()) return it->second;
    ++unwritten_;
    return Sdram::kUnwritten & 0xffffffffu;
  }

  Bus& bus_;
  SdramTiming t_;
  unsigned burst_, cl_;
  dmvr::sim::Rng& rng_;
  std::vector<Bank> banks_;
  std::int64_t last_act_ = -100, last_read_data_ = -100, bursts_done_ = 0, refresh_done_ = 0;
  std::map<std::tuple<unsigned, unsigned, unsigned>, std::uint64_t> shadow_;
  std::map<std::int64_t, std::uint64_t> expected_;
  std::uint64_t unwritten_ = 0;
};

TEST(Sdram, RandomLegalTrafficAcrossManyRefreshPeriods) {
  dmvr::sim::Rng rng(dmvr::sim::test_seed("Sdram.RandomLegalTraffic"));
  for (unsigned round = 0; round < 12; ++round) {
    SdramTiming t = test_timing();
    t.t_ref = 2000;  // 16 rows: refresh every 125 cycles at most
    const unsigned burst = 1u << rng.below(4), cl = 2 + rng.below(2);
    Sdram sdram("m6", small_geometry(), t);
    Bus bus(sdram);
    bus.power_up(mode(burst, cl));
    LegalScheduler scheduler(bus, t, burst, cl, rng);
    ASSERT_NO_THROW(scheduler.run(20000, 100, sdram)) << "BL " << burst << " CL " << cl;
    EXPECT_GE(sdram.counters().refreshes, 20000u / 100);
  }
}

}  // namespace
