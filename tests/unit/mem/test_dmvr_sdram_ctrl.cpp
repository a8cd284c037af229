// Unit test: hdl/mem/dmvr_sdram_ctrl.sv on the simulated SDRAM (sim/mem, every rule checked at
// every edge: a violation fails the test naming cycle, bank, row and rule). Random requests with
// random source idles and response stalls, in CAS latency 2 and 3 and at random legal timings;
// every read returns the word last written there in request order (a shadow memory); the
// controller's row-hit, row-miss, refresh, stall-cycle and refresh-cycle counters against the
// command stream seen on the pins; many refresh periods and the retention check; a row-hit stream at one per cycle; at the
// 32- and 64-bit points and on the Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "Vdmvr_sdram_ctrl_d32.h"
#include "Vdmvr_sdram_ctrl_d64.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_sdram_ctrl_netlist.h"
#endif
#include "dmvr/harness/ideal_memory.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/watchdog.h"
#include "dmvr/mem/sdram.h"
#include "dmvr/mem/sdram_voxel_memory.h"
#include "unit_test.h"

namespace {

using dmvr::sim::check_port;
using dmvr::sim::fail;
using dmvr::sim::port_bits;
using dmvr::sim::Sdram;
using dmvr::sim::SdramPins;
using dmvr::sim::SdramTiming;
using dmvr::sim::set_port_bits;

constexpr unsigned kBankBits = 2, kRowBits = 12, kColBits = 9, kTagBits = 4;
constexpr unsigned kInitRefreshes = 2;

// What one run asks for.
struct Scenario {
  unsigned cas_latency = 2;
  SdramTiming timing;            // the part's; the controller gets the same values
  unsigned t_refi = 1562;        // cycles between refreshes (64 ms / 4096 rows at 100 MHz)
  unsigned requests = 3000;
  unsigned rows_per_bank = 3;    // rows drawn from 0..rows_per_bank-1: hits and misses
  unsigned banks_used = 4;
  unsigned write_percent = 40;
  unsigned idle_percent = 0, stall_percent = 0;
};

struct Outcome {
  std::uint64_t cycles = 0, reads = 0, row_hits = 0, row_misses = 0, refreshes = 0;
  std::uint64_t stall_cycles = 0, refresh_cycles = 0;
};

// Runs the scenario on model V (data width data_bits); fails the test on any mismatch.
template <class V>
Outcome run(const std::string& name, unsigned data_bits, const Scenario& sc,
            dmvr::sim::Rng& rng) {
  dmvr::sim::Clocked<V> sim(name, rng.next(), dmvr::sim::TraceRequest::from_env(name));
  V& d = sim.dut();
  Sdram sdram("m0", {4, 1u << kRowBits, 1u << kColBits, data_bits}, sc.timing);
  const SdramTiming& t = sc.timing;
  dmvr::sim::set_timing_ports(d, t, sc.cas_latency, sc.t_refi);
  d.req_valid_i = 0;
  d.rsp_ready_i = 0;
  sim.reset();

  const std::uint64_t data_mask =
      data_bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << data_bits) - 1;
  struct Request {
    bool write;
    unsigned bank, row, col, tag;
    std::uint64_t data;
  };
  std::map<std::tuple<unsigned, unsigned, unsigned>, std::uint64_t> shadow;
  std::deque<std::pair<unsigned, std::uint64_t>> expected;  // tag, data of each read
  unsigned sent = 0, tag = 0;
  bool have = false;
  Request req{};
  // The reference counts, from the commands on the pins: a column command completes the oldest
  // request; it was a hit when no ACTIVE went out since the previous column command.
  std::uint64_t ref_hits = 0, ref_misses = 0, ref_refreshes = 0;
  bool activated = false;
  // Stall cycles: after power-up (ready_o), a request accepted and without its column command
  // in that cycle (which the pins show one cycle later). Refresh cycles: from each refresh
  // falling due (every t_refi cycles after the MODE REGISTER SET) to the end of its tRFC.
  std::uint64_t ref_stalls = 0, accepted = 0, columns = 0;
  bool was_waiting = false;
  std::uint64_t mode_set_at = 0;
  std::vector<std::uint64_t> refresh_issued_at;
  dmvr::sim::Watchdog watchdog(name, 20000);
  Outcome out;
  std::uint64_t moved_at = 0;
  // Counts the command on the pins (issued the cycle before: they are registered); true for a
  // column command.
  const auto count_command = [&](const SdramPins& pins) {
    const unsigned code = (pins.ras_n << 2) | (pins.cas_n << 1) | pins.we_n;
    const bool column = !pins.cs_n && (code == 5 || code == 4);  // READ, WRITE
    if (!pins.cs_n && code == 0) mode_set_at = sim.cycle() - 1;
    if (!pins.cs_n && sdram.initialised()) {
      if (code == 3) {  // ACTIVE
        activated = true;
        ++ref_misses;
      } else if (column) {
        ref_hits += !activated;
        activated = false;
      } else if (code == 1) {
        ++ref_refreshes;
        refresh_issued_at.push_back(sim.cycle() - 1);
      }
    }
    return column;
  };

