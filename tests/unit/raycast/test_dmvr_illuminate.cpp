// Unit test: hdl/raycast/dmvr_illuminate.sv against dmvr::illuminate()
// (cpp_model/include/dmvr/fixed/illuminate.h) with the normal given, and with REFL_MAP against
// dmvr::light_mapped() (reflectance_map.h) with the factors given, bit-exact on every output
// beat through a scoreboard, with random source idles and sink stalls, in the default and
// narrow configurations and on the Yosys xc7 netlist of the default one. Frame registers:
// random (SHADE on and off, REFL_MAP in a third of the shaded frames; LIGHT and HALF random
// unit vectors, axis vectors and any value of their format; KA, KD, KS 0, 1.0 and any value;
// GRAD_THRESH2 0, random and above every g2; SPEC random or the host's power table) and those
// of real scenes (make_frame_registers).
// Normals: the model's surface_normal() of random gradients, axis normals, N = HALF (N·H
// rounding past 1), N = -LIGHT, and any value of s(NF+2).NF; g2 0, around GRAD_THRESH2 and
// random; map factors 0, the largest and random; colours 0, 2^C and random (saturating sums).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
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

#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/illuminate.h"
#include "dmvr/fixed/reflectance_map.h"
#include "dmvr/fixed/surface_normal.h"
#include "dmvr/float_renderer.h"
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
#include "illuminate_models.h"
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

constexpr const char* kUnit = "dmvr_illuminate";
constexpr std::uint64_t kWatchdogCycles = 1000;
constexpr unsigned kLatency = 4;
constexpr unsigned kCapacity = 5;  // stage 1, 2, 3 registers, the skid buffer's two

// ---- Beats of any width ----

// ---- Layout (the module header's) ----

struct Layout {
  Layout(const dmvr::Formats& formats, unsigned side_width)
      : f(formats), side(side_width), c(static_cast<unsigned>(f.color_bits)),
        g(static_cast<unsigned>(f.gradient_bits)), w(static_cast<unsigned>(f.weight_bits)),
        nf(static_cast<unsigned>(f.normal_frac)), p(static_cast<unsigned>(f.spec_index_bits)) {}
  unsigned g2() const { return 2 * (g + w); }
  unsigned vec() const { return 3 * (nf + 2); }
  unsigned factors() const { return (nf + 2) + (nf + 1); }
  unsigned in_width() const { return 3 * (c + 1) + g2() + vec() + factors() + side; }
  unsigned out_width() const { return 3 * (c + 1) + side; }
  dmvr::Formats f;
  unsigned side, c, g, w, nf, p;
};

struct Beat {
  dmvr::TfEntry tf;
  dmvr::SurfaceNormal normal;
  dmvr::MapFactors factors;
  std::uint64_t side = 0;
};

struct Result {
  dmvr::Colour colour;
  std::uint64_t side = 0;
  bool operator==(const Result&) const = default;
};

