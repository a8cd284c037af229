// Unit test: hdl/common/dmvr_fifo_sync.sv against dmvr::SyncFifoModel
// (cpp_model/include/dmvr/stream_models.h), cycle by cycle (in_ready_o, out_valid_o,
// out_data_o, level_o) and through a scoreboard (every beat out once, in order), with random
// source idles and sink stalls, at several parameter points and on the Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "Vdmvr_fifo_sync_w32_d16.h"
#include "Vdmvr_fifo_sync_w5_d64.h"
#include "Vdmvr_fifo_sync_w8_d2.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_fifo_sync_netlist.h"
#endif
#include "dmvr/harness/failure.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/stream_dut.h"
#include "dmvr/stream_models.h"
#include "unit_test.h"

namespace {

using dmvr::sim::check_port;
using dmvr::sim::make_dut;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_fifo_sync";
constexpr std::uint64_t kWatchdogCycles = 1000;

// The two streams and level_o.
class FifoPorts : public dmvr::sim::StreamPorts {
 public:
  virtual unsigned level() = 0;
};

template <class V>
class FifoDut final : public dmvr::sim::StreamDut<V, FifoPorts> {
 public:
  using dmvr::sim::StreamDut<V, FifoPorts>::StreamDut;
  unsigned level() override { return this->sim_->level_o; }
};

// One verilated configuration.
struct Point {
  const char* name;
  unsigned width;
  unsigned depth;
  std::unique_ptr<FifoPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

const std::vector<Point> kPoints = {
    {"rtl_w8_d2", 8, 2, &make_dut<FifoDut<Vdmvr_fifo_sync_w8_d2>, FifoPorts>},
    {"rtl_w32_d16", 32, 16, &make_dut<FifoDut<Vdmvr_fifo_sync_w32_d16>, FifoPorts>},
    {"rtl_w5_d64", 5, 64, &make_dut<FifoDut<Vdmvr_fifo_sync_w5_d64>, FifoPorts>},
#ifdef DMVR_NETLIST
    {"netlist_xc7_w32_d16", 32, 16, &make_dut<FifoDut<Vdmvr_fifo_sync_netlist>, FifoPorts>},
#endif
};

struct RunLog {
  StreamLog stream;
  unsigned max_level = 0;
};

// `beats` random beats through the dut and the model, compared cycle by cycle (run_clocked),
// level_o included.
RunLog run(const Point& point, const TrafficProfile& profile, unsigned beats,
           const SinkScript& script = {}) {
  Bench<FifoPorts> bench(kUnit, point);
  FifoPorts& dut = *bench.dut;
  dmvr::SyncFifoModel model(point.depth);
  dmvr::sim::StreamTraffic traffic(bench.label, bench.rng.next(), point.width, profile, beats,
                                   kWatchdogCycles);
  RunLog log;
  dmvr::sim::run_clocked(dut, model, traffic, script, [&] {
    check_port(bench.label, dut.cycle(), "level_o", dut.level(), model.level());
    log.max_level = std::max(log.max_level, dut.level());
  });
  log.stream = traffic.log();
  return log;
}

class FifoSyncRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random idles and stalls: cycle-exact against the model, nothing lost or duplicated.
TEST_P(FifoSyncRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  run(point, profile, 3000);
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoSyncRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class FifoSyncPoint : public ::testing::TestWithParam<Point> {};

// No idles, no stalls: after one cycle of latency one beat per clock, in and out.
TEST_P(FifoSyncPoint, FullThroughput) {
  const unsigned beats = 500;
  dmvr::unit::expect_full_throughput(run(GetParam(), {"none", 0, 0}, beats).stream, beats, 1);
}

// The sink stops for a long time: the FIFO fills to exactly Depth, refuses input while full,
// and after the stall delivers every beat in order.
TEST_P(FifoSyncPoint, BackPressure) {
  const Point& point = GetParam();
  const std::uint64_t stall_from = 20;
  const std::uint64_t stall_to = stall_from + 4 * point.depth + 20;
  const RunLog log = run(point, {"busy", 0, 20}, 8 * point.depth + 100,
                         dmvr::sim::stall_sink(stall_from, stall_to));
  EXPECT_EQ(log.max_level, point.depth);
  EXPECT_GE(log.stream.in_stalls, 2 * point.depth);
}

// Reset in the middle of traffic empties the FIFO; it then works normally.
TEST_P(FifoSyncPoint, ResetWhileFull) {
  const Point& point = GetParam();
  Bench<FifoPorts> bench(kUnit, point);
  FifoPorts& dut = *bench.dut;
  const auto check = [&](const char* port, std::uint64_t rtl, std::uint64_t expected) {
    check_port(bench.label, dut.cycle(), port, rtl, expected);
  };
  dmvr::sim::StreamSource source(bench.rng, 0);
  for (unsigned i = 0; i < point.depth + 3; ++i) {
    source.push(bench.rng.bits(point.width));
  }
  dut.drive(false, 0, false);
  dut.reset();
  for (unsigned i = 0; i < point.depth + 3; ++i) {  // fill it, the sink never ready
    dut.drive(source.valid(), source.data(), false);
    source.edge(dut.in_ready());
    dut.tick();
  }
  dut.drive(false, 0, false);
  check("level_o", dut.level(), point.depth);
  check("in_ready_o", dut.in_ready(), false);
  dut.reset();
  dut.drive(false, 0, true);
  check("level_o", dut.level(), 0);
  check("out_valid_o", dut.out_valid(), false);
  check("in_ready_o", dut.in_ready(), true);
  const std::uint64_t beat = bench.rng.bits(point.width);
  dut.drive(true, beat, true);
  dut.tick();
  dut.drive(false, 0, true);
  check("out_valid_o", dut.out_valid(), true);
  check("out_data_o", dut.out_data(), beat);
}

INSTANTIATE_TEST_SUITE_P(Sweep, FifoSyncPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