  // After the last response, a few cycles more so that the last writes reach the SDRAM.
  unsigned drain = 0;
  while (sent < sc.requests || !expected.empty() || drain++ < 64) {
    if (!have && sent < sc.requests && !rng.percent(sc.idle_percent)) {
      req.write = rng.percent(sc.write_percent);
      req.bank = rng.below(sc.banks_used);
      req.row = rng.below(sc.rows_per_bank) * 97 % (1u << kRowBits);
      req.col = rng.below(1u << kColBits);
      req.tag = tag++ % (1u << kTagBits);
      req.data = rng.bits(data_bits);
      have = true;
    }
    d.req_valid_i = have;
    const std::array<std::pair<std::uint64_t, unsigned>, 6> fields = {{{req.write, 1},
        {req.bank, kBankBits}, {req.row, kRowBits}, {req.col, kColBits}, {req.tag, kTagBits},
        {req.data, data_bits}}};
    unsigned pos = 0;
    for (const auto& [value, bits] : fields) {
      set_port_bits(d.req_data_i, pos, bits, value);
      pos += bits;
    }
    d.rsp_ready_i = !rng.percent(sc.stall_percent);
    set_port_bits(d.sd_dq_i, 0, data_bits, sdram.dq());
    sim.eval();

    const SdramPins pins = dmvr::sim::sdram_pins(d, 0, data_bits);
    const bool column = count_command(pins);
    ref_stalls += was_waiting && !column;
    columns += column;
    was_waiting = d.ready_o && accepted > columns;

    const bool req_fire = d.req_valid_i && d.req_ready_o;
    const bool rsp_fire = d.rsp_valid_o && d.rsp_ready_i;
    if (rsp_fire) {
      if (expected.empty()) fail(name, sim.cycle(), "a response without a read");
      check_port(name, sim.cycle(), "rsp tag", port_bits(d.rsp_data_o, 0, kTagBits),
                 expected.front().first);
      check_port(name, sim.cycle(), "rsp data", port_bits(d.rsp_data_o, kTagBits, data_bits),
                 expected.front().second);
      expected.pop_front();
      ++out.reads;
    }
    if (req_fire) {
      const auto key = std::make_tuple(req.bank, req.row, req.col);
      if (req.write) {
        shadow[key] = req.data & data_mask;
      } else {
        const auto it = shadow.find(key);
        expected.emplace_back(req.tag,
                              it == shadow.end() ? Sdram::kUnwritten & data_mask : it->second);
      }
      have = false;
      ++sent;
      ++accepted;
    }
    sdram.clock(pins);  // throws SdramViolation at the first broken rule
    sim.rising_edge();
    if (req_fire || rsp_fire) moved_at = sim.cycle();
    watchdog.cycle(sim.cycle(), req_fire || rsp_fire);
  }
  out.cycles = moved_at;
  out.row_hits = d.row_hits_o;
  out.row_misses = d.row_misses_o;
  out.refreshes = d.refreshes_o;
  out.stall_cycles = d.stall_cycles_o;
  out.refresh_cycles = d.refresh_cycles_o;
  // The counters include the last cycle's command, which only now shows on the pins.
  sim.eval();
  const SdramPins last_pins = dmvr::sim::sdram_pins(d, 0, data_bits);
  count_command(last_pins);
  sdram.clock(last_pins);
  // The counters hold cycles 0 .. last; refresh k falls due at mode_set_at + k·t_refi.
  const std::uint64_t last = sim.cycle() - 1, rfc_gap = std::max(t.t_rfc, 1u) - 1;
  std::uint64_t ref_refresh_cycles = 0;
  for (std::uint64_t k = 1, due = mode_set_at + sc.t_refi; due < last; ++k, due += sc.t_refi) {
    const std::uint64_t end = k <= refresh_issued_at.size()
                                  ? std::min(refresh_issued_at[k - 1] + rfc_gap, last)
                                  : last;
    ref_refresh_cycles += end - due;
  }
  EXPECT_TRUE(d.ready_o);
  EXPECT_EQ(out.stall_cycles, ref_stalls) << name;
  EXPECT_EQ(out.refresh_cycles, ref_refresh_cycles) << name;
  EXPECT_EQ(out.row_misses, ref_misses) << name;
  EXPECT_EQ(out.row_hits, ref_hits) << name;
  EXPECT_EQ(out.refreshes, ref_refreshes) << name;
  EXPECT_EQ(sdram.counters().refreshes, ref_refreshes + kInitRefreshes) << name;
  EXPECT_EQ(sdram.counters().activates, ref_misses) << name;
  EXPECT_EQ(sdram.counters().read_words + sdram.counters().write_words, sc.requests) << name;
  // One refresh per t_refi from the end of the power-up sequence on.
  const std::uint64_t powered = t.t_init + t.t_rp + kInitRefreshes * t.t_rfc + t.t_mrd;
  if (out.cycles > powered + sc.t_refi) {
    EXPECT_GE(out.refreshes, (out.cycles - powered) / sc.t_refi - 1)
        << name << ": refreshes fell behind";
  }
  return out;
}

