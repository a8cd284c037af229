// Unit test: hdl/raycast/dmvr_interpolate.sv against dmvr::interpolate()
// (cpp_model/include/dmvr/fixed/interpolate.h), bit-exact on every output beat through a
// scoreboard (so the latency is free), with random source idles and sink stalls, in every
// configuration of hdl/configs (each with its own side-band width) and on the Yosys xc7 netlist
// of the default one. Voxel words come from dmvr::pack_voxel with random and extreme fields
// (density 0 and 2^D - 1, gradients -2^(G-1), -(2^(G-1) - 1), 2^(G-1) - 1, alternating
// neighbours) and, in some beats, random raw words (bits above D + 3G must be ignored);
// weights random in [0, 2^W] with 0, 1, 2^(W-1), 2^W - 1 and 2^W favoured.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/interpolate.h"
#include "dmvr/fixed/voxel_word.h"
#include "dmvr/formats.h"
#include "dmvr/formats_io.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/stream_dut.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"
#include "interpolate_points.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::unit::Bits;
using dmvr::unit::to_port;
using dmvr::unit::from_port;
using dmvr::unit::sext;
using dmvr::sim::Rng;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_interpolate";
constexpr std::uint64_t kWatchdogCycles = 1000;
constexpr unsigned kLatency = 3;
// Beats held inside when the sink stops: the x and y stage registers, the output skid buffer's
// two registers.
constexpr unsigned kCapacity = 4;

// A beat of any width, as 32-bit words LSB first (the ports are wider than 64 bits).

// Verilator port <-> Bits: CData..QData up to 64 bits, VlWide<N> above.

// The stream formats of one configuration and side-band width (the module header's layout).
struct Layout {
  Layout(const dmvr::Formats& formats, unsigned side_width)
      : f(formats), side(side_width), w(static_cast<unsigned>(f.weight_bits)),
        d(static_cast<unsigned>(f.density_bits)), g(static_cast<unsigned>(f.gradient_bits)) {}
  unsigned in_width() const { return 3 * (w + 1) + 8 * 32 + side; }
  unsigned out_width() const { return (d + w) + 3 * (g + w) + side; }
  dmvr::Formats f;
  unsigned side, w, d, g;
};

struct Sample {
  std::array<std::uint32_t, 8> words{};
  dmvr::Vec3i weight{};
  std::uint64_t side = 0;
};

Bits encode(const Layout& l, const Sample& s) {
  Bits bits(l.in_width());
  for (unsigned a = 0; a < 3; ++a) {
    bits.put(a * (l.w + 1), l.w + 1, static_cast<std::uint64_t>(s.weight[a]));
  }
  const unsigned vox = 3 * (l.w + 1);
  for (unsigned i = 0; i < 8; ++i) bits.put(vox + 32 * i, 32, s.words[i]);
  bits.put(vox + 8 * 32, l.side, s.side);
  return bits;
}

