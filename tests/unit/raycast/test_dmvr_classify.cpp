// Unit test: hdl/raycast/dmvr_classify.sv against dmvr::classify()
// (cpp_model/include/dmvr/fixed/classify.h), bit-exact on every output beat through a
// scoreboard (so the latency is free), in every configuration of hdl/configs (each with its own
// RayBits; narrow has tf_frac_bits 0, the nearest lookup) and on the Yosys xc7 netlist of the
// default one. A run is a sequence of frames: between frames, with the pipeline drained, the
// host (re)loads all or some TF entries through tf_we_i and sets the frame registers; then rays
// of random lengths (0: one empty beat) go through with random source idles and sink stalls.
// Each beat is expected as pipeline.cpp calls the model: classify(d, first ? d : d_prev, regs),
// d_prev the previous beat's density of the same ray slot (with 8 slots the rays interleave beat
// by beat); an empty beat gives rgba 0; gradient and ctl pass through.
// Stimulus: tables of random entries with extreme ones (0, 2^C / 2^A, and now and then any
// value of the field's bits), steps between neighbours from 0 to full scale both ways, constant
// tables; densities random and extreme (0, the largest (2^D - 1)·2^W and above it, exact table
// points and their neighbours, the rounding points of the nearest lookup); interval sets of 1..8
// random, overlapping, empty (lo > hi), touching, one-point and full-range intervals with the
// saturated bound (2^D - 1)·2^W + 1, densities at their bounds and beside them.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <type_traits>
#include <vector>

#include "classify_points.h"
#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/frame_registers.h"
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
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::unit::Bits;
using dmvr::unit::to_port;
using dmvr::unit::from_port;
using dmvr::FrameRegisters;
using dmvr::TfEntry;
using dmvr::sim::Rng;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_classify";
constexpr std::uint64_t kWatchdogCycles = 1000;
constexpr unsigned kLatency = 3;
// Beats held inside when the sink stops: the stage 1 and 2 registers, the output skid buffer's
// two registers.
constexpr unsigned kCapacity = 4;

// A beat of any width, as 32-bit words LSB first (the ports are wider than 64 bits).

// Verilator port <-> Bits: CData..QData up to 64 bits, VlWide<N> above.

// The stream and register formats of one configuration, RayBits and RaySlots (the module
// header's).
struct Layout {
  Layout(const dmvr::Formats& formats, unsigned ray_bits, unsigned ray_slots)
      : f(formats), rays(ray_bits), slots(ray_slots), w(static_cast<unsigned>(f.weight_bits)),
        d(static_cast<unsigned>(f.density_bits)), g(static_cast<unsigned>(f.gradient_bits)),
        c(static_cast<unsigned>(f.color_bits)), a(static_cast<unsigned>(f.alpha_bits)) {}
  unsigned rgba() const { return 3 * (c + 1) + (a + 1); }
  unsigned dens() const { return d + w; }
  unsigned bound() const { return d + w + 1; }
  unsigned grad() const { return 3 * (g + w); }
  unsigned ctl() const { return 3 + rays; }
  unsigned in_width() const { return dens() + grad() + ctl(); }
  unsigned out_width() const { return rgba() + grad() + ctl(); }
  int64_t dens_max() const { return (int64_t{1} << dens()) - 1; }     // the field's largest
  int64_t dens_top() const { return ((int64_t{1} << d) - 1) << w; }  // (2^D - 1)·2^W
  unsigned slot(std::uint64_t ray) const { return static_cast<unsigned>(ray & (slots - 1)); }
  dmvr::Formats f;
  unsigned rays, slots, w, d, g, c, a;
};

void put_rgba(Bits& bits, unsigned pos, const Layout& l, const TfEntry& e) {
  bits.put(pos, l.c + 1, static_cast<std::uint64_t>(e.r));
  bits.put(pos + (l.c + 1), l.c + 1, static_cast<std::uint64_t>(e.g));
  bits.put(pos + 2 * (l.c + 1), l.c + 1, static_cast<std::uint64_t>(e.b));
  bits.put(pos + 3 * (l.c + 1), l.a + 1, static_cast<std::uint64_t>(e.a));
}
TfEntry get_rgba(const Bits& bits, unsigned pos, const Layout& l) {
  TfEntry e;
  e.r = static_cast<int64_t>(bits.get(pos, l.c + 1));
  e.g = static_cast<int64_t>(bits.get(pos + (l.c + 1), l.c + 1));
  e.b = static_cast<int64_t>(bits.get(pos + 2 * (l.c + 1), l.c + 1));
  e.a = static_cast<int64_t>(bits.get(pos + 3 * (l.c + 1), l.a + 1));
  return e;
}