struct Point {
  const char* name;
  unsigned data_bits;
  Outcome (*run)(const std::string&, unsigned, const Scenario&, dmvr::sim::Rng&);
};

const std::vector<Point> kPoints = {
    {"rtl_d32", 32, &run<Vdmvr_sdram_ctrl_d32>},
    {"rtl_d64", 64, &run<Vdmvr_sdram_ctrl_d64>},
#ifdef DMVR_NETLIST
    {"netlist_d32", 32, &run<Vdmvr_sdram_ctrl_netlist>},
#endif
};

void PrintTo(const Point& p, std::ostream* os) { *os << p.name; }

struct Latency {
  const char* name;
  unsigned cas_latency;
};
void PrintTo(const Latency& l, std::ostream* os) { *os << l.name; }

class SdramCtrl
    : public testing::TestWithParam<std::tuple<Point, Latency, dmvr::sim::TrafficProfile>> {};

Scenario scenario_of(const SdramCtrl& test) {
  const auto& [point, latency, traffic] = test.GetParam();
  Scenario sc;
  sc.cas_latency = latency.cas_latency;
  sc.timing.t_init = 200;
  sc.idle_percent = traffic.idle_percent;
  sc.stall_percent = traffic.stall_percent;
  return sc;
}

TEST_P(SdramCtrl, RandomTrafficReadsBackWhatItWrote) {
  const Point& point = std::get<0>(GetParam());
  dmvr::sim::Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  const Outcome o = point.run(dmvr::unit::current_test_name(), point.data_bits,
                              scenario_of(*this), rng);
  EXPECT_GT(o.row_hits, 0u);
  EXPECT_GT(o.row_misses, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Sdram, SdramCtrl,
    testing::Combine(testing::ValuesIn(kPoints),
                     testing::Values(Latency{"cl2", 2}, Latency{"cl3", 3}),
                     testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
    dmvr::unit::ParamName());

class SdramCtrlPoint : public testing::TestWithParam<Point> {};

// Random legal timings, each value drawn above the part's minimum, the same for both sides.
TEST_P(SdramCtrlPoint, RandomTimings) {
  const Point& point = GetParam();
  dmvr::sim::Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  for (unsigned round = 0; round < 6; ++round) {
    Scenario sc;
    SdramTiming& t = sc.timing;
    sc.cas_latency = 2 + rng.below(2);
    t.t_init = 50 + rng.below(100);
    t.t_rcd = 1 + rng.below(5);
    t.t_rp = 1 + rng.below(5);
    t.t_ras_min = 1 + rng.below(9);
    t.t_rc = std::min(15u, t.t_ras_min + t.t_rp + rng.below(4));
    t.t_rrd = 1 + rng.below(4);
    t.t_wr = 1 + rng.below(4);
    t.t_rfc = 1 + rng.below(15);
    t.t_mrd = 1 + rng.below(3);
    sc.t_refi = 200 + rng.below(1500);
    sc.requests = 1500;
    sc.write_percent = rng.below(101);
    sc.idle_percent = rng.below(50);
    sc.stall_percent = rng.below(50);
    point.run(dmvr::unit::current_test_name() + "_" + std::to_string(round), point.data_bits,
              sc, rng);
    if (HasFailure()) return;
  }
}

// Refresh keeps every row within t_ref across several retention periods: 4096 rows at one
// refresh per t_refi, t_ref just above the 4096 refreshes' span (the check is tight).
TEST_P(SdramCtrlPoint, ManyRefreshPeriods) {
  const Point& point = GetParam();
  dmvr::sim::Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  Scenario sc;
  sc.timing.t_init = 100;
  sc.t_refi = 24;
  sc.timing.t_ref = 4096ull * sc.t_refi + 64;
  sc.requests = 90000;  // about 3 t_ref at the ~4 cycles per request of this traffic
  sc.stall_percent = 20;
  const Outcome o =
      point.run(dmvr::unit::current_test_name(), point.data_bits, sc, rng);
  EXPECT_GT(o.cycles, 2 * sc.timing.t_ref) << "the run covers too few retention periods";
}

// A stream of reads to one open row: one per cycle once the row is open.
TEST_P(SdramCtrlPoint, RowHitsAtOnePerCycle) {
  const Point& point = GetParam();
  dmvr::sim::Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  Scenario sc;
  sc.timing.t_init = 100;
  sc.t_refi = 60000;  // no refresh inside the stream
  sc.requests = 2000;
  sc.rows_per_bank = 1;
  sc.banks_used = 1;
  sc.write_percent = 0;
  const Outcome o = point.run(dmvr::unit::current_test_name(), point.data_bits, sc, rng);
  EXPECT_EQ(o.row_misses, 1u);
  EXPECT_EQ(o.row_hits, sc.requests - 1);
  EXPECT_LE(o.stall_cycles, sc.timing.t_rcd + 1) << "only the first request waits: ACTIVE, tRCD";
  EXPECT_EQ(o.refresh_cycles, 0u);
  // Power-up, one ACTIVE and the read latency around 2000 back-to-back reads.
  EXPECT_LE(o.cycles, sc.timing.t_init + 40 + sc.requests);
}

// One bank, rows alternating: every request is a miss, bound by tRC.
TEST_P(SdramCtrlPoint, EveryRequestAMiss) {
  const Point& point = GetParam();
  dmvr::sim::Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  Scenario sc;
  sc.timing.t_init = 100;
  sc.requests = 1000;
  sc.rows_per_bank = 1000;  // consecutive requests almost never share a row
  sc.banks_used = 1;
  const Outcome o = point.run(dmvr::unit::current_test_name(), point.data_bits, sc, rng);
  EXPECT_GE(o.row_misses, 990u);
  EXPECT_GE(o.cycles, 990u * sc.timing.t_rc);
  // A miss waits at the head through its PRECHARGE, tRP, its ACTIVE and tRCD.
  EXPECT_GE(o.stall_cycles, 990u * (sc.timing.t_rp + sc.timing.t_rcd));
}

INSTANTIATE_TEST_SUITE_P(Sdram, SdramCtrlPoint, testing::ValuesIn(kPoints),
                         dmvr::unit::ParamName());

}  // namespace
