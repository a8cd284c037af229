// Unit test: hdl/raycast/dmvr_combine.sv against dmvr::modulate_opacity() and dmvr::combine()
// (cpp_model/include/dmvr/fixed/classify.h, illuminate.h), bit-exact on every output beat
// through a scoreboard, with random source idles and sink stalls, in the default and narrow
// configurations. Frame registers: random (GMOD on and off, GMOD_LO 0, random and saturated at
// 2^(G+W+2), GMOD_GAIN 0, 1, random and 2^20 - 1, GMOD_SHIFT 0, random and 40) and those of
// real scenes (make_frame_registers). Magnitudes random, 0, the largest, and around GMOD_LO;
// opacities 0, 1, 2^A and random; colours random over [0, 2^C].
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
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

#include "combine_models.h"
#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/illuminate.h"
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
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "dmvr/volume.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::unit::Bits;
using dmvr::unit::to_port;
using dmvr::unit::from_port;
using dmvr::unit::mask;
using dmvr::unit::pick;
using dmvr::sim::Rng;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_combine";
constexpr std::uint64_t kWatchdogCycles = 1000;
constexpr unsigned kLatency = 3;
constexpr unsigned kCapacity = 4;  // stage 1 and 2 registers, the skid buffer's two

// ---- Beats of any width ----

// ---- Layout (the module header's) ----

struct Layout {
  Layout(const dmvr::Formats& formats, unsigned ray_bits)
      : f(formats), ray(ray_bits), c(static_cast<unsigned>(f.color_bits)),
        a(static_cast<unsigned>(f.alpha_bits)), g(static_cast<unsigned>(f.gradient_bits)),
        w(static_cast<unsigned>(f.weight_bits)), nf(static_cast<unsigned>(f.normal_frac)) {}
  unsigned ctl() const { return 3 + ray; }
  unsigned mag() const { return g + w + 1; }
  unsigned in_width() const { return 3 * (c + 1) + (a + 1) + mag() + ctl(); }
  unsigned out_width() const { return 3 * (c + 1) + (a + 1) + ctl(); }
  dmvr::Formats f;
  unsigned ray, c, a, g, w, nf;
};

struct Beat {
  dmvr::Colour colour;
  int64_t alpha = 0;
  int64_t magnitude = 0;
  std::uint64_t ctl = 0;
};

struct Result {
  dmvr::ShadedSample sample;
  std::uint64_t ctl = 0;
  bool operator==(const Result&) const = default;
};

