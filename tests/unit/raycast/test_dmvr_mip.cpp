// Unit test: hdl/raycast/dmvr_mip.sv against the MIP loop of render_ray_fixed()
// (cpp_model/src/fixed/pipeline.cpp: the ray's largest interpolated density, the empty ray
// black) and, with mip_i = 0, against the identity. Rays of random lengths (0 via `empty`, 1,
// short, long) with random and extreme densities (0, the largest (2^D - 1)·2^W, runs of one
// value, rising and falling ramps so the maximum is first, last or inside), random pass and ray
// fields, MIP frames alternating with pass-through frames, random source idles and sink
// stalls, in the default and narrow configurations, with 8 ray slots (rays interleaved beat by
// beat, each slot's in order) and on the Yosys xc7 netlist. Every beat is scoreboarded;
// samples_o is compared with the model's count at every cycle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <iostream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "dmvr/formats.h"
#include "dmvr/formats_io.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/stream_dut.h"
#include "dmvr/harness/watchdog.h"
#include "mip_models.h"
#include "unit_test.h"

namespace {

using dmvr::Formats;
using dmvr::sim::check_port;
using dmvr::sim::Rng;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_mip";
constexpr std::uint64_t kWatchdogCycles = 2000;
constexpr unsigned kPassWidth = DMVR_MIP_PASS;
constexpr unsigned kRayBits = 8;  // the RTL's default

class MipPorts : public dmvr::sim::StreamPorts {
 public:
  virtual void set_mip(bool mip) = 0;
  virtual std::uint64_t samples() = 0;
};

template <class V>
class MipDut final : public dmvr::sim::StreamDut<V, MipPorts> {
 public:
  using dmvr::sim::StreamDut<V, MipPorts>::StreamDut;
  void set_mip(bool mip) override { this->sim_->mip_i = mip; }
  std::uint64_t samples() override { return this->sim_->samples_o; }
};

struct Point {
  const char* name;
  const char* config;
  Formats (*built)();
  std::unique_ptr<MipPorts> (*make)(const std::string& name, std::uint64_t seed);
  unsigned slots;  // RaySlots
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_MIP_POINT(config, cls)                                     \
  {"rtl_" #config, #config, &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>, \
   &dmvr::sim::make_dut<MipDut<cls>, MipPorts>, 1},
const std::vector<Point> kPoints = {
    DMVR_MIP_MODELS(DMVR_MIP_POINT)
    {"rtl_default_slots8", "default", &dmvr::sim::package_formats<Vdmvr_mip_slots_dmvr_fixed_pkg>,
     &dmvr::sim::make_dut<MipDut<Vdmvr_mip_slots>, MipPorts>, 8},
#ifdef DMVR_NETLIST
    // The netlist has no package: it is the default configuration's RTL.
    {"netlist_xc7_default", "default",
     &dmvr::sim::package_formats<Vdmvr_mip_default_dmvr_fixed_pkg>,
     &dmvr::sim::make_dut<MipDut<Vdmvr_mip_netlist>, MipPorts>, 1},
#endif
};
#undef DMVR_MIP_POINT

// A beat: density, pass, ctl (first, last, empty, ray).
struct Beat {
  std::int64_t density = 0;
  std::uint64_t pass = 0;
  bool first = false, last = false, empty = false;
  std::uint64_t ray = 0;
};

class Stimulus {
 public:
  Stimulus(const Formats& f, Rng& rng) : f_(f), rng_(rng) {}

  std::uint64_t pack(const Beat& b) const {
    const unsigned dw = static_cast<unsigned>(f_.density_bits + f_.weight_bits);
    const std::uint64_t ctl = std::uint64_t{b.first} | std::uint64_t{b.last} << 1 |
                              std::uint64_t{b.empty} << 2 | b.ray << 3;
    return static_cast<std::uint64_t>(b.density) | b.pass << dw | ctl << (dw + kPassWidth);
  }

  // A ray of n samples (0: one empty beat with junk density and pass).
  std::vector<Beat> ray(std::int64_t n) {
    const std::uint64_t id = next_ray_++ & ((1u << kRayBits) - 1);
    const unsigned dw = static_cast<unsigned>(f_.density_bits + f_.weight_bits);
    const std::int64_t top = ((std::int64_t{1} << f_.density_bits) - 1) << f_.weight_bits;
    if (n == 0) {
      return {{static_cast<std::int64_t>(rng_.bits(dw)), rng_.bits(kPassWidth), true, true, true,
               id}};
    }
    const unsigned style = rng_.below(5);
    const std::int64_t base = rng_.below(static_cast<std::uint32_t>(top) + 1);
    std::vector<Beat> beats;
    for (std::int64_t k = 0; k < n; ++k) {
      std::int64_t d;
      switch (style) {
        case 0: d = base; break;                                      // one value
        case 1: d = std::min(top, base + k * 37); break;              // rising: max last
        case 2: d = std::max<std::int64_t>(0, base - k * 37); break;  // falling: max first
        case 3: d = rng_.percent(50) ? 0 : top; break;                // the extremes
        default: d = rng_.below(static_cast<std::uint32_t>(top) + 1); break;
      }
      beats.push_back({d, rng_.bits(kPassWidth), k == 0, k == n - 1, false, id});
    }
    return beats;
  }

