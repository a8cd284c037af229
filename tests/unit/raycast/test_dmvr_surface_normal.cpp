// Unit test: hdl/raycast/dmvr_surface_normal.sv against dmvr::surface_normal()
// (cpp_model/include/dmvr/fixed/surface_normal.h), bit-exact on every output beat (g2, normal,
// magnitude, side band) through a scoreboard, with random source idles and sink stalls, in the
// default and narrow configurations and on the Yosys xc7 netlist of the default one. The rsqrt
// SEED table is the host's (make_rsqrt_seed), written through the seed port. Gradients: zero,
// the largest (-2^(GW-1) and 2^(GW-1) - 1 on every axis), one axis only, ties between axes,
// +-1, powers of two, and random of every size.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/surface_normal.h"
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
#include "surface_normal_models.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::unit::Bits;
using dmvr::unit::to_port;
using dmvr::unit::from_port;
using dmvr::unit::mask;
using dmvr::unit::pick;
using dmvr::unit::sext;
using dmvr::sim::Rng;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_surface_normal";
constexpr std::uint64_t kWatchdogCycles = 1000;

// ---- Beats of any width ----

// ---- Layout (the module header's) ----

struct Layout {
  Layout(const dmvr::Formats& formats, unsigned side_width)
      : f(formats), side(side_width), gw(static_cast<unsigned>(f.gradient_bits + f.weight_bits)),
        nf(static_cast<unsigned>(f.normal_frac)) {}
  unsigned g2() const { return 2 * gw; }
  unsigned in_width() const { return 3 * gw + side; }
  unsigned out_width() const { return g2() + 3 * (nf + 2) + gw + 1 + side; }
  // dmvr_rsqrt's latency plus the unit's own four stages.
  unsigned latency() const { return 4 + 3 + 3 * static_cast<unsigned>(f.newton_steps); }
  dmvr::Formats f;
  unsigned side, gw, nf;
};

struct Beat {
  int64_t g[3] = {0, 0, 0};
  std::uint64_t side = 0;
};

struct Result {
  dmvr::SurfaceNormal normal;
  std::uint64_t side = 0;
  bool operator==(const Result&) const = default;
};

