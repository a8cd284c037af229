// Unit test: hdl/common/dmvr_fifo_async.sv against dmvr::AsyncFifoModel
// (cpp_model/include/dmvr/stream_models.h), at every edge of either clock (in_ready_o before
// each write edge, out_valid_o/out_data_o before each read edge) and through a scoreboard,
// with random source idles and sink stalls, for several clock pairs (PCI 33 MHz against the
// 100 MHz core both ways, equal clocks aligned and offset, two clocks 1 % apart), at two
// parameter points and on the Yosys xc7 netlist. Time is in picoseconds (traces too).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <memory>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "Vdmvr_fifo_async_w32_d16.h"
#include "Vdmvr_fifo_async_w8_d2.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_fifo_async_netlist.h"
#endif
#include "dmvr/harness/clocks.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/stream_dut.h"
#include "dmvr/stream_models.h"
#include "unit_test.h"

namespace {

using dmvr::sim::ClockScheduler;
using dmvr::sim::make_dut;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_fifo_async";
constexpr std::uint64_t kWatchdogCycles = 4000;
constexpr std::uint64_t kResetEdges = 4;  // both resets high until each clock rose this often

// The unit's ports, whatever the verilated configuration: two clocks, so not a StreamPorts.
class AsyncPorts {
 public:
  virtual ~AsyncPorts() = default;
  virtual void clocks(bool wr_clk, bool rd_clk) = 0;
  virtual void resets(bool wr_rst, bool rd_rst) = 0;
  virtual void drive_write(bool in_valid, std::uint64_t in_data) = 0;
  virtual void drive_read(bool out_ready) = 0;
  virtual void eval() = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual std::uint64_t out_data() = 0;
  // Trace at `time_ps`; `cycle` (edges so far of the faster clock) selects the trace window.
  virtual void dump(std::uint64_t time_ps, std::uint64_t cycle) = 0;
};

template <class V>
class AsyncDut final : public AsyncPorts {
 public:
  AsyncDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name), "1ps") {}
  void clocks(bool wr_clk, bool rd_clk) override {
    sim_->wr_clk_i = wr_clk;
    sim_->rd_clk_i = rd_clk;
  }
  void resets(bool wr_rst, bool rd_rst) override {
    sim_->wr_rst_i = wr_rst;
    sim_->rd_rst_i = rd_rst;
  }
  void drive_write(bool in_valid, std::uint64_t in_data) override {
    dmvr::sim::drive_in(sim_.dut(), in_valid, in_data);
  }
  void drive_read(bool out_ready) override { sim_->out_ready_i = out_ready; }
  void eval() override { sim_.eval(); }
  bool in_ready() override { return sim_->in_ready_o; }
  bool out_valid() override { return sim_->out_valid_o; }
  std::uint64_t out_data() override { return sim_->out_data_o; }
  void dump(std::uint64_t time_ps, std::uint64_t cycle) override {
    sim_.set_cycle(cycle);
    sim_.dump(time_ps);
  }

 private:
  dmvr::sim::Simulation<V> sim_;
};

