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
#include <type_traits>
#include <vector>

#include "Vdmvr_fifo_async_w32_d16.h"
#include "Vdmvr_fifo_async_w8_d2.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_fifo_async_netlist.h"
#endif
#include "dmvr/harness/clocks.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/watchdog.h"
#include "dmvr/stream_models.h"

namespace {

using dmvr::sim::ClockScheduler;
using dmvr::sim::Rng;
using dmvr::sim::Scoreboard;
using dmvr::sim::StreamSink;
using dmvr::sim::StreamSource;
using dmvr::sim::Watchdog;

constexpr const char* kUnit = "dmvr_fifo_async";
constexpr std::uint64_t kWatchdogCycles = 4000;
constexpr std::uint64_t kResetEdges = 4;  // both resets high until each clock rose this often

// The unit's ports, whatever the verilated configuration.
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

template <class Model>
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
    sim_->in_valid_i = in_valid;
    sim_->in_data_i = static_cast<std::remove_reference_t<decltype(sim_->in_data_i)>>(in_data);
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
  dmvr::sim::Simulation<Model> sim_;
};

// One verilated configuration.
struct Point {
  const char* name;
  unsigned width;
  unsigned depth;
  std::unique_ptr<AsyncPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

template <class Model>
std::unique_ptr<AsyncPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<AsyncDut<Model>>(name, seed);
}

// Depth 2 is the smallest legal FIFO (too shallow to hide the synchroniser round trip);
// Depth 16 is deep enough for full throughput.
const std::vector<Point> kPoints = {
    {"rtl_w8_d2", 8, 2, &make<Vdmvr_fifo_async_w8_d2>},
    {"rtl_w32_d16", 32, 16, &make<Vdmvr_fifo_async_w32_d16>},
#ifdef DMVR_NETLIST
    {"netlist_xc7_w32_d16", 32, 16, &make<Vdmvr_fifo_async_netlist>},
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

struct Profile {
  const char* name;
  unsigned idle_percent;   // source
  unsigned stall_percent;  // sink
};

void PrintTo(const Profile& profile, std::ostream* os) { *os << profile.name; }

const std::vector<Profile> kProfiles = {
    {"idle0_stall0", 0, 0},
    {"idle30_stall30", 30, 30},
    {"idle10_stall90", 10, 90},
    {"idle90_stall10", 90, 10},
};

std::string current_test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name();
}

std::string unit_label(const Point& point, const ClockPair& clocks) {
  return std::string(kUnit) + "[" + point.name + ", " + clocks.name + "]";
}

// Cycle numbers in this test count edges of the faster clock (as the trace window does).
void check(const std::string& unit, std::uint64_t cycle, std::uint64_t time_ps,
           const char* signal, std::uint64_t rtl, std::uint64_t model) {
  if (rtl != model) {
    dmvr::sim::fail(unit, cycle,
                    std::string(signal) + " = " + dmvr::sim::hex(rtl) + ", model says " +
                        dmvr::sim::hex(model) + " (at " + std::to_string(time_ps) + " ps)");
  }
}

struct RunLog {
  std::vector<std::uint64_t> in_edges;   // write-clock edge number of each input beat
  std::vector<std::uint64_t> out_edges;  // read-clock edge number of each output beat
  std::uint64_t max_inside = 0;          // most beats accepted and not yet delivered
  std::uint64_t full_edges = 0;          // write edges (out of reset) with in_ready low
};

