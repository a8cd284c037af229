// Unit test: hdl/raycast/dmvr_reflectance_map.sv against dmvr::reflectance_factors()
// (cpp_model/include/dmvr/fixed/reflectance_map.h), bit-exact on every output beat (the two
// factors where the model defines them, g != 0, and the passed-through beat always) through a
// scoreboard, with random source idles and sink stalls, in the default and narrow configurations
// and on the Yosys xc7 netlist of the default one. The maps are random over the full entry
// ranges (or all at the largest entry), written through the refl port with writes to addresses
// outside the grid in between (which must change nothing); SEED is the host's. Gradients: zero,
// the largest, one axis only, ties between the major and the minor axes (u, v at ±1: the clamp),
// ±1, powers of two, and random of every size.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <iostream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/reflectance_map.h"
#include "dmvr/fixed/rsqrt.h"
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
#include "reflectance_map_models.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::sim::Rng;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::Bits;
using dmvr::unit::from_port;
using dmvr::unit::mask;
using dmvr::unit::ParamName;
using dmvr::unit::pick;
using dmvr::unit::sext;
using dmvr::unit::to_port;

constexpr const char* kUnit = "dmvr_reflectance_map";
constexpr std::uint64_t kWatchdogCycles = 1000;

// ---- Layout (the module header's) ----

struct Layout {
  Layout(const dmvr::Formats& formats, unsigned side_width)
      : f(formats), side(side_width), gw(static_cast<unsigned>(f.gradient_bits + f.weight_bits)),
        nf(static_cast<unsigned>(f.normal_frac)), m(static_cast<unsigned>(f.refl_face_bits)) {}
  unsigned in_width() const { return 3 * gw + side; }
  unsigned out_width() const { return (nf + 2) + (nf + 1) + in_width(); }
  unsigned grid() const { return (1u << m) + 1; }
  unsigned entries() const { return 6 * grid() * grid(); }
  // The unit's eight stages and the skid buffer around dmvr_rsqrt's latency.
  unsigned latency() const { return 8 + 3 + 3 * static_cast<unsigned>(f.newton_steps); }
  dmvr::Formats f;
  unsigned side, gw, nf, m;
};

struct Beat {
  int64_t g[3] = {0, 0, 0};
  std::uint64_t side = 0;
};

// An output beat, or the expected one (factors_free: g = 0, the model leaves them open).
struct Result {
  dmvr::MapFactors factors;
  Bits beat{0};
  bool factors_free = false;
  bool operator==(const Result& o) const {
    return beat == o.beat && (factors_free || o.factors_free || factors == o.factors);
  }
};

Bits encode(const Layout& l, const Beat& b) {
  Bits bits(l.in_width());
  for (unsigned i = 0; i < 3; ++i) bits.put(i * l.gw, l.gw, mask(b.g[i], l.gw));
  bits.put(3 * l.gw, l.side, b.side);
  return bits;
}

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  r.factors.diffuse = static_cast<int64_t>(bits.get(0, l.nf + 2));
  r.factors.specular = static_cast<int64_t>(bits.get(l.nf + 2, l.nf + 1));
  r.beat = Bits(l.in_width());
  const unsigned base = 2 * l.nf + 3;
  for (unsigned pos = 0; pos < l.in_width(); pos += 32) {
    const unsigned n = std::min(32u, l.in_width() - pos);
    r.beat.put(pos, n, bits.get(base + pos, n));
  }
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{diffuse " << r.factors.diffuse << ", specular " << r.factors.specular
     << (r.factors_free ? " (any)" : "") << ", beat 0x" << std::hex;
  for (std::size_t w = r.beat.words().size(); w-- > 0;) os << r.beat.words()[w] << ' ';
  os << "}";
  return os.str();
}

