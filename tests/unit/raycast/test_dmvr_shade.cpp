// Unit test: hdl/raycast/dmvr_shade.sv end to end against the composition of
// cpp_model/src/fixed/pipeline.cpp (render_ray_fixed): surface_normal(), modulate_opacity(),
// illuminate() or illuminate_mapped(), combine(), bit-exact on every output beat through a
// scoreboard, with random source idles and sink stalls, in the default and narrow
// configurations and on the Yosys xc7 netlist of the default one. What is compared: ctl
// always; alpha whenever the beat is not `empty`; the colour only where the model shades (TF
// alpha != 0 and alpha != 0 after modulation): the model skips transparent samples, the RTL
// computes them anyway.
// Beats: real scenes' rays (the fixed model's ray caster, sample addressing, interpolation and
// classification of assets/scenes, with their frame registers and tables), and random beats
// (gradients zero, largest, one axis, ties; colours and alphas at their ends) under random
// frame registers (SHADE, GMOD on and off, REFL_MAP in a third of the shaded frames with random
// maps over the full entry ranges, GMOD gains up to 2^20 - 1, shifts 0 and 40, GRAD_THRESH2 0
// and above every g2, KA/KD/KS 0, 1.0 and the largest). Latency and capacity are checked on
// both paths (with and without the reflectance map).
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

#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/illuminate.h"
#include "dmvr/fixed/reflectance_map.h"
#include "dmvr/fixed/interpolate.h"
#include "dmvr/fixed/pipeline.h"
#include "dmvr/fixed/ray_caster.h"
#include "dmvr/fixed/sample_address.h"
#include "dmvr/fixed/surface_normal.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats.h"
#include "dmvr/formats_io.h"
#include "dmvr/gradient.h"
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
#include "shade_models.h"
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

constexpr const char* kUnit = "dmvr_shade";
constexpr std::uint64_t kWatchdogCycles = 1000;

// ---- Beats of any width ----

// ---- Layout (the module header's) ----

struct Layout {
  Layout(const dmvr::Formats& formats, unsigned ray_bits)
      : f(formats), ray(ray_bits), c(static_cast<unsigned>(f.color_bits)),
        a(static_cast<unsigned>(f.alpha_bits)),
        gw(static_cast<unsigned>(f.gradient_bits + f.weight_bits)),
        nf(static_cast<unsigned>(f.normal_frac)), p(static_cast<unsigned>(f.spec_index_bits)) {}
  unsigned ctl() const { return 3 + ray; }
  unsigned rgba() const { return 3 * (c + 1) + a + 1; }
  unsigned vec() const { return 3 * (nf + 2); }
  unsigned in_width() const { return rgba() + 3 * gw + ctl(); }
  unsigned out_width() const { return rgba() + ctl(); }
  // dmvr_surface_normal, dmvr_illuminate and dmvr_combine; dmvr_reflectance_map before them.
  unsigned latency(bool refl_map) const {
    const unsigned rsqrt = 3 + 3 * static_cast<unsigned>(f.newton_steps);
    return 4 + rsqrt + 4 + 3 + (refl_map ? 8 + rsqrt : 0);
  }
  unsigned map_side() const { return (1u << f.refl_face_bits) + 1; }
  unsigned map_entries() const { return 6 * map_side() * map_side(); }
  dmvr::Formats f;
  unsigned ray, c, a, gw, nf, p;
};

// ctl bits: 0 first, 1 last, 2 empty, [3 +: ray] ray.
constexpr std::uint64_t kFirst = 1, kLast = 2, kEmpty = 4;

struct Beat {
  dmvr::TfEntry tf;
  int64_t g[3] = {0, 0, 0};
  std::uint64_t ctl = 0;
};

// An output beat, or the expected one with what the model leaves open.
struct Result {
  dmvr::Colour colour;
  int64_t alpha = 0;
  std::uint64_t ctl = 0;
  bool colour_free = false;  // the model does not shade this beat: any colour
  bool all_free = false;     // an empty beat: only ctl counts
  bool operator==(const Result& o) const {
    if (ctl != o.ctl) return false;
    if (all_free || o.all_free) return true;
    if (alpha != o.alpha) return false;
    return colour_free || o.colour_free || colour == o.colour;
  }
};