  std::int64_t length() {
    const unsigned r = rng_.below(100);
    if (r < 12) return 0;
    if (r < 24) return 1;
    if (r < 90) return 2 + rng_.below(30);
    return 32 + rng_.below(300);
  }

 private:
  const Formats& f_;
  Rng& rng_;
  std::uint64_t next_ray_ = 0;
};

struct Frame {
  bool mip = false;
  std::vector<std::vector<Beat>> rays;
};

// Sends the frames' beats (draining between frames, where mip_i changes); every output beat
// scoreboarded, samples_o checked every cycle.
StreamLog run(const TrafficProfile& profile, const std::vector<Frame>& frames,
              Bench<MipPorts>& bench, const Stimulus& stim, unsigned slots) {
  MipPorts& dut = *bench.dut;
  Rng traffic_rng(bench.rng.next());
  dmvr::sim::StreamSource source(traffic_rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(traffic_rng, profile.stall_percent);
  dmvr::sim::Scoreboard<> out(bench.label + " out");
  dmvr::sim::Watchdog watchdog(bench.label, kWatchdogCycles);
  StreamLog log;
  std::deque<bool> counted;  // per beat in the source: counted by samples_o
  std::uint64_t samples = 0;

  dut.set_mip(false);
  dut.drive(false, 0, false);
  dut.reset();
  // A beat in and, if any, the beat that follows it out.
  struct Step {
    Beat in;
    std::optional<Beat> out;
  };
  for (const Frame& frame : frames) {
    dut.set_mip(frame.mip);
    std::vector<std::vector<Step>> rays;
    for (const std::vector<Beat>& ray : frame.rays) {
      std::int64_t largest = -1;  // the model's loop
      std::vector<Step> steps;
      for (const Beat& beat : ray) {
        steps.push_back({beat, frame.mip ? std::nullopt : std::optional<Beat>(beat)});
        if (!beat.empty && beat.density > largest) largest = beat.density;
      }
      if (frame.mip) {
        Beat reduced = ray.back();
        if (!reduced.empty) {
          reduced.density = largest;
          reduced.first = true;
        }
        steps.back().out = reduced;
      }
      rays.push_back(std::move(steps));
    }
    const auto slot_of = [&](std::size_t r) { return rays[r].front().in.ray & (slots - 1); };
    for (const Step& step : dmvr::unit::interleave_slots(rays, slots, slot_of, bench.rng)) {
      source.push(stim.pack(step.in));
      counted.push_back(frame.mip && !step.in.empty);
      if (step.out) out.expect(stim.pack(*step.out));
    }
    while (out.outstanding() != 0 || source.pending() != 0) {
      dut.drive(source.valid(), source.data(), sink.ready());
      check_port(bench.label, dut.cycle(), "samples_o", dut.samples(), samples);
      bool moved = false;
      const bool in_ready = dut.in_ready();
      log.in_stalls += in_ready ? 0 : 1;
      if (source.edge(in_ready)) {
        samples += counted.front() ? 1 : 0;
        counted.pop_front();
        log.in_at.push_back(dut.cycle());
        moved = true;
      }
      const bool out_valid = dut.out_valid();
      const std::uint64_t data = dut.out_data();
      if (sink.edge(out_valid)) {
        out.observe(data, dut.cycle());
        log.out_at.push_back(dut.cycle());
        moved = true;
      }
      watchdog.cycle(dut.cycle(), moved);
      dut.tick();
    }
    for (int i = 0; i < 3; ++i) {
      dut.drive(false, 0, true);
      check_port(bench.label, dut.cycle(), "out_valid_o (drained)", dut.out_valid(), false);
      dut.tick();
    }
  }
  out.finish(dut.cycle());
  return log;
}

Formats formats_of(const Point& point) {
  const Formats f = dmvr::load_formats(dmvr::config_file(point.config));
  dmvr::sim::require_formats(point.name, point.built(), f);
  return f;
}

class MipRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

TEST_P(MipRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  Bench<MipPorts> bench(kUnit, point, profile.name);
  const Formats f = formats_of(point);
  Stimulus stim(f, bench.rng);
  std::vector<Frame> frames;
  for (int n = 0; n < 4; ++n) {
    Frame frame{n % 2 == 0, {}};
    for (int i = 0; i < 150; ++i) frame.rays.push_back(stim.ray(stim.length()));
    frames.push_back(std::move(frame));
  }
  const StreamLog log = run(profile, frames, bench, stim, point.slots);
  std::cout << bench.label << ": " << log.in_at.size() << " beats in, " << log.out_at.size()
            << " out\n";
}

INSTANTIATE_TEST_SUITE_P(Sweep, MipRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class MipPoint : public ::testing::TestWithParam<Point> {};

// Without idles or stalls a MIP ray takes one cycle per sample: the input never waits.
TEST_P(MipPoint, FullThroughput) {
  const Point& point = GetParam();
  Bench<MipPorts> bench(kUnit, point);
  const Formats f = formats_of(point);
  Stimulus stim(f, bench.rng);
  for (const bool mip : {true, false}) {
    Frame frame{mip, {}};
    for (int i = 0; i < 50; ++i) frame.rays.push_back(stim.ray(1 + i % 7));
    const StreamLog log = run({"none", 0, 0}, {frame}, bench, stim, point.slots);
    dmvr::unit::expect_gapless(log.in_at, "input");
    EXPECT_EQ(log.in_stalls, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, MipPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