Bits encode(const Layout& l, const Beat& b) {
  Bits bits(l.in_width());
  for (unsigned i = 0; i < 3; ++i) bits.put(i * l.gw, l.gw, mask(b.g[i], l.gw));
  bits.put(3 * l.gw, l.side, b.side);
  return bits;
}

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  unsigned pos = 0;
  r.normal.g2 = static_cast<int64_t>(bits.get(pos, l.g2()));
  pos += l.g2();
  for (unsigned i = 0; i < 3; ++i) r.normal.n[i] = sext(bits.get(pos + i * (l.nf + 2), l.nf + 2), l.nf + 2);
  pos += 3 * (l.nf + 2);
  r.normal.magnitude = static_cast<int64_t>(bits.get(pos, l.gw + 1));
  pos += l.gw + 1;
  r.side = bits.get(pos, l.side);
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{g2 " << r.normal.g2 << ", n (" << r.normal.n[0] << ", " << r.normal.n[1] << ", "
     << r.normal.n[2] << "), magnitude " << r.normal.magnitude << ", side 0x" << std::hex
     << r.side << "}";
  return os.str();
}

// ---- Stimulus ----

int64_t component(Rng& rng, const Layout& l) {
  const int64_t lo = -(int64_t{1} << (l.gw - 1)), hi = -lo - 1;
  switch (rng.below(6)) {
    case 0: return pick(rng, {lo, hi, 0, 1, -1, lo + 1}, lo, hi);
    case 1: {  // a power of two, either sign
      const int64_t p = int64_t{1} << rng.below(l.gw - 1);
      return rng.below(2) ? p : -p;
    }
    case 2: return sext(rng.bits(1 + rng.below(l.gw - 1)), l.gw);  // small, either sign
    default: return sext(rng.bits(l.gw), l.gw);
  }
}

Beat random_beat(Rng& rng, const Layout& l) {
  Beat b;
  for (auto& g : b.g) g = component(rng, l);
  switch (rng.below(8)) {
    case 0: b.g[0] = b.g[1] = b.g[2] = 0; break;  // zero gradient
    case 1: {  // one axis only
      const unsigned a = rng.below(3);
      for (unsigned i = 0; i < 3; ++i)
        if (i != a) b.g[i] = 0;
      break;
    }
    case 2: {  // ties between axes, maybe with opposite signs
      b.g[1] = rng.below(2) ? b.g[0] : -b.g[0];
      if (rng.below(2)) b.g[2] = b.g[0];
      const int64_t lo = -(int64_t{1} << (l.gw - 1));
      for (auto& g : b.g) g = std::clamp<int64_t>(g, lo, -lo - 1);
      break;
    }
    case 3: {  // the largest on every axis
      const int64_t lo = -(int64_t{1} << (l.gw - 1));
      for (auto& g : b.g) g = rng.below(2) ? lo : -lo - 1;
      break;
    }
    default: break;
  }
  b.side = rng.bits(l.side);
  return b;
}

std::vector<Beat> random_beats(Rng& rng, const Layout& l, unsigned n) {
  std::vector<Beat> out;
  for (unsigned i = 0; i < n; ++i) out.push_back(random_beat(rng, l));
  return out;
}

// ---- The dut ----

class NormalPorts {
 public:
  virtual ~NormalPorts() = default;
  virtual void write_seed(bool we, unsigned addr, int64_t data) = 0;
  virtual void drive(bool in_valid, const Bits& in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out_data(unsigned width) = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class NormalDut final : public NormalPorts {
 public:
  NormalDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void write_seed(bool we, unsigned addr, int64_t data) override {
    sim_->seed_we_i = we;
    sim_->seed_addr_i = static_cast<std::uint32_t>(addr);
    sim_->seed_data_i = static_cast<std::uint32_t>(data);
  }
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
std::unique_ptr<NormalPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<NormalDut<V>>(name, seed);
}

struct Point {
  const char* name;
  const char* config;
  unsigned side;
  unsigned beats;
  std::unique_ptr<NormalPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_NORMAL_POINT(config, side)                                             \
  {"rtl_" #config, #config, side, 20000, &make<Vdmvr_surface_normal_##config>,      \
   &dmvr::sim::package_formats<Vdmvr_surface_normal_##config##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_SURFACE_NORMAL_MODELS(DMVR_NORMAL_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_default", "default", DMVR_NORMAL_NETLIST_SIDE, 2000,
     &make<Vdmvr_surface_normal_netlist>,
     &dmvr::sim::package_formats<Vdmvr_surface_normal_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_NORMAL_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.side);
}

dmvr::FrameRegisters registers(const Layout& l) {
  dmvr::FrameRegisters r;
  r.formats = l.f;
  r.rsqrt_seed = dmvr::make_rsqrt_seed(l.f);
  return r;
}

// A reset, SEED written through its port, the beats through the dut, every output beat
// compared with the model's result for its input beat; then 4 drained cycles.
StreamLog run(NormalPorts& dut, const std::string& label, Rng& rng, const Layout& l,
              const std::vector<Beat>& beats, const TrafficProfile& profile,
              const SinkScript& script = {}) {
  const dmvr::FrameRegisters regs = registers(l);
  dmvr::sim::StreamSource source(rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(rng, profile.stall_percent);
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, kWatchdogCycles);
  for (std::size_t i = 0; i < beats.size(); ++i) source.push(i);
  StreamLog log;
  Bits idle(l.in_width());
  dut.write_seed(false, 0, 0);
  dut.drive(false, idle, false);
  dut.reset();
  for (unsigned a = 0; a < regs.rsqrt_seed.size(); ++a) {
    dut.write_seed(true, a, regs.rsqrt_seed[a]);
    dut.tick();
  }
  dut.write_seed(false, 0, static_cast<int64_t>(rng.bits(static_cast<unsigned>(l.f.rsqrt_frac))));
  const std::uint64_t start = dut.cycle();
  while (scoreboard.matched() < beats.size()) {
    if (script) script(dut.cycle() - start, sink);
    const bool in_valid = source.valid();
    const std::size_t index = static_cast<std::size_t>(source.data());
    if (!in_valid) {
      for (auto& w : idle.words()) w = static_cast<std::uint32_t>(rng.next());
    }
    dut.drive(in_valid, in_valid ? encode(l, beats[index]) : idle, sink.ready());
    const bool in_ready = dut.in_ready(), out_valid = dut.out_valid();
    bool moved = false;
    log.in_stalls += in_ready ? 0 : 1;
    if (source.edge(in_ready)) {
      scoreboard.expect({dmvr::surface_normal(beats[index].g, regs), beats[index].side});
      log.in_at.push_back(dut.cycle());
      moved = true;
    }
    if (sink.edge(out_valid)) {
      const std::size_t k = scoreboard.matched();
      try {
        scoreboard.observe(decode(l, dut.out_data(l.out_width())), dut.cycle());
      } catch (const dmvr::sim::Failure&) {
        std::cout << "input gradient (" << beats[k].g[0] << ", " << beats[k].g[1] << ", "
                  << beats[k].g[2] << ")\n";
        throw;
      }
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

class NormalRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

TEST_P(NormalRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  const Layout l = layout(point);
  Bench<NormalPorts> bench(kUnit, point);
  const auto beats = random_beats(bench.rng, l, point.beats);
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, beats, profile);
  std::cout << bench.label << ": " << log.out_at.size() << " beats compared\n";
}

INSTANTIATE_TEST_SUITE_P(Sweep, NormalRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class NormalPoint : public ::testing::TestWithParam<Point> {};

TEST_P(NormalPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// Every combination of the components {lo, lo + 1, -1, 0, 1, hi - 1, hi} on the three axes
// (zero, one-axis, ties, the largest magnitudes), then every power of two and its neighbours
// on one axis (g2 at and around powers of four, where the rsqrt's k changes).
TEST_P(NormalPoint, Corners) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<NormalPorts> bench(kUnit, point);
  const int64_t lo = -(int64_t{1} << (l.gw - 1)), hi = -lo - 1;
  const int64_t vals[] = {lo, lo + 1, -1, 0, 1, hi - 1, hi};
  std::vector<Beat> beats;
  for (int64_t x : vals)
    for (int64_t y : vals)
      for (int64_t z : vals) {
        Beat b;
        b.g[0] = x;
        b.g[1] = y;
        b.g[2] = z;
        b.side = bench.rng.bits(l.side);
        beats.push_back(b);
      }
  for (unsigned e = 0; e + 1 < l.gw; ++e)
    for (int64_t d : {int64_t{-1}, int64_t{0}, int64_t{1}})
      for (unsigned a = 0; a < 3; ++a) {
        Beat b;
        b.g[a] = std::min(hi, (int64_t{1} << e) + d);
        b.g[(a + 1) % 3] = bench.rng.below(2) ? 0 : 1;
        b.side = bench.rng.bits(l.side);
        beats.push_back(b);
      }
  // Sums of squares that carry into bit 24 of the DSP48E1 ALU: Verilator once missed that carry
  // in the netlist's cascaded DSPs (fixed by split_var in fpga/yosys/netlist.vlt).
  for (const auto& g : {std::array<int64_t, 3>{-8529, 8846, 21027}, {5859, 20867, -14883},
                        {28930, 1384, 18951}, {-1855, 20803, 15081}}) {
    if (std::max({std::abs(g[0]), std::abs(g[1]), std::abs(g[2])}) > hi) continue;
    Beat b;
    for (unsigned a = 0; a < 3; ++a) b.g[a] = g[a];
    b.side = bench.rng.bits(l.side);
    beats.push_back(b);
  }
  const StreamLog log =
      run(*bench.dut, bench.label, bench.rng, l, beats, {"idle30_stall30", 30, 30});
  std::cout << bench.label << ": " << log.out_at.size() << " beats compared\n";
}

TEST_P(NormalPoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<NormalPorts> bench(kUnit, point);
  const unsigned beats = 500;
  const StreamLog log =
      run(*bench.dut, bench.label, bench.rng, l, random_beats(bench.rng, l, beats), {"none", 0, 0});
  dmvr::unit::expect_full_throughput(log, beats, l.latency());
}

// Capacity: every stage register (the rsqrt's included) and the skid buffer's two.
TEST_P(NormalPoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<NormalPorts> bench(kUnit, point);
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, random_beats(bench.rng, l, 400),
                            {"busy", 0, 20}, dmvr::sim::stall_sink(20, 80));
  EXPECT_EQ(log.max_inside, l.latency() + 1);
  EXPECT_GE(log.in_stalls, 50u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, NormalPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