Bits encode(const Layout& l, const Beat& b) {
  Bits bits(l.in_width());
  const int64_t rgba[4] = {b.tf.r, b.tf.g, b.tf.b, b.tf.a};
  for (unsigned i = 0; i < 3; ++i) bits.put(i * (l.c + 1), l.c + 1, mask(rgba[i], l.c + 1));
  bits.put(3 * (l.c + 1), l.a + 1, mask(rgba[3], l.a + 1));
  unsigned pos = l.rgba();
  for (unsigned i = 0; i < 3; ++i) bits.put(pos + i * l.gw, l.gw, mask(b.g[i], l.gw));
  pos += 3 * l.gw;
  bits.put(pos, l.ctl(), b.ctl);
  return bits;
}

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  for (unsigned i = 0; i < 3; ++i)
    r.colour.c[i] = static_cast<int64_t>(bits.get(i * (l.c + 1), l.c + 1));
  r.alpha = static_cast<int64_t>(bits.get(3 * (l.c + 1), l.a + 1));
  r.ctl = bits.get(l.rgba(), l.ctl());
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{colour (" << r.colour.c[0] << ", " << r.colour.c[1] << ", " << r.colour.c[2]
     << ")" << (r.colour_free ? " (any)" : "") << ", alpha " << r.alpha << ", ctl 0x" << std::hex
     << r.ctl << (r.all_free ? " (empty)" : "") << "}";
  return os.str();
}

// pipeline.cpp's composition for one classified sample.
Result expected(const dmvr::FrameRegisters& regs, const Beat& b) {
  Result r;
  r.ctl = b.ctl;
  if (b.ctl & kEmpty) {
    r.all_free = true;
    return r;
  }
  dmvr::TfEntry tf = b.tf;
  if (tf.a == 0) {
    r.colour_free = true;
    return r;
  }
  dmvr::SurfaceNormal normal;
  if (regs.shade || regs.gmod) {
    normal = dmvr::surface_normal(b.g, regs);
    tf.a = dmvr::modulate_opacity(tf.a, normal.magnitude, regs);
    if (tf.a == 0) {
      r.colour_free = true;
      return r;
    }
  }
  const dmvr::ShadedSample s =
      dmvr::combine(tf, regs.refl_map ? dmvr::illuminate_mapped(tf, b.g, regs)
                                      : dmvr::illuminate(tf, normal, regs));
  r.colour = s.colour;
  r.alpha = s.alpha;
  return r;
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
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = std::llround(std::ldexp(v[i] / std::sqrt(len), static_cast<int>(l.nf)));
  return out;
}

dmvr::FrameRegisters random_registers(Rng& rng, const Layout& l) {
  dmvr::FrameRegisters r;
  r.formats = l.f;
  r.shade = rng.below(4) != 0;
  r.gmod = rng.below(2) != 0;
  r.refl_map = r.shade && rng.below(3) == 0;
  for (unsigned e = 0; r.refl_map && e < l.map_entries(); ++e) {
    r.refl_diffuse.push_back(static_cast<int64_t>(rng.bits(l.nf + 2)));
    r.refl_specular.push_back(static_cast<int64_t>(rng.bits(l.nf + 1)));
  }
  r.light = unit_vector(rng, l);
  r.half = unit_vector(rng, l);
  if (rng.below(4) == 0) {  // light along an axis, half = light (headlight)
    r.light = {0, 0, 0};
    r.light[rng.below(3)] = (rng.below(2) ? 1 : -1) * (int64_t{1} << l.nf);
    r.half = r.light;
  }
  const int64_t one = int64_t{1} << l.nf, kmax = 2 * one - 1;
  r.ka = pick(rng, {0, one, kmax}, 0, kmax);
  r.kd = pick(rng, {0, one, kmax}, 0, kmax);
  r.ks = pick(rng, {0, one, kmax}, 0, kmax);
  switch (rng.below(4)) {
    case 0: r.grad_thresh2 = 0; break;
    case 1: r.grad_thresh2 = int64_t{1} << (2 * l.gw); break;  // above every g2
    default: r.grad_thresh2 = static_cast<int64_t>(rng.bits(2 * l.gw - 6)); break;
  }
  const int64_t lo_max = int64_t{1} << (l.gw + 2);
  r.gmod_lo = pick(rng, {0, lo_max}, 0, int64_t{1} << l.gw);
  r.gmod_gain = pick(rng, {0, 1, (1 << 20) - 1}, 0, (1 << 20) - 1);
  r.gmod_shift = static_cast<int>(pick(rng, {0, 40, static_cast<int64_t>(l.nf)}, 0, 40));
  for (double s : dmvr::specular_table(1 + rng.below(64), static_cast<int>(l.p)))
    r.spec.push_back(std::llround(std::ldexp(s, static_cast<int>(l.nf))));
  r.rsqrt_seed = dmvr::make_rsqrt_seed(l.f);
  return r;
}

// ---- Stimulus ----

int64_t component(Rng& rng, const Layout& l) {
  const int64_t lo = -(int64_t{1} << (l.gw - 1)), hi = -lo - 1;
  switch (rng.below(5)) {
    case 0: return pick(rng, {lo, hi, 0, 1, -1}, lo, hi);
    case 1: return sext(rng.bits(1 + rng.below(l.gw - 1)), l.gw);
    default: return sext(rng.bits(l.gw), l.gw);
  }
}

Beat random_beat(Rng& rng, const Layout& l) {
  Beat b;
  const int64_t cmax = int64_t{1} << l.c, amax = int64_t{1} << l.a;
  b.tf.r = pick(rng, {0, cmax}, 0, cmax);
  b.tf.g = pick(rng, {0, cmax}, 0, cmax);
  b.tf.b = pick(rng, {0, cmax}, 0, cmax);
  b.tf.a = pick(rng, {0, 1, amax}, 0, amax);
  for (auto& g : b.g) g = component(rng, l);
  const int64_t lo = -(int64_t{1} << (l.gw - 1)), hi = -lo - 1;
  switch (rng.below(8)) {
    case 0: b.g[0] = b.g[1] = b.g[2] = 0; break;
    case 1: {
      const unsigned a = rng.below(3);
      for (unsigned i = 0; i < 3; ++i)
        if (i != a) b.g[i] = 0;
      break;
    }
    case 2:
      b.g[1] = std::clamp<int64_t>(rng.below(2) ? b.g[0] : -b.g[0], lo, hi);
      break;
    case 3:
      for (auto& g : b.g) g = rng.below(2) ? lo : hi;
      break;
    default: break;
  }
  b.ctl = rng.bits(l.ctl()) & ~kEmpty;
  if (rng.below(16) == 0) b.ctl |= kFirst | kLast | kEmpty;  // a ray without samples
  return b;
}

std::vector<Beat> random_beats(Rng& rng, const Layout& l, unsigned n) {
  std::vector<Beat> out;
  for (unsigned i = 0; i < n; ++i) out.push_back(random_beat(rng, l));
  return out;
}

std::filesystem::path scene_path(const char* name) {
  return std::filesystem::path(DMVR_SOURCE_DIR) / "assets" / "scenes" / name;
}

// A real scene: its registers and the `classified` beats of a grid of its rays, from the fixed
// model's own ray caster, sample addressing, interpolation and classification.
struct SceneFrame {
  std::string name;
  dmvr::FrameRegisters regs;
  std::vector<Beat> beats;
};

SceneFrame scene_frame(const char* name, const Layout& l, unsigned max_beats) {
  SceneFrame out;
  out.name = name;
  const dmvr::Scene scene = dmvr::load_scene(scene_path(name));
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  const auto gradients = dmvr::voxel_gradients(volume, scene.volume.gradient);
  const dmvr::VoxelMapping mapping = dmvr::voxel_mapping(volume, gradients, l.f);
  const std::vector<uint32_t> words = dmvr::make_voxel_words(volume, gradients, mapping, l.f);
  out.regs = dmvr::make_frame_registers(scene, volume, mapping, l.f);
  const dmvr::FrameRegisters& regs = out.regs;
  dmvr::VoxelMemory memory{regs.vol_dim, &words};
  const std::uint64_t ray_mask = (std::uint64_t{1} << l.ray) - 1;
  std::uint64_t ray = 0;
  // Rays on a coarse grid, centre rows first (where the object is), until max_beats.
  for (int step : {7, 5, 3})
    for (int py = regs.height / 2; py < regs.height && out.beats.size() < max_beats; py += step * 4)
      for (int px = 0; px < regs.width && out.beats.size() < max_beats; px += step) {
        const dmvr::FixedRay r = dmvr::cast_ray(regs, px, py);
        const std::uint64_t tag = (ray++ & ray_mask) << 3;
        if (r.count <= 0) {
          Beat b;
          b.ctl = tag | kFirst | kLast | kEmpty;
          out.beats.push_back(b);
          continue;
        }
        int64_t previous = 0;
        for (int64_t k = r.k_first; k < r.k_first + r.count; ++k) {
          const dmvr::SampleAddress a = dmvr::address_sample(dmvr::sample_position(r, k), l.f);
          const auto n = memory.read_neighbours(dmvr::neighbour_box(a.base, regs.vol_dim));
          const dmvr::InterpolatedSample s = dmvr::interpolate(n, a.weight, l.f);
          Beat b;
          b.tf = dmvr::classify(s.density, k == r.k_first ? s.density : previous, regs);
          previous = s.density;
          for (int i = 0; i < 3; ++i) b.g[i] = s.gradient[i];
          b.ctl = tag | (k == r.k_first ? kFirst : 0) | (k + 1 == r.k_first + r.count ? kLast : 0);
          out.beats.push_back(b);
        }
      }
  return out;
}

// ---- The dut ----

class ShadePorts {
 public:
  virtual ~ShadePorts() = default;
  virtual void frame(const Layout& l, const dmvr::FrameRegisters& regs) = 0;
  virtual void write_spec(bool we, unsigned addr, int64_t data) = 0;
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

Bits vector_bits(const Layout& l, const dmvr::Vec3i& v) {
  Bits bits(l.vec());
  for (unsigned i = 0; i < 3; ++i) bits.put(i * (l.nf + 2), l.nf + 2, mask(v[i], l.nf + 2));
  return bits;
}

template <class V>
class ShadeDut final : public ShadePorts {
 public:
  ShadeDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void frame(const Layout& l, const dmvr::FrameRegisters& r) override {
    sim_->shade_i = r.shade;
    sim_->gmod_i = r.gmod;
    sim_->refl_map_i = r.refl_map;
    to_port(sim_->light_i, vector_bits(l, r.light));
    to_port(sim_->half_i, vector_bits(l, r.half));
    sim_->ka_i = static_cast<std::uint32_t>(r.ka);
    sim_->kd_i = static_cast<std::uint32_t>(r.kd);
    sim_->ks_i = static_cast<std::uint32_t>(r.ks);
    sim_->grad_thresh2_i = static_cast<std::uint64_t>(r.grad_thresh2);
    sim_->gmod_lo_i = static_cast<std::uint32_t>(r.gmod_lo);
    sim_->gmod_gain_i = static_cast<std::uint32_t>(r.gmod_gain);
    sim_->gmod_shift_i = static_cast<std::uint8_t>(r.gmod_shift);
  }
  void write_spec(bool we, unsigned addr, int64_t data) override {
    sim_->spec_we_i = we;
    sim_->spec_addr_i = static_cast<std::uint32_t>(addr);
    sim_->spec_data_i = static_cast<std::uint32_t>(data);
  }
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
std::unique_ptr<ShadePorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<ShadeDut<V>>(name, seed);
}

struct Point {
  const char* name;
  const char* config;
  unsigned ray_bits;
  unsigned beats;
  std::unique_ptr<ShadePorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_SHADE_POINT(config, ray_bits)                                          \
  {"rtl_" #config, #config, ray_bits, 8000, &make<Vdmvr_shade_##config>,            \
   &dmvr::sim::package_formats<Vdmvr_shade_##config##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_SHADE_MODELS(DMVR_SHADE_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_default", "default", DMVR_SHADE_NETLIST_RAY_BITS, 1500,
     &make<Vdmvr_shade_netlist>, &dmvr::sim::package_formats<Vdmvr_shade_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_SHADE_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.ray_bits);
}

std::string describe(const dmvr::FrameRegisters& r, const Beat& b) {
  std::ostringstream os;
  os << "input: tf (" << b.tf.r << ", " << b.tf.g << ", " << b.tf.b << ", " << b.tf.a
     << "), g (" << b.g[0] << ", " << b.g[1] << ", " << b.g[2] << ")\n"
     << "frame: shade " << r.shade << ", refl_map " << r.refl_map << ", gmod " << r.gmod
     << " lo " << r.gmod_lo << " gain " << r.gmod_gain << " shift " << r.gmod_shift
     << ", ka " << r.ka << ", kd " << r.kd << ", ks " << r.ks << ", grad_thresh2 "
     << r.grad_thresh2 << "\n";
  return os.str();
}

// One frame: the registers set, a reset, SPEC, SEED and the maps written through their ports
// (the maps' entry (face·S + j)·S + i, S = 2^M + 1, at port address i | j << 9 | face << 18),
// the beats through the dut, every output beat compared with the model's; then 4 drained cycles.
StreamLog run(ShadePorts& dut, const std::string& label, Rng& rng, const Layout& l,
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
  dut.write_seed(false, 0, 0);
  dut.write_map(false, false, 0, 0);
  dut.drive(false, idle, false);
  dut.reset();
  const std::size_t entries = std::max(regs.spec.size(), regs.rsqrt_seed.size());
  for (unsigned a = 0; a < entries; ++a) {
    dut.write_spec(a < regs.spec.size(), a, a < regs.spec.size() ? regs.spec[a] : 0);
    dut.write_seed(a < regs.rsqrt_seed.size(), a,
                   a < regs.rsqrt_seed.size() ? regs.rsqrt_seed[a] : 0);
    dut.tick();
  }
  dut.write_spec(false, 0, 0);
  dut.write_seed(false, 0, 0);
  const unsigned side = l.map_side(), map = static_cast<unsigned>(regs.refl_diffuse.size());
  for (unsigned e = 0; e < 2 * map; ++e) {
    const bool specular = e >= map;
    const unsigned entry = e % map;
    const unsigned address =
        entry % side | (entry / side % side) << 9 | entry / (side * side) << 18;
    dut.write_map(true, specular, address,
                  specular ? regs.refl_specular[entry] : regs.refl_diffuse[entry]);
    dut.tick();
  }
  dut.write_map(false, false, 0, 0);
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

// Counts of what a run exercised (so a report can say what was compared).
struct Coverage {
  std::size_t beats = 0, shaded = 0, transparent = 0, empty = 0;
  void add(const dmvr::FrameRegisters& regs, const std::vector<Beat>& beats_in) {
    for (const Beat& b : beats_in) {
      const Result r = expected(regs, b);
      ++beats;
      if (r.all_free) ++empty;
      else if (r.colour_free) ++transparent;
      else ++shaded;
    }
  }
};

const char* const kScenes[] = {"volume_neghip_persp.json", "volume_neghip_gmod_persp.json",
                               "volume_neghip_reflmap_persp.json", "volume_ml_persp.json",
                               "default.json"};

class ShadeRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random frames and random and extreme beats, random idles and stalls.
TEST_P(ShadeRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  const Layout l = layout(point);
  Bench<ShadePorts> bench(kUnit, point);
  Coverage cov;
  for (int i = 0; i < 8; ++i) {
    const dmvr::FrameRegisters regs = random_registers(bench.rng, l);
    const auto beats = random_beats(bench.rng, l, point.beats / 8);
    cov.add(regs, beats);
    run(*bench.dut, bench.label, bench.rng, l, regs, beats, profile);
  }
  std::cout << bench.label << ": " << cov.beats << " beats compared (" << cov.shaded
            << " shaded, " << cov.transparent << " transparent, " << cov.empty << " empty)\n";
}

INSTANTIATE_TEST_SUITE_P(Sweep, ShadeRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class ShadePoint : public ::testing::TestWithParam<Point> {};

TEST_P(ShadePoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// Real scenes: their registers and tables, the classified samples of their rays.
TEST_P(ShadePoint, Scenes) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<ShadePorts> bench(kUnit, point);
  for (const char* name : kScenes) {
    const SceneFrame frame = scene_frame(name, l, point.beats / 2);
    Coverage cov;
    cov.add(frame.regs, frame.beats);
    run(*bench.dut, bench.label + " " + name, bench.rng, l, frame.regs, frame.beats,
        {"idle30_stall30", 30, 30});
    std::cout << bench.label << " " << name << ": " << cov.beats << " beats compared ("
              << cov.shaded << " shaded, " << cov.transparent << " transparent, " << cov.empty
              << " empty)\n";
  }
}

TEST_P(ShadePoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<ShadePorts> bench(kUnit, point);
  const unsigned beats = 500;
  for (const bool refl_map : {false, true}) {
    dmvr::FrameRegisters regs;
    do regs = random_registers(bench.rng, l);
    while (regs.refl_map != refl_map);
    const StreamLog log =
        run(*bench.dut, bench.label, bench.rng, l, regs, random_beats(bench.rng, l, beats),
            {"none", 0, 0});
    dmvr::unit::expect_full_throughput(log, beats, l.latency(refl_map));
  }
}

// Capacity: every stage register of the units on the path and their skid buffers' second
// slots.
TEST_P(ShadePoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<ShadePorts> bench(kUnit, point);
  for (const bool refl_map : {false, true}) {
    dmvr::FrameRegisters regs;
    do regs = random_registers(bench.rng, l);
    while (regs.refl_map != refl_map);
    const StreamLog log =
        run(*bench.dut, bench.label, bench.rng, l, regs, random_beats(bench.rng, l, 400),
            {"busy", 0, 20}, dmvr::sim::stall_sink(30, 100));
    EXPECT_EQ(log.max_inside, l.latency(refl_map) + (refl_map ? 4 : 3));
    EXPECT_GE(log.in_stalls, 40u);
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, ShadePoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