Bits encode(const Layout& l, const Beat& b) {
  Bits bits(l.in_width());
  const int64_t col[3] = {b.tf.r, b.tf.g, b.tf.b};
  for (unsigned i = 0; i < 3; ++i) bits.put(i * (l.c + 1), l.c + 1, mask(col[i], l.c + 1));
  unsigned pos = 3 * (l.c + 1);
  bits.put(pos, l.g2(), mask(b.normal.g2, l.g2()));
  pos += l.g2();
  for (unsigned i = 0; i < 3; ++i) bits.put(pos + i * (l.nf + 2), l.nf + 2, mask(b.normal.n[i], l.nf + 2));
  pos += l.vec();
  bits.put(pos, l.nf + 2, static_cast<std::uint64_t>(b.factors.diffuse));
  bits.put(pos + l.nf + 2, l.nf + 1, static_cast<std::uint64_t>(b.factors.specular));
  pos += l.factors();
  bits.put(pos, l.side, b.side);
  return bits;
}

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  for (unsigned i = 0; i < 3; ++i)
    r.colour.c[i] = static_cast<int64_t>(bits.get(i * (l.c + 1), l.c + 1));
  r.side = bits.get(3 * (l.c + 1), l.side);
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{colour (" << r.colour.c[0] << ", " << r.colour.c[1] << ", " << r.colour.c[2]
     << "), side 0x" << std::hex << r.side << "}";
  return os.str();
}

Result expected(const dmvr::FrameRegisters& regs, const Beat& b) {
  if (regs.refl_map) return {dmvr::light_mapped(b.tf, b.normal.g2, b.factors, regs), b.side};
  return {dmvr::illuminate(b.tf, b.normal, regs), b.side};
}

// ---- Frame registers ----

dmvr::Vec3i unit_vector(Rng& rng, const Layout& l) {
  double v[3], len = 0;
  do {
    len = 0;
    for (auto& x : v) {
      x = static_cast<double>(rng.bits(20)) / double(1 << 19) - 1.0;
      len += x * x;
    }
  } while (len < 1e-3);
  dmvr::Vec3i out;
  for (int i = 0; i < 3; ++i)
    out[static_cast<std::size_t>(i)] = std::llround(std::ldexp(v[i] / std::sqrt(len), static_cast<int>(l.nf)));
  return out;
}

dmvr::Vec3i any_vector(Rng& rng, const Layout& l) {
  const int64_t one = int64_t{1} << l.nf;
  dmvr::Vec3i v;
  switch (rng.below(4)) {
    case 0: return unit_vector(rng, l);
    case 1:  // an axis, either way
      v = {0, 0, 0};
      v[rng.below(3)] = rng.below(2) ? one : -one;
      return v;
    case 2:  // the ends of the format
      for (auto& x : v) x = pick(rng, {-2 * one, 2 * one - 1, 0}, -2 * one, 2 * one - 1);
      return v;
    default:
      for (auto& x : v) x = sext(rng.bits(l.nf + 2), l.nf + 2);
      return v;
  }
}

std::vector<int64_t> power_table(double shininess, const Layout& l) {
  std::vector<int64_t> out;
  for (double s : dmvr::specular_table(shininess, static_cast<int>(l.p)))
    out.push_back(std::llround(std::ldexp(s, static_cast<int>(l.nf))));
  return out;
}

dmvr::FrameRegisters random_registers(Rng& rng, const Layout& l) {
  dmvr::FrameRegisters r;
  r.formats = l.f;
  r.shade = rng.below(6) != 0;
  r.refl_map = r.shade && rng.below(3) == 0;
  r.light = any_vector(rng, l);
  r.half = rng.below(3) ? unit_vector(rng, l) : any_vector(rng, l);
  const int64_t one = int64_t{1} << l.nf, kmax = 2 * one - 1;
  r.ka = pick(rng, {0, one, kmax}, 0, kmax);
  r.kd = pick(rng, {0, one, kmax}, 0, kmax);
  r.ks = pick(rng, {0, one, kmax}, 0, kmax);
  const int64_t g2_max = int64_t{1} << l.g2();
  switch (rng.below(4)) {
    case 0: r.grad_thresh2 = 0; break;
    case 1: r.grad_thresh2 = g2_max; break;  // above every g2: ambient only
    case 2: r.grad_thresh2 = int64_t{1} << 62; break;
    default: r.grad_thresh2 = static_cast<int64_t>(rng.bits(l.g2() - 4)); break;
  }
  if (rng.below(2)) {
    r.spec = power_table(1 + rng.below(100), l);
  } else {
    for (unsigned i = 0; i <= (1u << l.p); ++i)
      r.spec.push_back(pick(rng, {0, kmax}, 0, kmax));
  }
  r.rsqrt_seed = dmvr::make_rsqrt_seed(l.f);
  return r;
}

std::filesystem::path scene_path(const char* name) {
  return std::filesystem::path(DMVR_SOURCE_DIR) / "assets" / "scenes" / name;
}

std::vector<dmvr::FrameRegisters> scene_registers(const Layout& l) {
  std::vector<dmvr::FrameRegisters> out;
  for (const char* name : {"volume_neghip_persp.json", "volume_ml_persp.json"}) {
    const dmvr::Scene scene = dmvr::load_scene(scene_path(name));
    const dmvr::Volume volume = dmvr::load_scene_volume(scene);
    out.push_back(dmvr::make_frame_registers(scene, volume, l.f));
  }
  return out;
}

// ---- Stimulus ----

int64_t random_gradient(Rng& rng, const Layout& l) {
  const int64_t lo = -(int64_t{1} << (l.g + l.w - 1)), hi = -lo - 1;
  switch (rng.below(4)) {
    case 0: return pick(rng, {lo, hi, 0, 1, -1}, lo, hi);
    case 1: return sext(rng.bits(4 + rng.below(l.g + l.w - 4)), l.g + l.w);
    default: return sext(rng.bits(l.g + l.w), l.g + l.w);
  }
}

Beat random_beat(Rng& rng, const Layout& l, const dmvr::FrameRegisters& regs) {
  Beat b;
  const int64_t cmax = int64_t{1} << l.c;
  b.tf.r = pick(rng, {0, cmax}, 0, cmax);
  b.tf.g = pick(rng, {0, cmax}, 0, cmax);
  b.tf.b = pick(rng, {0, cmax}, 0, cmax);
  const int64_t one = int64_t{1} << l.nf;
  switch (rng.below(6)) {
    case 0: case 1: {  // a real normal of a random gradient
      int64_t g[3];
      for (auto& x : g) x = random_gradient(rng, l);
      if (rng.below(4) == 0) {  // on one axis, or a tie between two
        g[rng.below(3)] = 0;
        if (rng.below(2)) g[1] = g[0];
      }
      b.normal = dmvr::surface_normal(g, regs);
      break;
    }
    case 2:  // N = HALF or -LIGHT: N·H at (or rounding past) 1, N·L at -1
      for (int i = 0; i < 3; ++i)
        b.normal.n[i] = std::clamp<int64_t>(rng.below(2) ? regs.half[static_cast<std::size_t>(i)]
                                                         : -regs.light[static_cast<std::size_t>(i)],
                                            -2 * one, 2 * one - 1);
      b.normal.g2 = static_cast<int64_t>(rng.bits(l.g2()));
      break;
    case 3:  // an axis
      b.normal.n[rng.below(3)] = rng.below(2) ? one : -one;
      b.normal.g2 = static_cast<int64_t>(rng.bits(l.g2()));
      break;
    default:  // any value of the formats
      for (auto& n : b.normal.n) n = sext(rng.bits(l.nf + 2), l.nf + 2);
      b.normal.g2 = static_cast<int64_t>(rng.bits(l.g2()));
      break;
  }
  switch (rng.below(6)) {
    case 0: b.normal.g2 = 0; break;
    case 1:
      if (regs.grad_thresh2 < (int64_t{1} << l.g2())) {
        b.normal.g2 = std::clamp<int64_t>(regs.grad_thresh2 + static_cast<int64_t>(rng.below(5)) - 2,
                                          0, (int64_t{1} << l.g2()) - 1);
      }
      break;
    default: break;
  }
  const int64_t dmax = (int64_t{1} << (l.nf + 2)) - 1, smax = (int64_t{1} << (l.nf + 1)) - 1;
  b.factors = {pick(rng, {0, one, dmax}, 0, dmax), pick(rng, {0, one, smax}, 0, smax)};
  b.side = rng.bits(l.side);
  return b;
}

std::vector<Beat> random_beats(Rng& rng, const Layout& l, const dmvr::FrameRegisters& regs,
                               unsigned n) {
  std::vector<Beat> out;
  for (unsigned i = 0; i < n; ++i) out.push_back(random_beat(rng, l, regs));
  return out;
}

// ---- The dut ----

class IllumPorts {
 public:
  virtual ~IllumPorts() = default;
  virtual void frame(const Layout& l, const dmvr::FrameRegisters& regs) = 0;
  virtual void write_spec(bool we, unsigned addr, int64_t data) = 0;
  virtual void drive(bool in_valid, const Bits& in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out_data(unsigned width) = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

Bits vector_bits(const Layout& l, const dmvr::Vec3i& v) {
  Bits bits(l.vec());
  for (unsigned i = 0; i < 3; ++i) bits.put(i * (l.nf + 2), l.nf + 2, mask(v[i], l.nf + 2));
  return bits;
}

template <class V>
class IllumDut final : public IllumPorts {
 public:
  IllumDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void frame(const Layout& l, const dmvr::FrameRegisters& r) override {
    sim_->shade_i = r.shade;
    sim_->refl_map_i = r.refl_map;
    to_port(sim_->light_i, vector_bits(l, r.light));
    to_port(sim_->half_i, vector_bits(l, r.half));
    sim_->ka_i = static_cast<std::uint32_t>(r.ka);
    sim_->kd_i = static_cast<std::uint32_t>(r.kd);
    sim_->ks_i = static_cast<std::uint32_t>(r.ks);
    sim_->grad_thresh2_i = static_cast<std::uint64_t>(r.grad_thresh2);
  }
  void write_spec(bool we, unsigned addr, int64_t data) override {
    sim_->spec_we_i = we;
    sim_->spec_addr_i = static_cast<std::uint32_t>(addr);
    sim_->spec_data_i = static_cast<std::uint32_t>(data);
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
std::unique_ptr<IllumPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<IllumDut<V>>(name, seed);
}

struct Point {
  const char* name;
  const char* config;
  unsigned side;
  unsigned beats;
  std::unique_ptr<IllumPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_ILLUM_POINT(config, side)                                              \
  {"rtl_" #config, #config, side, 4000, &make<Vdmvr_illuminate_##config>,           \
   &dmvr::sim::package_formats<Vdmvr_illuminate_##config##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_ILLUMINATE_MODELS(DMVR_ILLUM_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_default", "default", DMVR_ILLUM_NETLIST_SIDE, 1200,
     &make<Vdmvr_illuminate_netlist>,
     &dmvr::sim::package_formats<Vdmvr_illuminate_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_ILLUM_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.side);
}

// The input beat and the frame of a mismatch, for the failure message.
std::string describe(const dmvr::FrameRegisters& r, const Beat& b) {
  std::ostringstream os;
  os << "input: tf (" << b.tf.r << ", " << b.tf.g << ", " << b.tf.b << "), g2 " << b.normal.g2
     << ", n (" << b.normal.n[0] << ", " << b.normal.n[1] << ", " << b.normal.n[2] << ")\n"
     << "frame: shade " << r.shade << ", light (" << r.light[0] << ", " << r.light[1] << ", "
     << r.light[2] << "), half (" << r.half[0] << ", " << r.half[1] << ", " << r.half[2]
     << "), ka " << r.ka << ", kd " << r.kd << ", ks " << r.ks << ", grad_thresh2 "
     << r.grad_thresh2 << "\n";
  return os.str();
}

// One frame: the registers set, a reset, SPEC written through its port (garbage on the data
// input while not writing), the beats through the dut, every output beat compared with the
// model's result for its input beat; then 4 drained cycles.
StreamLog run(IllumPorts& dut, const std::string& label, Rng& rng, const Layout& l,
              const dmvr::FrameRegisters& regs, const std::vector<Beat>& beats,
              const TrafficProfile& profile, const SinkScript& script = {}) {
  dmvr::sim::StreamSource source(rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(rng, profile.stall_percent);
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, kWatchdogCycles);
  for (std::size_t i = 0; i < beats.size(); ++i) source.push(i);
  StreamLog log;
  Bits idle(l.in_width());
  dut.frame(l, regs);
  dut.write_spec(false, 0, 0);
  dut.drive(false, idle, false);
  dut.reset();
  for (unsigned a = 0; a < regs.spec.size(); ++a) {
    dut.write_spec(true, a, regs.spec[a]);
    dut.tick();
  }
  dut.write_spec(false, static_cast<unsigned>(rng.bits(l.p + 1)),
                 static_cast<int64_t>(rng.bits(l.nf + 1)));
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
      const std::size_t k = scoreboard.matched();
      try {
        scoreboard.observe(decode(l, dut.out_data(l.out_width())), dut.cycle());
      } catch (const dmvr::sim::Failure&) {
        std::cout << describe(regs, beats[k]);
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

class IllumRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random frames and two real scenes' registers, random and extreme beats, random idles and
// stalls: every output beat equals the model's.
TEST_P(IllumRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  const Layout l = layout(point);
  Bench<IllumPorts> bench(kUnit, point);
  std::vector<dmvr::FrameRegisters> frames = scene_registers(l);
  for (int i = 0; i < 6; ++i) frames.push_back(random_registers(bench.rng, l));
  std::size_t compared = 0;
  for (const auto& regs : frames) {
    const auto beats = random_beats(bench.rng, l, regs, point.beats / 8);
    compared += run(*bench.dut, bench.label, bench.rng, l, regs, beats, profile).out_at.size();
  }
  std::cout << bench.label << ": " << compared << " beats compared\n";
}

INSTANTIATE_TEST_SUITE_P(Sweep, IllumRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class IllumPoint : public ::testing::TestWithParam<Point> {};

TEST_P(IllumPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// KA, KD, KS at 0, 1.0 and the largest value crossed, with white and black colours and
// normals along HALF and LIGHT (the largest N·H and N·L) and against them.
TEST_P(IllumPoint, Extremes) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<IllumPorts> bench(kUnit, point);
  const int64_t one = int64_t{1} << l.nf, kmax = 2 * one - 1, cmax = int64_t{1} << l.c;
  std::size_t compared = 0;
  for (int64_t ka : {int64_t{0}, one, kmax})
    for (int64_t kd : {int64_t{0}, one, kmax})
      for (int64_t ks : {int64_t{0}, one, kmax}) {
        dmvr::FrameRegisters regs = random_registers(bench.rng, l);
        regs.shade = true;
        regs.ka = ka;
        regs.kd = kd;
        regs.ks = ks;
        regs.grad_thresh2 = bench.rng.below(2) ? 0 : 1;
        std::vector<Beat> beats;
        for (int k = 0; k < 6; ++k)
          for (int64_t c : {int64_t{0}, cmax, cmax / 2}) {
            Beat b;
            b.tf = {c, cmax - c, c, 0};
            for (std::size_t i = 0; i < 3; ++i) {
              const int64_t h = regs.half[i], li = regs.light[i];
              const int64_t v[6] = {h, li, -h, -li, 2 * h - (h > 0), li + h};
              b.normal.n[i] = std::clamp<int64_t>(v[k], -2 * one, 2 * one - 1);
            }
            b.normal.g2 = 1 + static_cast<int64_t>(bench.rng.bits(l.g2() - 1));
            b.side = bench.rng.bits(l.side);
            beats.push_back(b);
          }
        compared += run(*bench.dut, bench.label, bench.rng, l, regs, beats,
                        {"idle30_stall30", 30, 30}).out_at.size();
      }
  std::cout << bench.label << ": " << compared << " beats compared\n";
}

TEST_P(IllumPoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<IllumPorts> bench(kUnit, point);
  const dmvr::FrameRegisters regs = random_registers(bench.rng, l);
  const unsigned beats = 500;
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, regs,
                            random_beats(bench.rng, l, regs, beats), {"none", 0, 0});
  dmvr::unit::expect_full_throughput(log, beats, kLatency);
}

TEST_P(IllumPoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<IllumPorts> bench(kUnit, point);
  const dmvr::FrameRegisters regs = random_registers(bench.rng, l);
  const StreamLog log =
      run(*bench.dut, bench.label, bench.rng, l, regs, random_beats(bench.rng, l, regs, 400),
          {"busy", 0, 20}, dmvr::sim::stall_sink(20, 80));
  EXPECT_EQ(log.max_inside, kCapacity);
  EXPECT_GE(log.in_stalls, 50u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, IllumPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