// One verilated configuration.
struct Point {
  const char* name;
  unsigned width;
  unsigned depth;
  std::unique_ptr<AsyncPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

// Depth 2 is the smallest legal FIFO (too shallow to hide the synchroniser round trip);
// Depth 16 is deep enough for full throughput.
const std::vector<Point> kPoints = {
    {"rtl_w8_d2", 8, 2, &make_dut<AsyncDut<Vdmvr_fifo_async_w8_d2>, AsyncPorts>},
    {"rtl_w32_d16", 32, 16, &make_dut<AsyncDut<Vdmvr_fifo_async_w32_d16>, AsyncPorts>},
#ifdef DMVR_NETLIST
    {"netlist_xc7_w32_d16", 32, 16, &make_dut<AsyncDut<Vdmvr_fifo_async_netlist>, AsyncPorts>},
#endif
};

std::vector<Point> deep_points() {
  std::vector<Point> deep;
  std::copy_if(kPoints.begin(), kPoints.end(), std::back_inserter(deep),
               [](const Point& p) { return p.depth >= 16; });
  return deep;
}

struct ClockPair {
  const char* name;
  std::uint64_t wr_period_ps, wr_phase_ps;
  std::uint64_t rd_period_ps, rd_phase_ps;
};

void PrintTo(const ClockPair& clocks, std::ostream* os) { *os << clocks.name; }

const std::vector<ClockPair> kClockPairs = {
    {"pci33_to_core100", 30303, 0, 10000, 1700},
    {"core100_to_pci33", 10000, 0, 30303, 2900},
    {"equal_aligned", 10000, 0, 10000, 0},     // both edges at the same instant
    {"equal_offset", 10000, 0, 10000, 5000},   // read edge at the write clock's fall
    {"drift_1pct", 10000, 0, 10100, 0},        // the phase walks through every relation
};

// Four of the standard profiles: the clock pairs multiply the runs.
const std::vector<TrafficProfile> kProfiles = {
    {"idle0_stall0", 0, 0}, {"idle30_stall30", 30, 30}, {"idle10_stall90", 10, 90},
    {"idle90_stall10", 90, 10}};

// Both clocks free-running from the scheduler; the traffic's in side at write edges, its out
// side at read edges (the sink script gets read edge numbers), the model stepped at each
// instant with both. Cycle numbers in messages count edges of the faster clock (as the trace
// window does); the log's numbers are edges of that side's clock.
StreamLog run(const Point& point, const ClockPair& clocks, const TrafficProfile& profile,
              unsigned beats, const SinkScript& script = {}) {
  dmvr::unit::Bench<AsyncPorts> bench(kUnit, point, clocks.name);
  AsyncPorts& dut = *bench.dut;
  dmvr::AsyncFifoModel model(point.depth);
  ClockScheduler scheduler;
  const unsigned wr = scheduler.add("wr_clk_i", clocks.wr_period_ps, clocks.wr_phase_ps);
  const unsigned rd = scheduler.add("rd_clk_i", clocks.rd_period_ps, clocks.rd_phase_ps);
  dmvr::sim::StreamTraffic traffic(bench.label, bench.rng.next(), point.width, profile, beats,
                                   kWatchdogCycles);
  dmvr::sim::StreamSource& source = traffic.source();
  dmvr::sim::StreamSink& sink = traffic.sink();

  bool wr_rst = true;
  bool rd_rst = true;
  bool wr_clk = false;
  bool rd_clk = false;
  dut.resets(wr_rst, rd_rst);
  dut.drive_write(false, 0);
  dut.drive_read(false);
  dut.clocks(wr_clk, rd_clk);
  dut.eval();

  std::uint64_t cycle = 0;  // edges so far of the faster clock
  while (!traffic.done()) {
    const ClockScheduler::Event event = scheduler.next();
    wr_clk = wr_clk && !event.falls(wr);
    rd_clk = rd_clk && !event.falls(rd);
    dut.clocks(wr_clk, rd_clk);
    const bool wr_edge = event.rises(wr);
    const bool rd_edge = event.rises(rd);
    if (wr_edge || rd_edge) {
      dut.eval();
      cycle = std::max(scheduler.rises(wr), scheduler.rises(rd));
      const auto check = [&](const char* port, std::uint64_t rtl, std::uint64_t expected) {
        dmvr::sim::check_port(bench.label, cycle, port, rtl, expected,
                              " (at " + std::to_string(event.time_ps) + " ps)");
      };
      // Before the edge: the dut shows what the model shows (once out of reset; before the
      // first reset edge the flops hold random values).
      if (wr_edge && !wr_rst) {
        check("in_ready_o", dut.in_ready(), model.in_ready());
      }
      if (rd_edge && !rd_rst) {
        check("out_valid_o", dut.out_valid(), model.out_valid());
        if (model.out_valid()) {
          check("out_data_o", dut.out_data(), model.out_data());
        }
      }
      model.edge(wr_edge, rd_edge, wr_rst, rd_rst, source.valid() && !wr_rst, source.data(),
                 sink.ready());
      if (wr_edge && !wr_rst) {
        traffic.in_edge(dut.in_ready(), scheduler.rises(wr));
      }
      if (rd_edge && !rd_rst) {
        traffic.out_edge(dut.out_valid(), dut.out_data(), scheduler.rises(rd), cycle);
        if (script) {
          script(scheduler.rises(rd), sink);
        }
      }
      traffic.end_edge(cycle);

      wr_clk = wr_clk || wr_edge;
      rd_clk = rd_clk || rd_edge;
      dut.clocks(wr_clk, rd_clk);
      dut.eval();
      // After the edge each domain changes its own inputs only.
      const bool out_of_reset =
          scheduler.rises(wr) >= kResetEdges && scheduler.rises(rd) >= kResetEdges;
      if (wr_edge) {
        wr_rst = wr_rst && !out_of_reset;
        dut.drive_write(source.valid() && !wr_rst, source.data());
      }
      if (rd_edge) {
        rd_rst = rd_rst && !out_of_reset;
        dut.drive_read(sink.ready());
      }
      dut.resets(wr_rst, rd_rst);
    }
    dut.eval();
    dut.dump(event.time_ps, std::max(scheduler.rises(wr), scheduler.rises(rd)));
  }
  traffic.finish(cycle);
  return traffic.log();
}

class FifoAsyncRandom
    : public ::testing::TestWithParam<std::tuple<Point, ClockPair, TrafficProfile>> {};

// Random idles and stalls: exact against the model at every edge, nothing lost or duplicated.
TEST_P(FifoAsyncRandom, MatchesModel) {
  const auto& [point, clocks, profile] = GetParam();
  run(point, clocks, profile, 1500);
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoAsyncRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(kClockPairs),
                                            ::testing::ValuesIn(kProfiles)),
                         ParamName());