Bits encode(const Layout& l, const Beat& b) {
  Bits bits(l.in_width());
  for (unsigned i = 0; i < 3; ++i) bits.put(i * (l.c + 1), l.c + 1, mask(b.colour.c[i], l.c + 1));
  unsigned pos = 3 * (l.c + 1);
  bits.put(pos, l.a + 1, mask(b.alpha, l.a + 1));
  pos += l.a + 1;
  bits.put(pos, l.mag(), mask(b.magnitude, l.mag()));
  pos += l.mag();
  bits.put(pos, l.ctl(), b.ctl);
  return bits;
}

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  for (unsigned i = 0; i < 3; ++i)
    r.sample.colour.c[i] = static_cast<int64_t>(bits.get(i * (l.c + 1), l.c + 1));
  unsigned pos = 3 * (l.c + 1);
  r.sample.alpha = static_cast<int64_t>(bits.get(pos, l.a + 1));
  pos += l.a + 1;
  r.ctl = bits.get(pos, l.ctl());
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{colour (" << r.sample.colour.c[0] << ", " << r.sample.colour.c[1] << ", "
     << r.sample.colour.c[2] << "), alpha " << r.sample.alpha << ", ctl 0x" << std::hex << r.ctl
     << "}";
  return os.str();
}

Result expected(const dmvr::FrameRegisters& regs, const Beat& b) {
  dmvr::TfEntry tf{b.colour.c[0], b.colour.c[1], b.colour.c[2], b.alpha};
  tf.a = dmvr::modulate_opacity(tf.a, b.magnitude, regs);
  return {dmvr::combine(tf, b.colour), b.ctl};
}

// ---- Frame registers ----

dmvr::FrameRegisters random_registers(Rng& rng, const Layout& l) {
  dmvr::FrameRegisters r;
  r.formats = l.f;
  r.gmod = rng.below(5) != 0;
  const int64_t lo_max = int64_t{1} << (l.g + l.w + 2);
  r.gmod_lo = pick(rng, {0, lo_max, 1}, 0, int64_t{1} << (l.g + l.w));
  r.gmod_gain = pick(rng, {0, 1, (1 << 20) - 1}, 0, (1 << 20) - 1);
  r.gmod_shift = static_cast<int>(pick(rng, {0, 40, static_cast<int64_t>(l.nf)}, 0, 40));
  return r;
}

std::filesystem::path scene_path(const char* name) {
  return std::filesystem::path(DMVR_SOURCE_DIR) / "assets" / "scenes" / name;
}

// The registers a real scene gives (make_frame_registers), in the configuration of `l`.
std::vector<dmvr::FrameRegisters> scene_registers(const Layout& l) {
  std::vector<dmvr::FrameRegisters> out;
  for (const char* name : {"volume_neghip_gmod_persp.json", "volume_neghip_persp.json"}) {
    const dmvr::Scene scene = dmvr::load_scene(scene_path(name));
    const dmvr::Volume volume = dmvr::load_scene_volume(scene);
    out.push_back(dmvr::make_frame_registers(scene, volume, l.f));
  }
  return out;
}

// ---- Stimulus ----

Beat random_beat(Rng& rng, const Layout& l, const dmvr::FrameRegisters& regs) {
  Beat b;
  const int64_t cmax = int64_t{1} << l.c, amax = int64_t{1} << l.a;
  for (auto& c : b.colour.c) c = pick(rng, {0, cmax}, 0, cmax);
  b.alpha = pick(rng, {0, 1, amax, amax - 1}, 0, amax);
  const int64_t mag_max = (int64_t{1} << l.mag()) - 1;
  switch (rng.below(4)) {
    case 0: b.magnitude = pick(rng, {0, mag_max, 1}, 0, mag_max); break;
    case 1: {  // around GMOD_LO, where m leaves 0, and around where it reaches 1.0
      const int64_t around = rng.below(2) ? regs.gmod_lo : regs.gmod_lo + 64;
      b.magnitude = std::clamp<int64_t>(around + static_cast<int64_t>(rng.below(129)) - 64, 0,
                                        mag_max);
      break;
    }
    default: b.magnitude = static_cast<int64_t>(rng.bits(l.g + l.w)); break;
  }
  b.ctl = rng.bits(l.ctl());
  return b;
}

std::vector<Beat> random_beats(Rng& rng, const Layout& l, const dmvr::FrameRegisters& regs,
                               unsigned n) {
  std::vector<Beat> out;
  for (unsigned i = 0; i < n; ++i) out.push_back(random_beat(rng, l, regs));
  return out;
}

// ---- The dut ----

class CombinePorts {
 public:
  virtual ~CombinePorts() = default;
  virtual void frame(const dmvr::FrameRegisters& regs) = 0;
  virtual void drive(bool in_valid, const Bits& in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out_data(unsigned width) = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class CombineDut final : public CombinePorts {
 public:
  CombineDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void frame(const dmvr::FrameRegisters& r) override {
    sim_->gmod_i = r.gmod;
    sim_->gmod_lo_i = static_cast<std::uint32_t>(r.gmod_lo);
    sim_->gmod_gain_i = static_cast<std::uint32_t>(r.gmod_gain);
    sim_->gmod_shift_i = static_cast<std::uint8_t>(r.gmod_shift);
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
std::unique_ptr<CombinePorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<CombineDut<V>>(name, seed);
}

struct Point {
  const char* name;
  const char* config;
  unsigned ray_bits;
  unsigned beats;
  std::unique_ptr<CombinePorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_COMBINE_POINT(config, ray_bits)                                        \
  {"rtl_" #config, #config, ray_bits, 3000, &make<Vdmvr_combine_##config>,          \
   &dmvr::sim::package_formats<Vdmvr_combine_##config##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_COMBINE_MODELS(DMVR_COMBINE_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_default", "default", 8, 1000, &make<Vdmvr_combine_netlist>,
     &dmvr::sim::package_formats<Vdmvr_combine_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_COMBINE_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.ray_bits);
}

// One frame: the registers set, a reset, the beats through the dut, every output beat
// compared with the model's result for its input beat; then 4 drained cycles.
StreamLog run(CombinePorts& dut, const std::string& label, Rng& rng, const Layout& l,
              const dmvr::FrameRegisters& regs, const std::vector<Beat>& beats,
              const TrafficProfile& profile, const SinkScript& script = {}) {
  dmvr::sim::StreamSource source(rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(rng, profile.stall_percent);
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, kWatchdogCycles);
  for (std::size_t i = 0; i < beats.size(); ++i) source.push(i);
  StreamLog log;
  Bits idle(l.in_width());
  dut.frame(regs);
  dut.drive(false, idle, false);
  dut.reset();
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
      scoreboard.expect(expected(regs, beats[index]));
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

class CombineRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random frames (and two real scenes' registers), random and extreme beats, random idles and
// stalls: every output beat equals the model's.
TEST_P(CombineRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  const Layout l = layout(point);
  Bench<CombinePorts> bench(kUnit, point);
  std::vector<dmvr::FrameRegisters> frames = scene_registers(l);
  for (int i = 0; i < 6; ++i) frames.push_back(random_registers(bench.rng, l));
  std::size_t compared = 0;
  for (const auto& regs : frames) {
    const auto beats = random_beats(bench.rng, l, regs, point.beats / 4);
    const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, regs, beats, profile);
    compared += log.out_at.size();
  }
  std::cout << bench.label << ": " << compared << " beats compared\n";
}

INSTANTIATE_TEST_SUITE_P(Sweep, CombineRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class CombinePoint : public ::testing::TestWithParam<Point> {};

TEST_P(CombinePoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// The ends of every range: GAIN 2^20 - 1 with SHIFT 0 (m saturates at 1.0 as soon as
// |g| > LO) and 40, LO 0 and saturated, the largest magnitude, opacities 0 and 2^A.
TEST_P(CombinePoint, Extremes) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<CombinePorts> bench(kUnit, point);
  const int64_t lo_max = int64_t{1} << (l.g + l.w + 2), mag_max = (int64_t{1} << l.mag()) - 1;
  const int64_t amax = int64_t{1} << l.a, cmax = int64_t{1} << l.c;
  for (int64_t lo : {int64_t{0}, int64_t{1}, lo_max, mag_max})
    for (int64_t gain : {int64_t{0}, int64_t{1}, int64_t{(1 << 20) - 1}})
      for (int shift : {0, 1, static_cast<int>(l.nf), 40}) {
        dmvr::FrameRegisters regs;
        regs.formats = l.f;
        regs.gmod = true;
        regs.gmod_lo = lo;
        regs.gmod_gain = gain;
        regs.gmod_shift = shift;
        std::vector<Beat> beats;
        for (int64_t mag : {int64_t{0}, int64_t{1}, lo - 1, lo, lo + 1, mag_max, mag_max / 2})
          for (int64_t alpha : {int64_t{0}, int64_t{1}, amax - 1, amax}) {
            Beat b;
            b.colour.c[0] = cmax;
            b.colour.c[1] = 0;
            b.colour.c[2] = static_cast<int64_t>(bench.rng.below(static_cast<std::uint32_t>(cmax)));
            b.alpha = alpha;
            b.magnitude = std::clamp<int64_t>(mag, 0, mag_max);
            b.ctl = bench.rng.bits(l.ctl());
            beats.push_back(b);
          }
        run(*bench.dut, bench.label, bench.rng, l, regs, beats, {"idle30_stall30", 30, 30});
      }
}

TEST_P(CombinePoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<CombinePorts> bench(kUnit, point);
  const dmvr::FrameRegisters regs = random_registers(bench.rng, l);
  const unsigned beats = 500;
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, regs,
                            random_beats(bench.rng, l, regs, beats), {"none", 0, 0});
  dmvr::unit::expect_full_throughput(log, beats, kLatency);
}

TEST_P(CombinePoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<CombinePorts> bench(kUnit, point);
  const dmvr::FrameRegisters regs = random_registers(bench.rng, l);
  const StreamLog log =
      run(*bench.dut, bench.label, bench.rng, l, regs, random_beats(bench.rng, l, regs, 400),
          {"busy", 0, 20}, dmvr::sim::stall_sink(20, 80));
  EXPECT_EQ(log.max_inside, kCapacity);
  EXPECT_GE(log.in_stalls, 50u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, CombinePoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