// One input beat: density, the gradient field (3 x (G+W) bits, passed through) as raw bits
// (up to 3 x 28 bits, so two words), ctl.
struct Beat {
  int64_t density = 0;
  std::uint64_t grad_lo = 0, grad_hi = 0;  // gradient bits [0, 64) and [64, GradW)
  bool first = false, last = false, empty = false;
  std::uint64_t ray = 0;
};

std::uint64_t ctl_bits(const Beat& b) {
  return (b.first ? 1u : 0u) | (b.last ? 2u : 0u) | (b.empty ? 4u : 0u) | (b.ray << 3);
}

void put_grad(Bits& bits, unsigned pos, const Layout& l, const Beat& b) {
  const unsigned n = l.grad();
  bits.put(pos, std::min(n, 64u), b.grad_lo);
  if (n > 64) bits.put(pos + 64, n - 64, b.grad_hi);
}

Bits encode(const Layout& l, const Beat& b) {
  Bits bits(l.in_width());
  bits.put(0, l.dens(), static_cast<std::uint64_t>(b.density));
  put_grad(bits, l.dens(), l, b);
  bits.put(l.dens() + l.grad(), l.ctl(), ctl_bits(b));
  return bits;
}

// An output beat, decoded (every bit of out_data_o is in one field).
struct Result {
  TfEntry rgba;
  std::uint64_t grad_lo = 0, grad_hi = 0;
  std::uint64_t ctl = 0;
  bool operator==(const Result&) const = default;
};

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  r.rgba = get_rgba(bits, 0, l);
  const unsigned n = l.grad(), pos = l.rgba();
  r.grad_lo = bits.get(pos, std::min(n, 64u));
  if (n > 64) r.grad_hi = bits.get(pos + 64, n - 64);
  r.ctl = bits.get(pos + n, l.ctl());
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{rgba (" << r.rgba.r << ", " << r.rgba.g << ", " << r.rgba.b << ", " << r.rgba.a
     << "), gradient 0x" << std::hex << r.grad_hi << "_" << r.grad_lo << ", ctl 0x" << r.ctl
     << "}";
  return os.str();
}

// The model as pipeline.cpp uses it: previous = density for a ray's first sample.
Result expected(const FrameRegisters& regs, const Beat& b, int64_t d_prev) {
  Result r;
  if (!b.empty) r.rgba = dmvr::classify(b.density, b.first ? b.density : d_prev, regs);
  r.grad_lo = b.grad_lo;
  r.grad_hi = b.grad_hi;
  r.ctl = ctl_bits(b);
  return r;
}

// ---- Stimulus ----

int64_t unit_value(Rng& rng, unsigned frac) {
  const int64_t one = int64_t{1} << frac;
  switch (rng.below(12)) {
    case 0: case 1: return 0;
    case 2: case 3: return one;
    case 4: return 1;
    case 5: return one - 1;
    case 6: return static_cast<int64_t>(rng.bits(frac + 1));  // any value of the field
    default: return static_cast<int64_t>(rng.below(static_cast<std::uint32_t>(one) + 1));
  }
}

TfEntry random_entry(Rng& rng, const Layout& l) {
  return {unit_value(rng, l.c), unit_value(rng, l.c), unit_value(rng, l.c), unit_value(rng, l.a)};
}

// One field's next table value: the same, a full-scale step either way, a small step, random.
int64_t next_field(Rng& rng, int64_t prev, unsigned frac) {
  const int64_t one = int64_t{1} << frac;
  switch (rng.below(8)) {
    case 0: case 1: return prev;
    case 2: return prev == 0 ? one : 0;
    case 3: return std::clamp<int64_t>(prev + static_cast<int64_t>(rng.below(5)) - 2, 0, one);
    default: return unit_value(rng, frac);
  }
}

std::vector<TfEntry> random_table(Rng& rng, const Layout& l) {
  const std::size_t n = std::size_t{1} << l.d;
  std::vector<TfEntry> tf(n);
  const unsigned kind = rng.below(10);
  if (kind == 0) {  // constant (0, full scale or random)
    const TfEntry e = random_entry(rng, l);
    std::fill(tf.begin(), tf.end(), e);
    return tf;
  }
  if (kind == 1) {  // alternating 0 and full scale: the largest steps at every entry
    const int64_t c1 = int64_t{1} << l.c, a1 = int64_t{1} << l.a;
    for (std::size_t i = 0; i < n; ++i) {
      tf[i] = (i & 1) ? TfEntry{c1, 0, c1, a1} : TfEntry{0, c1, 0, 0};
    }
    return tf;
  }
  tf[0] = random_entry(rng, l);
  for (std::size_t i = 1; i < n; ++i) {
    tf[i] = {next_field(rng, tf[i - 1].r, l.c), next_field(rng, tf[i - 1].g, l.c),
             next_field(rng, tf[i - 1].b, l.c), next_field(rng, tf[i - 1].a, l.a)};
  }
  return tf;
}

// An interval bound: anywhere in [0, (2^D - 1)·2^W + 1] (the saturated bound), at the ends, or
// rarely any value of the register's bits.
int64_t random_bound(Rng& rng, const Layout& l) {
  const int64_t sat = l.dens_top() + 1;
  switch (rng.below(10)) {
    case 0: return 0;
    case 1: return sat;
    case 2: return l.dens_top();
    case 3: return static_cast<int64_t>(rng.bits(l.bound()));
    default: return static_cast<int64_t>(rng.next() % static_cast<std::uint64_t>(sat + 1));
  }
}

void random_intervals(Rng& rng, const Layout& l, FrameRegisters& regs) {
  regs.interval_count = 1 + static_cast<int>(rng.below(8));
  const int64_t sat = l.dens_top() + 1;
  for (std::size_t i = 0; i < regs.interval.size(); ++i) {
    dmvr::IntervalRegister& r = regs.interval[i];
    int64_t lo = random_bound(rng, l), hi = random_bound(rng, l);
    switch (rng.below(8)) {
      case 0:  // empty: lo > hi
        if (lo == hi) hi = lo - 1;
        if (lo < hi) std::swap(lo, hi);
        break;
      case 1:  // one point
        hi = lo;
        break;
      case 2:  // touches the previous interval
        if (i > 0) lo = regs.interval[i - 1].hi;
        hi = std::max(lo, hi);
        break;
      case 3:  // the whole range
        lo = 0;
        hi = sat;
        break;
      case 4:  // narrow
        hi = std::min(sat, lo + static_cast<int64_t>(rng.below(4u << l.w)));
        break;
      default:
        if (lo > hi) std::swap(lo, hi);
        break;
    }
    const int64_t bmax = (int64_t{1} << l.bound()) - 1;
    r.lo = std::clamp<int64_t>(lo, 0, bmax);
    r.hi = std::clamp<int64_t>(hi, 0, bmax);
    r.rgba = random_entry(rng, l);
  }
}

// A density: random, an extreme, a table point or next to one, a rounding point of the nearest
// lookup, or (interval mode) at or beside a bound.
int64_t random_density(Rng& rng, const Layout& l, const FrameRegisters& regs) {
  const int64_t one = int64_t{1} << l.w;
  const int64_t j = static_cast<int64_t>(rng.bits(l.d)) << l.w;
  int64_t d = 0;
  switch (rng.below(16)) {
    case 0: d = 0; break;
    case 1: d = l.dens_top(); break;
    case 2: d = l.dens_top() + static_cast<int64_t>(rng.below(static_cast<std::uint32_t>(one)));
      break;  // above every interpolated density, still u(D+W)
    case 3: d = j; break;
    case 4: d = j - 1; break;
    case 5: d = j + 1; break;
    case 6: d = j + one / 2; break;
    case 7: d = j + one / 2 - 1; break;
    case 8: d = j + one - 1; break;
    case 9: case 10: case 11:
      if (regs.intervals) {
        const auto& r = regs.interval[rng.below(8)];
        d = (rng.below(2) ? r.lo : r.hi) + static_cast<int64_t>(rng.below(3)) - 1;
        break;
      }
      [[fallthrough]];
    default: d = static_cast<int64_t>(rng.bits(l.dens())); break;
  }
  return std::clamp<int64_t>(d, 0, l.dens_max());
}

// Rays of random lengths (0: the empty beat, 1, short, long), numbered from `ray`.
std::vector<Beat> random_rays(Rng& rng, const Layout& l, const FrameRegisters& regs,
                              unsigned beats, std::uint64_t& ray) {
  std::vector<Beat> out;
  const std::uint64_t ray_mask = (std::uint64_t{1} << l.rays) - 1;
  while (out.size() < beats) {
    unsigned n = 0;
    switch (rng.below(6)) {
      case 0: n = 0; break;
      case 1: n = 1; break;
      case 2: case 3: n = 2 + rng.below(8); break;
      default: n = 10 + rng.below(60); break;
    }
    const unsigned count = std::max(n, 1u);
    int64_t d = random_density(rng, l, regs);
    for (unsigned k = 0; k < count; ++k) {
      Beat b;
      // Inside a ray, densities often move little, as interpolated samples do.
      if (k > 0) {
        d = rng.below(2) ? random_density(rng, l, regs)
                         : std::clamp<int64_t>(
                               d + static_cast<int64_t>(rng.below(8u << l.w)) - (4 << l.w), 0,
                               l.dens_max());
      }
      b.density = n == 0 ? static_cast<int64_t>(rng.bits(l.dens())) : d;  // empty: garbage
      b.grad_lo = rng.next();
      b.grad_hi = rng.next();
      if (l.grad() < 64) b.grad_lo &= (std::uint64_t{1} << l.grad()) - 1;
      b.grad_hi = l.grad() > 64 ? b.grad_hi & ((std::uint64_t{1} << (l.grad() - 64)) - 1) : 0;
      b.first = k == 0;
      b.last = k + 1 == count;
      b.empty = n == 0;
      b.ray = ray & ray_mask;
      out.push_back(b);
    }
    ++ray;
  }
  return out;
}

// A frame: its registers (table and intervals) and its beats; `reload` the TF entries the host
// writes before it (all of them for the first frame).
struct Frame {
  FrameRegisters regs;
  std::vector<std::size_t> reload;
  std::vector<Beat> beats;
};

FrameRegisters base_registers(const Layout& l) {
  FrameRegisters regs;
  regs.formats = l.f;
  regs.tf.assign(std::size_t{1} << l.d, TfEntry{});
  regs.interval_count = 1;
  return regs;
}

// `frames` frames of `beats` beats each, alternating table and interval mode at random.
std::vector<Frame> random_frames(Rng& rng, const Layout& l, unsigned frames, unsigned beats) {
  std::vector<Frame> out;
  FrameRegisters regs = base_registers(l);
  std::uint64_t ray = 0;
  for (unsigned i = 0; i < frames; ++i) {
    Frame fr;
    const std::vector<TfEntry> tf = random_table(rng, l);
    const std::size_t n = tf.size();
    if (i == 0 || rng.below(2)) {  // the whole table
      for (std::size_t j = 0; j < n; ++j) fr.reload.push_back(j);
    } else {  // some entries
      const unsigned k = 1 + rng.below(32);
      for (unsigned m = 0; m < k; ++m) fr.reload.push_back(rng.next() % n);
    }
    for (std::size_t j : fr.reload) regs.tf[j] = tf[j];
    regs.intervals = (i % 2 == 1) ^ (rng.below(4) == 0);
    random_intervals(rng, l, regs);
    fr.regs = regs;
    // With ray slots, the rays interleave beat by beat.
    std::vector<std::vector<Beat>> rays;
    for (const Beat& b : random_rays(rng, l, regs, beats, ray)) {
      if (b.first) rays.emplace_back();
      rays.back().push_back(b);
    }
    const auto slot_of = [&](std::size_t r) { return l.slot(rays[r].front().ray); };
    fr.beats = dmvr::unit::interleave_slots(rays, l.slots, slot_of, rng);
    out.push_back(std::move(fr));
  }
  return out;
}

// ---- The dut ----

class ClassifyPorts {
 public:
  virtual ~ClassifyPorts() = default;
  // Frame registers (constant during a frame).
  virtual void frame(const FrameRegisters& regs, const Layout& l) = 0;
  // The TF write port for the next edge.
  virtual void tf_write(bool we, std::uint64_t addr, const Bits& data) = 0;
  virtual void drive(bool in_valid, const Bits& in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out_data(unsigned width) = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class ClassifyDut final : public ClassifyPorts {
 public:
  ClassifyDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void frame(const FrameRegisters& regs, const Layout& l) override {
    sim_->class_mode_i = regs.intervals;
    sim_->interval_count_i = static_cast<std::uint8_t>(regs.interval_count);
    Bits lo(8 * l.bound()), hi(8 * l.bound()), rgba(8 * l.rgba());
    for (unsigned i = 0; i < 8; ++i) {
      lo.put(i * l.bound(), l.bound(), static_cast<std::uint64_t>(regs.interval[i].lo));
      hi.put(i * l.bound(), l.bound(), static_cast<std::uint64_t>(regs.interval[i].hi));
      put_rgba(rgba, i * l.rgba(), l, regs.interval[i].rgba);
    }
    to_port(sim_->interval_lo_i, lo);
    to_port(sim_->interval_hi_i, hi);
    to_port(sim_->interval_rgba_i, rgba);
  }
  void tf_write(bool we, std::uint64_t addr, const Bits& data) override {
    sim_->tf_we_i = we;
    sim_->tf_addr_i = static_cast<std::remove_reference_t<decltype(sim_->tf_addr_i)>>(addr);
    to_port(sim_->tf_data_i, data);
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
std::unique_ptr<ClassifyPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<ClassifyDut<V>>(name, seed);
}

// One verilated point: a configuration with its RayBits, RTL or netlist.
struct Point {
  const char* name;
  const char* config;
  unsigned rays;
  unsigned slots;  // RaySlots
  unsigned beats;  // per random run (the netlist simulates far more slowly)
  std::unique_ptr<ClassifyPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();  // the widths its package was generated with
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_CLASSIFY_POINT(config, rays)                                        \
  {"rtl_" #config, #config, rays, 1, 20000, &make<Vdmvr_classify_##config>,       \
   &dmvr::sim::package_formats<Vdmvr_classify_##config##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_CLASSIFY_POINTS(DMVR_CLASSIFY_POINT)
    {"rtl_default_slots8", "default", DMVR_CLASSIFY_SLOTS_RAYS, 8, 20000,
     &make<Vdmvr_classify_slots>, &dmvr::sim::package_formats<Vdmvr_classify_slots_dmvr_fixed_pkg>},
#ifdef DMVR_NETLIST
    // The netlist has no package of its own: it was synthesised from the default one.
    {"netlist_xc7_default", "default", DMVR_CLASSIFY_NETLIST_RAYS, 1, 3000,
     &make<Vdmvr_classify_netlist>,
     &dmvr::sim::package_formats<Vdmvr_classify_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_CLASSIFY_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.rays, point.slots);
}

// Drives the frames through the dut: per frame, with the pipeline empty, the TF writes (one
// per cycle, garbage on the idle input), then the beats with the profile's idles and stalls,
// every output beat compared with the model's result for the input beat it came from, in
// order; the next frame starts once every beat is out. Then 4 drained cycles in which nothing
// more comes out. The log covers every frame.
StreamLog run(ClassifyPorts& dut, const std::string& label, Rng& rng, const Layout& l,
              const std::vector<Frame>& frames, const TrafficProfile& profile,
              const SinkScript& script = {}) {
  dmvr::sim::StreamSource source(rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(rng, profile.stall_percent);
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, kWatchdogCycles);
  StreamLog log;
  Bits idle(l.in_width()), no_write(l.rgba());
  const auto garbage = [&] {
    for (unsigned pos = 0; pos < idle.width(); pos += 64) {
      idle.put(pos, std::min(64u, idle.width() - pos), rng.next());
    }
  };
  dut.frame(frames.front().regs, l);
  dut.tf_write(false, 0, no_write);
  dut.drive(false, idle, false);
  dut.reset();
  std::size_t total = 0;
  for (const Frame& fr : frames) {
    // Host writes between frames; the input shows garbage without valid.
    for (std::size_t j : fr.reload) {
      Bits data(l.rgba());
      put_rgba(data, 0, l, fr.regs.tf[j]);
      dut.tf_write(true, j, data);
      garbage();
      dut.drive(false, idle, sink.ready());
      dmvr::sim::check_port(label, dut.cycle(), "out_valid_o (loading)", dut.out_valid(), false);
      dut.tick();
    }
    dut.tf_write(false, 0, no_write);
    dut.frame(fr.regs, l);
    for (std::size_t i = 0; i < fr.beats.size(); ++i) source.push(i);
    total += fr.beats.size();
    std::vector<int64_t> d_prev(l.slots, 0);  // each slot's previous beat's density
    while (scoreboard.matched() < total) {
      if (script) script(dut.cycle(), sink);
      const bool in_valid = source.valid();
      const std::size_t index = static_cast<std::size_t>(source.data());
      if (!in_valid) garbage();  // garbage while idle: the unit must not take it
      dut.drive(in_valid, in_valid ? encode(l, fr.beats[index]) : idle, sink.ready());
      const bool in_ready = dut.in_ready(), out_valid = dut.out_valid();
      bool moved = false;
      log.in_stalls += in_ready ? 0 : 1;
      if (source.edge(in_ready)) {
        const Beat& b = fr.beats[index];
        scoreboard.expect(expected(fr.regs, b, d_prev[l.slot(b.ray)]));
        d_prev[l.slot(b.ray)] = b.density;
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

class ClassifyRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random frames (tables, intervals, both modes), random rays, random idles and stalls: every
// beat equals the model's.
TEST_P(ClassifyRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  const Layout l = layout(point);
  Bench<ClassifyPorts> bench(kUnit, point);
  const unsigned frames = 8;
  const std::vector<Frame> fr = random_frames(bench.rng, l, frames, point.beats / frames);
  const StreamLog log = run(*bench.dut, bench.label, bench.rng, l, fr, profile);
  std::size_t beats = 0;
  for (const Frame& f : fr) beats += f.beats.size();
  EXPECT_EQ(log.out_at.size(), beats);
}

INSTANTIATE_TEST_SUITE_P(Sweep, ClassifyRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class ClassifyPoint : public ::testing::TestWithParam<Point> {};

// The generated package's widths are the configuration's (formats_check.h).
TEST_P(ClassifyPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// Table mode, every entry j: the densities j·2^W + {0, 1, 2^(W-1) - 1, 2^(W-1), 2^W - 1}, and
// j·2^W - 1, up to the largest value of the field; random tables, one sample per ray.
TEST_P(ClassifyPoint, TableCorners) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<ClassifyPorts> bench(kUnit, point);
  std::vector<Frame> frames;
  std::uint64_t ray = 0;
  for (unsigned k = 0; k < 3; ++k) {
    Frame fr;
    fr.regs = base_registers(l);
    fr.regs.tf = random_table(bench.rng, l);
    if (k == 1) {  // 0 and full scale alternating
      const int64_t c1 = int64_t{1} << l.c, a1 = int64_t{1} << l.a;
      for (std::size_t i = 0; i < fr.regs.tf.size(); ++i) {
        fr.regs.tf[i] = (i & 1) ? TfEntry{c1, c1, 0, a1} : TfEntry{0, 0, c1, 0};
      }
    }
    for (std::size_t j = 0; j < fr.regs.tf.size(); ++j) fr.reload.push_back(j);
    const int64_t one = int64_t{1} << l.w;
    std::vector<int64_t> ds;
    for (int64_t j = 0; j < (int64_t{1} << l.d); ++j) {
      for (int64_t o : {int64_t{0}, int64_t{1}, one / 2 - 1, one / 2, one - 1, -int64_t{1}}) {
        const int64_t d = (j << l.w) + o;
        if (d >= 0 && d <= l.dens_max()) ds.push_back(d);
      }
    }
    ds.push_back(l.dens_max());
    std::sort(ds.begin(), ds.end());
    ds.erase(std::unique(ds.begin(), ds.end()), ds.end());
    for (int64_t d : ds) {
      Beat b;
      b.density = d;
      b.first = b.last = true;
      b.grad_lo = bench.rng.next() & ((std::uint64_t{1} << std::min(l.grad(), 63u)) - 1);
      b.ray = ray++ & ((std::uint64_t{1} << l.rays) - 1);
      fr.beats.push_back(b);
    }
    frames.push_back(std::move(fr));
  }
  run(*bench.dut, bench.label, bench.rng, l, frames, {"idle30_stall30", 30, 30});
}

// Interval mode: every pair of densities (d_prev, d) from the bounds of the intervals and
// their neighbours, as two-sample rays (the second compares the segment), across interval sets
// with every count 1..8.
TEST_P(ClassifyPoint, IntervalCorners) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<ClassifyPorts> bench(kUnit, point);
  std::vector<Frame> frames;
  std::uint64_t ray = 0;
  for (int count = 1; count <= 8; ++count) {
    Frame fr;
    fr.regs = base_registers(l);
    fr.regs.intervals = true;
    random_intervals(bench.rng, l, fr.regs);
    fr.regs.interval_count = count;
    if (count == 1) fr.reload.push_back(0);  // the table is never read
    std::vector<int64_t> ds = {0, l.dens_top(), l.dens_max()};
    for (int i = 0; i < count; ++i) {
      for (int64_t e : {fr.regs.interval[i].lo, fr.regs.interval[i].hi}) {
        for (int64_t o = -1; o <= 1; ++o) ds.push_back(std::clamp(e + o, int64_t{0},
                                                                  l.dens_max()));
      }
    }
    std::sort(ds.begin(), ds.end());
    ds.erase(std::unique(ds.begin(), ds.end()), ds.end());
    // Every pair, or (more than the point's budget) as many random pairs.
    std::vector<std::pair<int64_t, int64_t>> pairs;
    const std::size_t budget = point.beats / 4;
    if (ds.size() * ds.size() <= budget) {
      for (int64_t a : ds)
        for (int64_t b : ds) pairs.emplace_back(a, b);
    } else {
      const auto n = static_cast<std::uint32_t>(ds.size());
      for (std::size_t m = 0; m < budget; ++m) {
        pairs.emplace_back(ds[bench.rng.below(n)], ds[bench.rng.below(n)]);
      }
    }
    for (const auto& [a, b] : pairs) {
      for (int k = 0; k < 2; ++k) {
        Beat s;
        s.density = k == 0 ? a : b;
        s.first = k == 0;
        s.last = k == 1;
        s.ray = ray & ((std::uint64_t{1} << l.rays) - 1);
        fr.beats.push_back(s);
      }
      ++ray;
    }
    frames.push_back(std::move(fr));
  }
  run(*bench.dut, bench.label, bench.rng, l, frames, {"idle30_stall30", 30, 30});
}

// No idles, no stalls: one beat per clock in and out, each kLatency cycles after it went in.
TEST_P(ClassifyPoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<ClassifyPorts> bench(kUnit, point);
  for (const bool intervals : {false, true}) {
    std::vector<Frame> frames = random_frames(bench.rng, l, 1, 500);
    frames[0].regs.intervals = intervals;
    const StreamLog log =
        run(*bench.dut, bench.label, bench.rng, l, frames, {"none", 0, 0});
    dmvr::unit::expect_full_throughput(log, static_cast<unsigned>(frames[0].beats.size()),
                                       kLatency);
  }
}

// The sink stops for a long time while the source keeps sending: the unit fills to its
// capacity, refuses input, and after the stall delivers every beat once, in order.
TEST_P(ClassifyPoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<ClassifyPorts> bench(kUnit, point);
  const std::vector<Frame> frames = random_frames(bench.rng, l, 1, 400);
  const std::size_t loading = frames[0].reload.size();
  const StreamLog log =
      run(*bench.dut, bench.label, bench.rng, l, frames, {"busy", 0, 20},
          dmvr::sim::stall_sink(loading + 20, loading + 80));
  EXPECT_EQ(log.max_inside, kCapacity);
  EXPECT_GE(log.in_stalls, 50u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, ClassifyPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
