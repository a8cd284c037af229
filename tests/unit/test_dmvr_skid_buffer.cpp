// Unit test: hdl/common/dmvr_skid_buffer.sv against dmvr::SkidBufferModel
// (cpp_model/include/dmvr/stream_models.h), cycle by cycle (in_ready_o, out_valid_o,
// out_data_o) and through a scoreboard (every beat out once, in order), with random source
// idles and sink stalls, at Width 1 and 64 and on the Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "Vdmvr_skid_buffer_w1.h"
#include "Vdmvr_skid_buffer_w64.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_skid_buffer_netlist.h"
#endif
#include "dmvr/harness/stream_dut.h"
#include "dmvr/stream_models.h"
#include "unit_test.h"

namespace {

using dmvr::sim::make_dut;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamDut;
using dmvr::sim::StreamLog;
using dmvr::sim::StreamPorts;
using dmvr::sim::TrafficProfile;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_skid_buffer";
constexpr std::uint64_t kWatchdogCycles = 1000;

// One verilated configuration.
struct Point {
  const char* name;
  unsigned width;
  std::unique_ptr<StreamPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

const std::vector<Point> kPoints = {
    {"rtl_w1", 1, &make_dut<StreamDut<Vdmvr_skid_buffer_w1>>},
    {"rtl_w64", 64, &make_dut<StreamDut<Vdmvr_skid_buffer_w64>>},
#ifdef DMVR_NETLIST
    {"netlist_xc7_w64", 64, &make_dut<StreamDut<Vdmvr_skid_buffer_netlist>>},
#endif
};

// `beats` random beats through the dut and the model, compared cycle by cycle (run_clocked).
StreamLog run(const Point& point, const TrafficProfile& profile, unsigned beats,
              const SinkScript& script = {}) {
  dmvr::unit::Bench<StreamPorts> bench(kUnit, point);
  dmvr::SkidBufferModel model;
  dmvr::sim::StreamTraffic traffic(bench.label, bench.rng.next(), point.width, profile, beats,
                                   kWatchdogCycles);
  dmvr::sim::run_clocked(*bench.dut, model, traffic, script);
  return traffic.log();
}

class SkidRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random idles and stalls: cycle-exact against the model, nothing lost or duplicated.
TEST_P(SkidRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  run(point, profile, 3000);
}

INSTANTIATE_TEST_SUITE_P(Sweep, SkidRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class SkidPoint : public ::testing::TestWithParam<Point> {};

// No idles, no stalls: after one cycle of latency one beat per clock, ready never drops.
TEST_P(SkidPoint, FullThroughput) {
  const unsigned beats = 500;
  dmvr::unit::expect_full_throughput(run(GetParam(), {"none", 0, 0}, beats), beats, 1);
}

// The sink stops: the buffer fills (output and skid register), holds ready low until the sink
// resumes, and loses nothing.
TEST_P(SkidPoint, BackPressure) {
  const std::uint64_t stall_from = 10;
  const std::uint64_t stall_to = 40;
  const StreamLog log =
      run(GetParam(), {"busy", 0, 0}, 200, dmvr::sim::stall_sink(stall_from, stall_to));
  // Beats inside when the stall ends: one in the output register, one in the skid register.
  const auto before_end = [&](std::uint64_t at) { return at < stall_to; };
  EXPECT_EQ(std::count_if(log.in_at.begin(), log.in_at.end(), before_end) -
                std::count_if(log.out_at.begin(), log.out_at.end(), before_end),
            2);
  EXPECT_GE(log.in_stalls, stall_to - stall_from - 1);
}

INSTANTIATE_TEST_SUITE_P(Sweep, SkidPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