// An output beat, decoded (every bit of out_data_o is in one field).
struct Result {
  dmvr::InterpolatedSample sample;
  std::uint64_t side = 0;
  bool operator==(const Result&) const = default;
};

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  r.sample.density = static_cast<int64_t>(bits.get(0, l.d + l.w));
  for (unsigned a = 0; a < 3; ++a) {
    r.sample.gradient[a] = sext(bits.get(l.d + l.w + a * (l.g + l.w), l.g + l.w), l.g + l.w);
  }
  r.side = bits.get((l.d + l.w) + 3 * (l.g + l.w), l.side);
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{density " << r.sample.density << ", gradient (" << r.sample.gradient[0] << ", "
     << r.sample.gradient[1] << ", " << r.sample.gradient[2] << "), side 0x" << std::hex
     << r.side << "}";
  return os.str();
}

Result expected(const Layout& l, const Sample& s) {
  return {dmvr::interpolate(s.words, s.weight, l.f), s.side};
}

// ---- Stimulus ----

int64_t weight(Rng& rng, unsigned w) {
  const int64_t one = int64_t{1} << w;
  switch (rng.below(10)) {
    case 0: return 0;
    case 1: return one;
    case 2: return 1;
    case 3: return one - 1;
    case 4: return one / 2;
    default: return static_cast<int64_t>(rng.below(static_cast<std::uint32_t>(one) + 1));
  }
}

dmvr::VoxelFields random_fields(Rng& rng, const Layout& l) {
  dmvr::VoxelFields v;
  v.density = static_cast<int64_t>(rng.bits(l.d));
  for (auto& g : v.gradient) g = sext(rng.bits(l.g), l.g);
  return v;
}

// A field value from the ends of its range, or random.
dmvr::VoxelFields extreme_fields(Rng& rng, const Layout& l) {
  const int64_t dmax = (int64_t{1} << l.d) - 1, gmax = (int64_t{1} << (l.g - 1)) - 1;
  dmvr::VoxelFields v = random_fields(rng, l);
  const int64_t dens[] = {0, dmax, v.density};
  v.density = dens[rng.below(3)];
  for (auto& g : v.gradient) {
    const int64_t grads[] = {-gmax - 1, -gmax, gmax, 0, g};
    g = grads[rng.below(5)];
  }
  return v;
}

// One of the whole-sample patterns: every neighbour alike, or alternating between the ends of
// the ranges (the largest differences at every stage).
std::array<dmvr::VoxelFields, 8> pattern(unsigned kind, const Layout& l) {
  const int64_t dmax = (int64_t{1} << l.d) - 1, gmax = (int64_t{1} << (l.g - 1)) - 1;
  std::array<dmvr::VoxelFields, 8> v{};
  for (unsigned i = 0; i < 8; ++i) {
    // The neighbour's side of the split: by parity, or by dx, dy or dz alone.
    bool hi = false;
    switch (kind % 4) {
      case 0: hi = __builtin_popcount(i) & 1; break;
      case 1: hi = i & 1; break;
      case 2: hi = (i >> 1) & 1; break;
      default: hi = (i >> 2) & 1; break;
    }
    switch (kind / 4) {
      case 0:  // all density max, all gradients max
        v[i].density = dmax;
        for (auto& g : v[i].gradient) g = gmax;
        break;
      case 1:  // all zero
        break;
      case 2:  // density max, gradients at the most negative value
        v[i].density = dmax;
        for (auto& g : v[i].gradient) g = -gmax - 1;
        break;
      default:  // alternating ends
        v[i].density = hi ? dmax : 0;
        for (unsigned a = 0; a < 3; ++a) {
          const bool up = hi ^ (a == 1);
          v[i].gradient[a] = up ? gmax : (a == 2 ? -gmax : -gmax - 1);
        }
        break;
    }
  }
  return v;
}

Sample random_sample(Rng& rng, const Layout& l) {
  Sample s;
  const unsigned kind = rng.below(8);
  if (kind == 0) {
    const auto v = pattern(rng.below(16), l);
    for (unsigned i = 0; i < 8; ++i) s.words[i] = dmvr::pack_voxel(v[i], l.f);
  } else if (kind == 1) {
    // Raw words: every bit random, including those above D + 3G.
    for (auto& w : s.words) w = static_cast<std::uint32_t>(rng.bits(32));
  } else {
    for (auto& w : s.words) {
      w = dmvr::pack_voxel(kind < 5 ? extreme_fields(rng, l) : random_fields(rng, l), l.f);
    }
  }
  for (auto& w : s.weight) w = weight(rng, l.w);
  s.side = rng.bits(l.side);
  return s;
}

// Every pattern with every weight from {0, 1, 2^W - 1, 2^W} on every axis.
std::vector<Sample> corner_samples(Rng& rng, const Layout& l) {
  const int64_t one = int64_t{1} << l.w;
  const int64_t ws[] = {0, 1, one - 1, one};
  std::vector<Sample> out;
  for (unsigned kind = 0; kind < 16; ++kind) {
    const auto v = pattern(kind, l);
    for (int64_t wx : ws)
      for (int64_t wy : ws)
        for (int64_t wz : ws) {
          Sample s;
          for (unsigned i = 0; i < 8; ++i) s.words[i] = dmvr::pack_voxel(v[i], l.f);
          s.weight = {wx, wy, wz};
          s.side = rng.bits(l.side);
          out.push_back(s);
        }
  }
  return out;
}

// ---- The dut ----

class InterpPorts {
 public:
  virtual ~InterpPorts() = default;
  virtual void drive(bool in_valid, const Bits& in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out_data(unsigned width) = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class InterpDut final : public InterpPorts {
 public:
  InterpDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void drive(bool in_valid, const Bits& in_data, bool out_ready) override {
    sim_->in_valid_i = in_valid;
    to_port(sim_->in_data_i, in_data);
    sim_->out_ready_i = out_ready;
    sim_.eval();
  }
  bool in_ready() override { return sim_->in_ready_o; }
  bool out_valid() override { return sim_->out_valid_o; }
  Bits out_data(unsigned width) override { return from_port(sim_->out_data_o, width); }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<InterpPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<InterpDut<V>>(name, seed);
}

// One verilated point: a configuration with its side-band width, RTL or netlist.
struct Point {
  const char* name;
  const char* config;
  unsigned side;
  unsigned beats;  // per random run (the netlist simulates far more slowly)
  std::unique_ptr<InterpPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();  // the widths its package was generated with
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_INTERP_POINT(config, side)                                    \
  {"rtl_" #config, #config, side, 20000, &make<Vdmvr_interpolate_##config>,       \
   &dmvr::sim::package_formats<Vdmvr_interpolate_##config##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_INTERP_POINTS(DMVR_INTERP_POINT)
#ifdef DMVR_NETLIST
    // The netlist has no package of its own: it was synthesised from the default one.
    {"netlist_xc7_default", "default", DMVR_INTERP_NETLIST_SIDE, 3000,
     &make<Vdmvr_interpolate_netlist>,
     &dmvr::sim::package_formats<Vdmvr_interpolate_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_INTERP_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.side);
}

// The samples through the dut, every output beat compared with dmvr::interpolate() of the
// input beat it came from, in order; then 4 drained cycles in which nothing more comes out.
StreamLog run(InterpPorts& dut, const std::string& label, Rng& rng, const Layout& l,
              const std::vector<Sample>& samples, const TrafficProfile& profile,
              const SinkScript& script = {}) {
  dmvr::sim::StreamSource source(rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(rng, profile.stall_percent);
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, kWatchdogCycles);
  for (std::size_t i = 0; i < samples.size(); ++i) source.push(i);
  StreamLog log;
  Bits idle(l.in_width());
  dut.drive(false, idle, false);
  dut.reset();
  while (scoreboard.matched() < samples.size()) {
    if (script) script(dut.cycle(), sink);
    const bool in_valid = source.valid();
    const std::size_t index = static_cast<std::size_t>(source.data());
    if (!in_valid) {  // garbage while idle: the unit must not take it
      for (auto& w : idle.words()) w = static_cast<std::uint32_t>(rng.next());
    }
    dut.drive(in_valid, in_valid ? encode(l, samples[index]) : idle, sink.ready());
    const bool in_ready = dut.in_ready(), out_valid = dut.out_valid();
    bool moved = false;
    log.in_stalls += in_ready ? 0 : 1;
    if (source.edge(in_ready)) {
      scoreboard.expect(expected(l, samples[index]));
      log.in_at.push_back(dut.cycle());
      moved = true;
    }
    if (sink.edge(out_valid)) {
      scoreboard.observe(decode(l, dut.out_data(l.out_width())), dut.cycle());
      log.out_at.push_back(dut.cycle());
      moved = true;
    }
    log.max_inside =
        std::max<std::uint64_t>(log.max_inside, log.in_at.size() - log.out_at.size());
    watchdog.cycle(dut.cycle(), moved);
    dut.tick();
  }
  for (int i = 0; i < 4; ++i) {
    dut.drive(false, idle, true);
    dmvr::sim::check_port(label, dut.cycle(), "out_valid_o (drained)", dut.out_valid(), false);
    dut.tick();
  }
  scoreboard.finish(dut.cycle());
  if (source.pending() != 0) {
    dmvr::sim::fail(label, dut.cycle(),
                    std::to_string(source.pending()) + " beat(s) never went in");
  }
  return log;
}

std::vector<Sample> random_samples(Rng& rng, const Layout& l, unsigned n) {
  std::vector<Sample> out;
  for (unsigned i = 0; i < n; ++i) out.push_back(random_sample(rng, l));
  return out;
}

class InterpolateRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random and extreme samples, random idles and stalls: every beat equals the model's.
TEST_P(InterpolateRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  const Layout l = layout(point);
  Bench<InterpPorts> bench(kUnit, point);
  const std::vector<Sample> samples = random_samples(bench.rng, l, point.beats);
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, samples, profile);
  EXPECT_EQ(log.out_at.size(), samples.size());
}

INSTANTIATE_TEST_SUITE_P(Sweep, InterpolateRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class InterpolatePoint : public ::testing::TestWithParam<Point> {};

// The generated package's widths are the configuration's (formats_check.h).
TEST_P(InterpolatePoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// Every whole-sample pattern crossed with the weights 0, 1, 2^W - 1 and 2^W on each axis.
TEST_P(InterpolatePoint, Corners) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<InterpPorts> bench(kUnit, point);
  const std::vector<Sample> samples = corner_samples(bench.rng, l);
  run(*bench.dut, bench.label, bench.rng, l, samples, {"idle30_stall30", 30, 30});
}

// No idles, no stalls: one beat per clock in and out, each kLatency cycles after it went in.
TEST_P(InterpolatePoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<InterpPorts> bench(kUnit, point);
  const unsigned beats = 500;
  const std::vector<Sample> samples = random_samples(bench.rng, l, beats);
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, samples, {"none", 0, 0});
  dmvr::unit::expect_full_throughput(log, beats, kLatency);
}

// The sink stops for a long time while the source keeps sending: the unit fills to its
// capacity, refuses input, and after the stall delivers every beat once, in order.
TEST_P(InterpolatePoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<InterpPorts> bench(kUnit, point);
  const std::vector<Sample> samples = random_samples(bench.rng, l, 400);
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, samples, {"busy", 0, 20},
                            dmvr::sim::stall_sink(20, 80));
  EXPECT_EQ(log.max_inside, kCapacity);
  EXPECT_GE(log.in_stalls, 50u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, InterpolatePoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