class FifoAsyncDeep : public ::testing::TestWithParam<std::tuple<Point, ClockPair>> {};

// No idles, no stalls: the slower side moves a beat at every one of its edges (both sides when
// the periods are equal), the faster side waits only for space or data.
TEST_P(FifoAsyncDeep, FullThroughput) {
  const auto& [point, clocks] = GetParam();
  const unsigned beats = 600;
  const StreamLog log = run(point, clocks, {"none", 0, 0}, beats);
  ASSERT_EQ(log.in_at.size(), beats);
  ASSERT_EQ(log.out_at.size(), beats);
  if (clocks.wr_period_ps >= clocks.rd_period_ps) {
    dmvr::unit::expect_gapless(log.in_at, "write");
  }
  if (clocks.rd_period_ps >= clocks.wr_period_ps) {
    dmvr::unit::expect_gapless(log.out_at, "read");
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoAsyncDeep,
                         ::testing::Combine(::testing::ValuesIn(deep_points()),
                                            ::testing::ValuesIn(kClockPairs)),
                         ParamName());

class FifoAsyncAll : public ::testing::TestWithParam<std::tuple<Point, ClockPair>> {};

// The reader stops for a long time: the FIFO fills to exactly Depth + 1 beats (the RAM and the
// output register), refuses input while full, and then delivers everything in order.
TEST_P(FifoAsyncAll, BackPressure) {
  const auto& [point, clocks] = GetParam();
  const std::uint64_t stall_from = 20;
  const std::uint64_t stall_to = stall_from + 8 * (point.depth + 1) + 40;
  const StreamLog log = run(point, clocks, {"busy", 0, 10}, 8 * point.depth + 200,
                            dmvr::sim::stall_sink(stall_from, stall_to));
  EXPECT_EQ(log.max_inside, point.depth + 1);
  EXPECT_GE(log.in_stalls, 8u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoAsyncAll,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(kClockPairs)),
                         ParamName());

}  // namespace
