// Unit test: hdl/common/dmvr_skid_buffer.sv against dmvr::SkidBufferModel
// (cpp_model/include/dmvr/stream_models.h), cycle by cycle (in_ready_o, out_valid_o,
// out_data_o) and through a scoreboard (every beat out once, in order), with random source
// idles and sink stalls, at Width 1 and 64 and on the Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "Vdmvr_skid_buffer_w1.h"
#include "Vdmvr_skid_buffer_w64.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_skid_buffer_netlist.h"
#endif
#include "dmvr/harness/failure.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/watchdog.h"
#include "dmvr/stream_models.h"

namespace {

using dmvr::sim::Clocked;
using dmvr::sim::Rng;
using dmvr::sim::Scoreboard;
using dmvr::sim::StreamSink;
using dmvr::sim::StreamSource;
using dmvr::sim::Watchdog;

constexpr const char* kUnit = "dmvr_skid_buffer";
constexpr std::uint64_t kWatchdogCycles = 1000;

// The unit's ports, whatever the verilated configuration.
class SkidPorts {
 public:
  virtual ~SkidPorts() = default;
  // Drive the inputs for this cycle and let combinational logic settle.
  virtual void drive(bool in_valid, std::uint64_t in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual std::uint64_t out_data() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class Model>
class SkidDut final : public SkidPorts {
 public:
  SkidDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void drive(bool in_valid, std::uint64_t in_data, bool out_ready) override {
    sim_->in_valid_i = in_valid;
    sim_->in_data_i = static_cast<std::remove_reference_t<decltype(sim_->in_data_i)>>(in_data);
    sim_->out_ready_i = out_ready;
    sim_.eval();
  }
  bool in_ready() override { return sim_->in_ready_o; }
  bool out_valid() override { return sim_->out_valid_o; }
  std::uint64_t out_data() override { return sim_->out_data_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  Clocked<Model> sim_;
};

// One verilated configuration.
struct Point {
  const char* name;
  unsigned width;
  std::unique_ptr<SkidPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

template <class Model>
std::unique_ptr<SkidPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<SkidDut<Model>>(name, seed);
}

const std::vector<Point> kPoints = {
    {"rtl_w1", 1, &make<Vdmvr_skid_buffer_w1>},
    {"rtl_w64", 64, &make<Vdmvr_skid_buffer_w64>},
#ifdef DMVR_NETLIST
    {"netlist_xc7_w64", 64, &make<Vdmvr_skid_buffer_netlist>},
#endif
};

struct Profile {
  const char* name;
  unsigned idle_percent;   // source
  unsigned stall_percent;  // sink
};

void PrintTo(const Profile& profile, std::ostream* os) { *os << profile.name; }

const std::vector<Profile> kProfiles = {
    {"idle0_stall0", 0, 0},     {"idle0_stall50", 0, 50},   {"idle50_stall0", 50, 0},
    {"idle30_stall30", 30, 30}, {"idle10_stall90", 10, 90}, {"idle90_stall10", 90, 10},
};

std::string current_test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name();
}

std::string unit_label(const Point& point) { return std::string(kUnit) + "[" + point.name + "]"; }

void check(const std::string& unit, const SkidPorts& dut, const char* signal, std::uint64_t rtl,
           std::uint64_t model) {
  if (rtl != model) {
    dmvr::sim::fail(unit, dut.cycle(),
                    std::string(signal) + " = " + dmvr::sim::hex(rtl) + ", model says " +
                        dmvr::sim::hex(model));
  }
}

struct RunLog {
  std::vector<std::uint64_t> in_cycles;   // cycle of each input beat
  std::vector<std::uint64_t> out_cycles;  // cycle of each output beat
  unsigned not_ready_cycles = 0;
};

// Send `beats` random beats through the dut and the model side by side; before every edge the
// dut's outputs must equal the model's; every output beat goes through the scoreboard.
template <class Script>
RunLog run(const Point& point, const Profile& profile, unsigned beats, Script script) {
  const std::string name = current_test_name();
  const std::string unit = unit_label(point);
  Rng rng(dmvr::sim::test_seed(name));
  std::unique_ptr<SkidPorts> dut = point.make(name, rng.next());
  dmvr::SkidBufferModel model;
  StreamSource source(rng, profile.idle_percent);
  StreamSink sink(rng, profile.stall_percent);
  Scoreboard<> scoreboard(unit);
  Watchdog watchdog(unit, kWatchdogCycles);
  RunLog log;

  for (unsigned i = 0; i < beats; ++i) {
    source.push(rng.bits(point.width));
  }
  dut->drive(false, 0, false);
  dut->reset();
  model.reset();

  while (scoreboard.matched() < beats) {
    script(dut->cycle(), sink);
    const bool in_valid = source.valid();
    const std::uint64_t in_data = source.data();
    const bool out_ready = sink.ready();
    dut->drive(in_valid, in_data, out_ready);

    check(unit, *dut, "in_ready_o", dut->in_ready(), model.in_ready());
    check(unit, *dut, "out_valid_o", dut->out_valid(), model.out_valid());
    if (model.out_valid()) {
      check(unit, *dut, "out_data_o", dut->out_data(), model.out_data());
    }
    log.not_ready_cycles += dut->in_ready() ? 0 : 1;

    const std::uint64_t out_data = dut->out_data();
    const bool in_moved = source.edge(dut->in_ready());
    const bool out_moved = sink.edge(dut->out_valid());
    model.edge(in_valid, in_data, out_ready);
    if (in_moved) {
      scoreboard.expect(in_data);
      log.in_cycles.push_back(dut->cycle());
    }
    if (out_moved) {
      scoreboard.observe(out_data, dut->cycle());
      log.out_cycles.push_back(dut->cycle());
    }
    watchdog.cycle(dut->cycle(), in_moved || out_moved);
    dut->tick();
  }
  for (int i = 0; i < 4; ++i) {  // drained: nothing extra comes out
    dut->drive(false, 0, true);
    check(unit, *dut, "out_valid_o", dut->out_valid(), false);
    dut->tick();
  }
  scoreboard.finish(dut->cycle());
  EXPECT_EQ(source.pending(), 0u);
  return log;
}

void no_script(std::uint64_t, StreamSink&) {}

class SkidRandom : public ::testing::TestWithParam<std::tuple<Point, Profile>> {};

// Random idles and stalls: cycle-exact against the model, nothing lost or duplicated.
TEST_P(SkidRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  run(point, profile, 3000, no_script);
}

INSTANTIATE_TEST_SUITE_P(
    Sweep, SkidRandom,
    ::testing::Combine(::testing::ValuesIn(kPoints), ::testing::ValuesIn(kProfiles)),
    [](const auto& info) {
      return std::string(std::get<0>(info.param).name) + "_" + std::get<1>(info.param).name;
    });

class SkidPoint : public ::testing::TestWithParam<Point> {};

// No idles, no stalls: after one cycle of latency one beat per clock, ready never drops.
TEST_P(SkidPoint, FullThroughput) {
  const Point& point = GetParam();
  const unsigned beats = 500;
  const RunLog log = run(point, Profile{"none", 0, 0}, beats, no_script);
  ASSERT_EQ(log.in_cycles.size(), beats);
  ASSERT_EQ(log.out_cycles.size(), beats);
  EXPECT_EQ(log.out_cycles.front(), log.in_cycles.front() + 1) << "latency";
  EXPECT_EQ(log.in_cycles.back() - log.in_cycles.front(), beats - 1) << "input stalled";
  EXPECT_EQ(log.out_cycles.back() - log.out_cycles.front(), beats - 1) << "output bubbles";
  EXPECT_EQ(log.not_ready_cycles, 0u);
}

// The sink stops: the buffer fills (output and skid register), holds ready low until the sink
// resumes, and loses nothing.
TEST_P(SkidPoint, BackPressure) {
  const Point& point = GetParam();
  const std::uint64_t stall_from = 10;
  const std::uint64_t stall_to = 40;
  const RunLog log = run(point, Profile{"busy", 0, 0}, 200, [&](std::uint64_t cycle,
                                                               StreamSink& sink) {
    sink.hold(cycle >= stall_from && cycle < stall_to);
  });
  // Beats inside when the stall ends: one in the output register, one in the skid register.
  std::size_t in_before = 0;
  std::size_t out_before = 0;
  for (std::uint64_t c : log.in_cycles) {
    in_before += c < stall_to ? 1 : 0;
  }
  for (std::uint64_t c : log.out_cycles) {
    out_before += c < stall_to ? 1 : 0;
  }
  EXPECT_EQ(in_before - out_before, 2u);
  EXPECT_GE(log.not_ready_cycles, stall_to - stall_from - 1);
}

INSTANTIATE_TEST_SUITE_P(Sweep, SkidPoint, ::testing::ValuesIn(kPoints),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