Result expected(const Layout& l, const dmvr::FrameRegisters& regs, const Beat& b) {
  Result r;
  r.beat = encode(l, b);
  r.factors_free = b.g[0] == 0 && b.g[1] == 0 && b.g[2] == 0;
  if (!r.factors_free) r.factors = dmvr::reflectance_factors(b.g, regs);
  return r;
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
  const int64_t lo = -(int64_t{1} << (l.gw - 1)), hi = -lo - 1;
  Beat b;
  for (auto& g : b.g) g = component(rng, l);
  switch (rng.below(8)) {
    case 0: b.g[0] = b.g[1] = b.g[2] = 0; break;  // zero gradient
    case 1: {  // one axis only: the face centre
      const unsigned a = rng.below(3);
      for (unsigned i = 0; i < 3; ++i)
        if (i != a) b.g[i] = 0;
      break;
    }
    case 2: {  // a minor axis as large as the major one, either sign: a face edge
      const unsigned a = rng.below(3), c = (a + 1 + rng.below(2)) % 3;
      b.g[c] = std::clamp<int64_t>(rng.below(2) ? b.g[a] : -b.g[a], lo, hi);
      break;
    }
    case 3:  // the largest on every axis: a cube corner
      for (auto& g : b.g) g = rng.below(2) ? lo : hi;
      break;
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

class MapPorts {
 public:
  virtual ~MapPorts() = default;
  virtual void write_seed(bool we, unsigned addr, int64_t data) = 0;
  virtual void write_map(bool we, bool specular, unsigned addr, int64_t data) = 0;
  virtual void drive(bool in_valid, const Bits& in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out_data(unsigned width) = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class MapDut final : public MapPorts {
 public:
  MapDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void write_seed(bool we, unsigned addr, int64_t data) override {
    sim_->seed_we_i = we;
    sim_->seed_addr_i = static_cast<std::uint32_t>(addr);
    sim_->seed_data_i = static_cast<std::uint32_t>(data);
  }
  void write_map(bool we, bool specular, unsigned addr, int64_t data) override {
    sim_->refl_we_i = we;
    sim_->refl_sel_i = specular;
    sim_->refl_addr_i = addr;
    sim_->refl_data_i = static_cast<std::uint32_t>(data);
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
std::unique_ptr<MapPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<MapDut<V>>(name, seed);
}

struct Point {
  const char* name;
  const char* config;
  unsigned side;
  unsigned beats;
  std::unique_ptr<MapPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_MAP_POINT(config, side)                                                  \
  {"rtl_" #config, #config, side, 20000, &make<Vdmvr_reflectance_map_##config>,       \
   &dmvr::sim::package_formats<Vdmvr_reflectance_map_##config##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_REFLECTANCE_MAP_MODELS(DMVR_MAP_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_default", "default", DMVR_MAP_NETLIST_SIDE, 2000,
     &make<Vdmvr_reflectance_map_netlist>,
     &dmvr::sim::package_formats<Vdmvr_reflectance_map_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_MAP_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.side);
}

// Random maps over the full entry ranges, or every entry at the largest value.
dmvr::FrameRegisters registers(Rng& rng, const Layout& l, bool largest) {
  dmvr::FrameRegisters r;
  r.formats = l.f;
  r.rsqrt_seed = dmvr::make_rsqrt_seed(l.f);
  for (unsigned e = 0; e < l.entries(); ++e) {
    r.refl_diffuse.push_back(largest ? (int64_t{1} << (l.nf + 2)) - 1
                                     : static_cast<int64_t>(rng.bits(l.nf + 2)));
    r.refl_specular.push_back(largest ? (int64_t{1} << (l.nf + 1)) - 1
                                      : static_cast<int64_t>(rng.bits(l.nf + 1)));
  }
  return r;
}

// The port's address of entry e = (face·S + j)·S + i, S = 2^M + 1.
unsigned port_address(const Layout& l, unsigned e) {
  const unsigned i = e % l.grid(), j = e / l.grid() % l.grid(), face = e / (l.grid() * l.grid());
  return i | j << 9 | face << 18;
}

// Both maps through the refl port in a random order of entries, each followed now and then by
// a write outside the grid (i or j above 2^M, or face 6 or 7), which the unit ignores.
void load_maps(MapPorts& dut, Rng& rng, const Layout& l, const dmvr::FrameRegisters& regs) {
  std::vector<unsigned> order;
  for (unsigned e = 0; e < 2 * l.entries(); ++e) order.push_back(e);
  for (std::size_t k = order.size(); k > 1; --k)
    std::swap(order[k - 1], order[rng.below(static_cast<unsigned>(k))]);
  for (unsigned e : order) {
    const bool specular = e >= l.entries();
    const unsigned entry = e % l.entries();
    dut.write_map(true, specular, port_address(l, entry),
                  specular ? regs.refl_specular[entry] : regs.refl_diffuse[entry]);
    dut.tick();
    if (rng.below(8) == 0) {
      const unsigned outside = pick(rng, {l.grid(), 511u}, l.grid(), 511u);
      unsigned addr = port_address(l, entry);
      switch (rng.below(3)) {
        case 0: addr = (addr & ~0x1ffu) | outside; break;
        case 1: addr = (addr & ~(0x1ffu << 9)) | outside << 9; break;
        default: addr = (addr & ~(7u << 18)) | (6u + rng.below(2)) << 18; break;
      }
      dut.write_map(true, rng.below(2) != 0, addr, static_cast<int64_t>(rng.bits(l.nf + 2)));
      dut.tick();
    }
  }
  dut.write_map(false, false, 0, 0);
}

// A reset, SEED and the maps through their ports, the beats through the dut, every output beat
// compared with the model's result for its input beat; then 4 drained cycles.
StreamLog run(MapPorts& dut, const std::string& label, Rng& rng, const Layout& l,
              const dmvr::FrameRegisters& regs, const std::vector<Beat>& beats,
              const TrafficProfile& profile, const SinkScript& script = {}) {
  dmvr::sim::StreamSource source(rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(rng, profile.stall_percent);
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, kWatchdogCycles);
  for (std::size_t i = 0; i < beats.size(); ++i) source.push(i);
  StreamLog log;
  Bits idle(l.in_width());
  dut.write_seed(false, 0, 0);
  dut.write_map(false, false, 0, 0);
  dut.drive(false, idle, false);
  dut.reset();
  for (unsigned a = 0; a < regs.rsqrt_seed.size(); ++a) {
    dut.write_seed(true, a, regs.rsqrt_seed[a]);
    dut.tick();
  }
  dut.write_seed(false, 0, 0);
  load_maps(dut, rng, l, regs);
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
      scoreboard.expect(expected(l, regs, beats[index]));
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

class MapRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

TEST_P(MapRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  const Layout l = layout(point);
  Bench<MapPorts> bench(kUnit, point);
  const auto regs = registers(bench.rng, l, false);
  const auto beats = random_beats(bench.rng, l, point.beats);
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, regs, beats, profile);
  std::cout << bench.label << ": " << log.out_at.size() << " beats compared\n";
}

INSTANTIATE_TEST_SUITE_P(Sweep, MapRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class MapPoint : public ::testing::TestWithParam<Point> {};

TEST_P(MapPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// Every combination of {lo, lo + 1, -1, 0, 1, hi - 1, hi} on the three axes (face centres,
// edges and corners, both signs, ties between the axes), then every power of two and its
// neighbours on the major axis against a minor one of the same size plus or minus one (u at
// and around ±1, where the clamp starts), all with the largest entries (the blend's widths).
TEST_P(MapPoint, Corners) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<MapPorts> bench(kUnit, point);
  const int64_t lo = -(int64_t{1} << (l.gw - 1)), hi = -lo - 1;
  const int64_t vals[] = {lo, lo + 1, -1, 0, 1, hi - 1, hi};
  std::vector<Beat> beats;
  for (int64_t x : vals)
    for (int64_t y : vals)
      for (int64_t z : vals) beats.push_back({{x, y, z}, bench.rng.bits(l.side)});
  for (unsigned e = 0; e + 1 < l.gw; ++e)
    for (int64_t d : {int64_t{-1}, int64_t{0}, int64_t{1}})
      for (unsigned a = 0; a < 3; ++a) {
        Beat b;
        const int64_t major = std::max<int64_t>(1, std::min(hi, (int64_t{1} << e) + d));
        b.g[a] = bench.rng.below(2) ? major : -major;
        const int64_t minor =
            std::clamp<int64_t>(major + pick(bench.rng, {-1, 0, 1}, -1, 1), 0, hi);
        b.g[(a + 1 + bench.rng.below(2)) % 3] = bench.rng.below(2) ? minor : -minor;
        b.side = bench.rng.bits(l.side);
        beats.push_back(b);
      }
  for (bool largest : {true, false}) {
    const StreamLog log = run(*bench.dut, bench.label, bench.rng, l,
                              registers(bench.rng, l, largest), beats, {"idle30_stall30", 30, 30});
    std::cout << bench.label << ": " << log.out_at.size() << " beats compared, "
              << (largest ? "largest" : "random") << " entries\n";
  }
}

// Rounding ties of u = asr_rnd(-g_b·y, s): g_b·y an odd multiple of 2^(s-1), on both sides
// of zero (asr_rnd rounds them up, so |u| rounds down for u < 0 and up for u > 0). That is
// g_b = 2^e times an odd number with e = s - 1 - (the trailing zeros of y), so ties exist only
// where y has about R - NF trailing zeros: searched for over every major |g_a|.
TEST_P(MapPoint, RoundingTies) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<MapPorts> bench(kUnit, point);
  const auto regs = registers(bench.rng, l, false);
  const int64_t hi = (int64_t{1} << (l.gw - 1)) - 1;
  std::vector<Beat> beats;
  for (int64_t major = 1; major <= hi; ++major) {
    const dmvr::RsqrtResult r =
        dmvr::rsqrt(static_cast<std::uint64_t>(major * major), l.f, regs.rsqrt_seed);
    const int s = static_cast<int>(l.f.rsqrt_frac + r.k - l.f.normal_frac);
    const int e = s - 1 - std::countr_zero(static_cast<std::uint64_t>(r.y));
    if (s == 0 || e < 0 || (int64_t{1} << e) > major) continue;
    for (const int64_t odd : {int64_t{1}, int64_t{3}, (major >> e) | 1})
      for (const int64_t sign : {int64_t{1}, int64_t{-1}}) {
        const int64_t minor = odd << e;
        if (minor > major) continue;
        const unsigned a = bench.rng.below(3);
        Beat b;
        b.g[a] = bench.rng.below(2) ? major : -major;
        b.g[(a + 1) % 3] = sign * minor;
        b.g[(a + 2) % 3] = -sign * minor;
        b.side = bench.rng.bits(l.side);
        beats.push_back(b);
      }
  }
  std::cout << bench.label << ": " << beats.size() << " tie beats\n";
  ASSERT_FALSE(beats.empty()) << "no rounding tie found in this configuration";
  run(*bench.dut, bench.label, bench.rng, l, regs, beats, {"idle30_stall30", 30, 30});
}

TEST_P(MapPoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<MapPorts> bench(kUnit, point);
  const unsigned beats = 500;
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, registers(bench.rng, l, false),
                            random_beats(bench.rng, l, beats), {"none", 0, 0});
  dmvr::unit::expect_full_throughput(log, beats, l.latency());
}

// Capacity: every stage register (the rsqrt's included) and the skid buffer's two.
TEST_P(MapPoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<MapPorts> bench(kUnit, point);
  const StreamLog log =
      run(*bench.dut, bench.label, bench.rng, l, registers(bench.rng, l, false),
          random_beats(bench.rng, l, 400), {"busy", 0, 20}, dmvr::sim::stall_sink(20, 80));
  EXPECT_EQ(log.max_inside, l.latency() + 1);
  EXPECT_GE(log.in_stalls, 50u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, MapPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