// Sink script: called after each read edge with that edge's number; may hold the sink.
template <class Script>
RunLog run(const Point& point, const ClockPair& clocks, const Profile& profile, unsigned beats,
           Script script) {
  const std::string name = current_test_name();
  const std::string unit = unit_label(point, clocks);
  Rng rng(dmvr::sim::test_seed(name));
  std::unique_ptr<AsyncPorts> dut = point.make(name, rng.next());
  dmvr::AsyncFifoModel model(point.depth);
  ClockScheduler scheduler;
  const unsigned wr = scheduler.add("wr_clk_i", clocks.wr_period_ps, clocks.wr_phase_ps);
  const unsigned rd = scheduler.add("rd_clk_i", clocks.rd_period_ps, clocks.rd_phase_ps);
  StreamSource source(rng, profile.idle_percent);
  StreamSink sink(rng, profile.stall_percent);
  Scoreboard<> scoreboard(unit);
  Watchdog watchdog(unit, kWatchdogCycles);
  RunLog log;

  for (unsigned i = 0; i < beats; ++i) {
    source.push(rng.bits(point.width));
  }
  bool wr_rst = true;
  bool rd_rst = true;
  bool wr_clk = false;
  bool rd_clk = false;
  dut->resets(wr_rst, rd_rst);
  dut->drive_write(false, 0);
  dut->drive_read(false);
  dut->clocks(wr_clk, rd_clk);
  dut->eval();

  std::uint64_t cycle = 0;  // edges so far of the faster clock
  while (scoreboard.matched() < beats) {
    const ClockScheduler::Event event = scheduler.next();
    wr_clk = wr_clk && !event.falls(wr);
    rd_clk = rd_clk && !event.falls(rd);
    dut->clocks(wr_clk, rd_clk);
    const bool wr_edge = event.rises(wr);
    const bool rd_edge = event.rises(rd);
    if (wr_edge || rd_edge) {
      dut->eval();
      cycle = std::max(scheduler.rises(wr), scheduler.rises(rd));
      // Before the edge: the dut shows what the model shows (once out of reset; before the
      // first reset edge the flops hold random values).
      if (wr_edge && !wr_rst) {
        check(unit, cycle, event.time_ps, "in_ready_o", dut->in_ready(), model.in_ready());
        log.full_edges += dut->in_ready() ? 0 : 1;
      }
      if (rd_edge && !rd_rst) {
        check(unit, cycle, event.time_ps, "out_valid_o", dut->out_valid(), model.out_valid());
        if (model.out_valid()) {
          check(unit, cycle, event.time_ps, "out_data_o", dut->out_data(), model.out_data());
        }
      }
      const bool in_valid = source.valid() && !wr_rst;
      const std::uint64_t in_data = source.data();
      const bool out_ready = sink.ready();
      const std::uint64_t out_data = dut->out_data();
      model.edge(wr_edge, rd_edge, wr_rst, rd_rst, in_valid, in_data, out_ready);
      bool moved = false;
      if (wr_edge && !wr_rst) {
        if (source.edge(dut->in_ready())) {
          scoreboard.expect(in_data);
          log.in_edges.push_back(scheduler.rises(wr));
          moved = true;
        }
      }
      if (rd_edge && !rd_rst) {
        if (sink.edge(dut->out_valid())) {
          scoreboard.observe(out_data, cycle);
          log.out_edges.push_back(scheduler.rises(rd));
          moved = true;
        }
        script(scheduler.rises(rd), sink);
      }
      log.max_inside = std::max<std::uint64_t>(log.max_inside,
                                               log.in_edges.size() - log.out_edges.size());
      watchdog.cycle(cycle, moved);

      wr_clk = wr_clk || wr_edge;
      rd_clk = rd_clk || rd_edge;
      dut->clocks(wr_clk, rd_clk);
      dut->eval();
      // After the edge each domain changes its own inputs only.
      const bool out_of_reset =
          scheduler.rises(wr) >= kResetEdges && scheduler.rises(rd) >= kResetEdges;
      if (wr_edge) {
        wr_rst = wr_rst && !out_of_reset;
        dut->drive_write(source.valid() && !wr_rst, source.data());
      }
      if (rd_edge) {
        rd_rst = rd_rst && !out_of_reset;
        dut->drive_read(sink.ready());
      }
      dut->resets(wr_rst, rd_rst);
    }
    dut->eval();
    dut->dump(event.time_ps, std::max(scheduler.rises(wr), scheduler.rises(rd)));
  }
  scoreboard.finish(cycle);
  EXPECT_EQ(source.pending(), 0u);
  return log;
}

void no_script(std::uint64_t, StreamSink&) {}

// Edge numbers must run without a gap from the first to the last.
void expect_every_edge(const std::vector<std::uint64_t>& edges, const char* side) {
  ASSERT_FALSE(edges.empty());
  EXPECT_EQ(edges.back() - edges.front(), edges.size() - 1)
      << side << " side missed edges: a bubble where a beat should have moved";
}

class FifoAsyncRandom
    : public ::testing::TestWithParam<std::tuple<Point, ClockPair, Profile>> {};

// Random idles and stalls: exact against the model at every edge, nothing lost or duplicated.
TEST_P(FifoAsyncRandom, MatchesModel) {
  const auto& [point, clocks, profile] = GetParam();
  run(point, clocks, profile, 1500, no_script);
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoAsyncRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(kClockPairs),
                                            ::testing::ValuesIn(kProfiles)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param).name) + "_" +
                                  std::get<1>(info.param).name + "_" +
                                  std::get<2>(info.param).name;
                         });

class FifoAsyncDeep : public ::testing::TestWithParam<std::tuple<Point, ClockPair>> {};

// No idles, no stalls: the slower side moves a beat at every one of its edges (both sides when
// the periods are equal), the faster side waits only for space or data.
TEST_P(FifoAsyncDeep, FullThroughput) {
  const auto& [point, clocks] = GetParam();
  const unsigned beats = 600;
  const RunLog log = run(point, clocks, Profile{"none", 0, 0}, beats, no_script);
  ASSERT_EQ(log.in_edges.size(), beats);
  ASSERT_EQ(log.out_edges.size(), beats);
  if (clocks.wr_period_ps >= clocks.rd_period_ps) {
    expect_every_edge(log.in_edges, "write");
  }
  if (clocks.rd_period_ps >= clocks.wr_period_ps) {
    expect_every_edge(log.out_edges, "read");
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoAsyncDeep,
                         ::testing::Combine(::testing::ValuesIn(deep_points()),
                                            ::testing::ValuesIn(kClockPairs)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param).name) + "_" +
                                  std::get<1>(info.param).name;
                         });

class FifoAsyncAll : public ::testing::TestWithParam<std::tuple<Point, ClockPair>> {};

// The reader stops for a long time: the FIFO fills to exactly Depth + 1 beats (the RAM and the
// output register), refuses input while full, and then delivers everything in order.
TEST_P(FifoAsyncAll, BackPressure) {
  const auto& [point, clocks] = GetParam();
  const std::uint64_t stall_from = 20;
  const std::uint64_t stall_to = stall_from + 8 * (point.depth + 1) + 40;
  const RunLog log = run(point, clocks, Profile{"busy", 0, 10}, 8 * point.depth + 200,
                         [&](std::uint64_t rd_edge, StreamSink& sink) {
                           sink.hold(rd_edge >= stall_from && rd_edge < stall_to);
                         });
  EXPECT_EQ(log.max_inside, point.depth + 1);
  EXPECT_GE(log.full_edges, 8u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoAsyncAll,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(kClockPairs)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param).name) + "_" +
                                  std::get<1>(info.param).name;
                         });

}  // namespace
