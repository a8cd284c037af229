// Unit test: hdl/raycast/dmvr_ray_caster.sv against dmvr::cast_ray() and
// dmvr::sample_position() (cpp_model/src/fixed/ray_caster.cpp): whole frames, every sample beat
// compared in raster order (the model's positions for k = k_first .. k_first + count - 1 with
// first/last, or the empty beat of a ray that misses), with random sink stalls, and with stop
// and skip pulses injected at random edges for the ray of the presented beat (and for other
// rays, which must be ignored); the expected stream then follows the module header's rules:
// a stop makes the beat after the presented one the ray's last; a skip of m moves the beat after
// the presented one from k to min(k + m, k_last). Frames: real scenes (make_frame_registers at
// small camera sizes) and random registers (tiny and large steps, zero step components,
// axis-aligned rays, origins on the box faces and edges, rays that miss, 1x1 and odd sizes, the
// largest volume and coordinates). Default and narrow configurations and the Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iostream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "caster_models.h"
#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/ray_caster.h"
#include "dmvr/formats.h"
#include "dmvr/formats_io.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "unit_test.h"

namespace {

using dmvr::Formats;
using dmvr::FrameRegisters;
using dmvr::sim::check_port;
using dmvr::sim::Rng;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_ray_caster";
constexpr unsigned kRayBits = 8;

// A beat of any width as 32-bit words.
struct Bits {
  std::vector<std::uint32_t> w;
  explicit Bits(unsigned width) : w((width + 31) / 32, 0) {}
  void put(unsigned pos, unsigned n, std::uint64_t v) {
    for (unsigned i = 0; i < n; ++i) {
      const unsigned b = pos + i;
      if ((v >> i) & 1) w[b / 32] |= 1u << (b % 32); else w[b / 32] &= ~(1u << (b % 32));
    }
  }
  std::uint64_t get(unsigned pos, unsigned n) const {
    std::uint64_t v = 0;
    for (unsigned i = 0; i < n; ++i) {
      const unsigned b = pos + i;
      v |= std::uint64_t{(w[b / 32] >> (b % 32)) & 1u} << i;
    }
    return v;
  }
};

template <class Port>
void to_port(Port& port, const Bits& bits, unsigned width) {
  if constexpr (std::is_integral_v<Port>) {
    port = static_cast<Port>(bits.get(0, width));
  } else {
    for (std::size_t i = 0; i < bits.w.size(); ++i) port.at(i) = bits.w[i];
  }
}
template <class Port>
Bits from_port(const Port& port, unsigned width) {
  Bits bits(width);
  if constexpr (std::is_integral_v<Port>) {
    bits.put(0, width, static_cast<std::uint64_t>(port));
  } else {
    for (std::size_t i = 0; i < bits.w.size(); ++i) bits.w[i] = port.at(i);
  }
  return bits;
}

struct Layout {
  explicit Layout(const Formats& f)
      : F(static_cast<unsigned>(f.pos_frac)),
        P(static_cast<unsigned>(f.pos_int + f.pos_frac)),
        PX(static_cast<unsigned>(f.dim_bits + f.pos_frac)),
        NB(static_cast<unsigned>(f.dim_bits + 1)),
        DW(static_cast<unsigned>(f.dir_frac + 3)),
        SSW(static_cast<unsigned>(f.pos_frac + 5)) {}
  unsigned F, P, PX, NB, DW, SSW;
  unsigned smp_width() const { return 3 * PX + 3 + kRayBits; }
};

Bits vec_bits(const dmvr::Vec3i& v, unsigned n) {
  Bits b(3 * n);
  for (unsigned a = 0; a < 3; ++a) b.put(a * n, n, static_cast<std::uint64_t>(v[a]));
  return b;
}

struct Beat {
  std::array<std::int64_t, 3> pos{};
  bool first = false, last = false, empty = false;
  unsigned ray = 0;
  bool operator==(const Beat& o) const {
    // An empty beat's position is don't care.
    return first == o.first && last == o.last && empty == o.empty && ray == o.ray &&
           (empty || pos == o.pos);
  }
};

std::string format(const Beat& b) {
  std::ostringstream os;
  os << "{pos (" << b.pos[0] << ", " << b.pos[1] << ", " << b.pos[2] << "), first " << b.first
     << ", last " << b.last << ", empty " << b.empty << ", ray " << b.ray << "}";
  return os.str();
}

class CasterPorts {
 public:
  virtual ~CasterPorts() = default;
  virtual void frame(const FrameRegisters& r, const Layout& l) = 0;
  virtual void seed_write(bool we, std::uint64_t addr, std::uint64_t data) = 0;
  virtual void drive(bool start, bool ready, bool stop, unsigned stop_ray, bool skip,
                     unsigned skip_ray, std::uint64_t skip_count) = 0;
  virtual bool valid() = 0;
  virtual Beat data(const Layout& l) = 0;
  virtual bool busy() = 0;
  virtual std::uint32_t rays() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class CasterDut final : public CasterPorts {
 public:
  CasterDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void frame(const FrameRegisters& r, const Layout& l) override {
    sim_->width_i = static_cast<std::uint16_t>(r.width);
    sim_->height_i = static_cast<std::uint16_t>(r.height);
    to_port(sim_->vol_dim_i, vec_bits(r.vol_dim, l.NB), 3 * l.NB);
    to_port(sim_->org_00_i, vec_bits(r.org_00, l.P), 3 * l.P);
    to_port(sim_->org_du_i, vec_bits(r.org_du, l.P), 3 * l.P);
    to_port(sim_->org_dv_i, vec_bits(r.org_dv, l.P), 3 * l.P);
    to_port(sim_->dir_00_i, vec_bits(r.dir_00, l.DW), 3 * l.DW);
    to_port(sim_->dir_du_i, vec_bits(r.dir_du, l.DW), 3 * l.DW);
    to_port(sim_->dir_dv_i, vec_bits(r.dir_dv, l.DW), 3 * l.DW);
    to_port(sim_->step_scale_i, vec_bits(r.step_scale, l.SSW), 3 * l.SSW);
    sim_.eval();
  }
  void seed_write(bool we, std::uint64_t addr, std::uint64_t data) override {
    sim_->seed_we_i = we;
    sim_->seed_addr_i = static_cast<std::remove_reference_t<decltype(sim_->seed_addr_i)>>(addr);
    sim_->seed_data_i = static_cast<std::remove_reference_t<decltype(sim_->seed_data_i)>>(data);
    sim_.eval();
  }
  void drive(bool start, bool ready, bool stop, unsigned stop_ray, bool skip, unsigned skip_ray,
             std::uint64_t skip_count) override {
    sim_->start_i = start;
    sim_->smp_ready_i = ready;
    sim_->stop_i = stop;
    sim_->stop_ray_i = static_cast<std::uint8_t>(stop_ray);
    sim_->skip_valid_i = skip;
    sim_->skip_ray_i = static_cast<std::uint8_t>(skip_ray);
    sim_->skip_count_i =
        static_cast<std::remove_reference_t<decltype(sim_->skip_count_i)>>(skip_count);
    sim_.eval();
  }
  bool valid() override { return sim_->smp_valid_o; }
  Beat data(const Layout& l) override {
    const Bits b = from_port(sim_->smp_data_o, l.smp_width());
    Beat beat;
    for (unsigned a = 0; a < 3; ++a) beat.pos[a] = static_cast<std::int64_t>(b.get(a * l.PX, l.PX));
    const unsigned c = 3 * l.PX;
    beat.first = b.get(c, 1);
    beat.last = b.get(c + 1, 1);
    beat.empty = b.get(c + 2, 1);
    beat.ray = static_cast<unsigned>(b.get(c + 3, kRayBits));
    return beat;
  }
  bool busy() override { return sim_->busy_o; }
  std::uint32_t rays() override { return sim_->rays_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<CasterPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<CasterDut<V>>(name, seed);
}

struct Point {
  const char* name;
  const char* config;
  unsigned frames;  // random frames per run
  std::unique_ptr<CasterPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_CASTER_POINT(config, cls) \
  {"rtl_" #config, #config, 400, &make<cls>, &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_CASTER_MODELS(DMVR_CASTER_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_default", "default", 12, &make<Vdmvr_ray_caster_netlist>,
     &dmvr::sim::package_formats<Vdmvr_ray_caster_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_CASTER_POINT

// ---- The expected stream, with the stop/skip rules ----
class Expectation {
 public:
  explicit Expectation(const FrameRegisters& regs) {
    for (int py = 0; py < regs.height; ++py)
      for (int px = 0; px < regs.width; ++px) rays_.push_back(dmvr::cast_ray(regs, px, py));
    start_ray();
  }
  bool done() const { return cur_ >= rays_.size(); }
  std::size_t ray_count() const { return rays_.size(); }
  std::uint64_t hits() const {
    std::uint64_t n = 0;
    for (const auto& r : rays_) n += r.count ? 1 : 0;
    return n;
  }
  std::uint64_t total_samples() const {
    std::uint64_t n = 0;
    for (const auto& r : rays_) n += r.count ? static_cast<std::uint64_t>(r.count) : 1;
    return n;
  }
  Beat next() const {
    Beat b;
    const dmvr::FixedRay& r = rays_[cur_];
    b.ray = static_cast<unsigned>(cur_ & ((1u << kRayBits) - 1));
    if (r.count == 0) {
      b.first = b.last = b.empty = true;
      return b;
    }
    const dmvr::Vec3i p = dmvr::sample_position(r, k_);
    for (int a = 0; a < 3; ++a) b.pos[a] = p[a];
    b.first = first_;
    b.last = k_ == end_;
    return b;
  }
  // The beat next() described was observed.
  void observed() {
    const Beat b = next();
    if (b.last) {
      ++cur_;
      if (!done()) start_ray();
      return;
    }
    ++k_;
    first_ = false;
    if (pend_skip_ != 0 && !stopped_) k_ = std::min(k_ + pend_skip_, end_);
    if (pend_stop_ && !stopped_) {
      end_ = k_;
      stopped_ = true;
    }
    pend_skip_ = 0;
    pend_stop_ = false;
  }
  // A pulse for the current ray, whose beat `held` (presented and not taken) or just taken is
  // not its last. held: it applies after that beat; else: to the next beat.
  void skip(std::int64_t m, bool held) {
    if (held) {
      if (!pend_stop_ && !stopped_) pend_skip_ += m;
    } else if (!stopped_) {
      k_ = std::min(k_ + m, end_);
    }
  }
  void stop(bool held) {
    if (held) {
      pend_stop_ = true;
    } else if (!stopped_) {
      end_ = k_;
      stopped_ = true;
    }
  }
  unsigned current_ray_bits() const {
    return static_cast<unsigned>(cur_ & ((1u << kRayBits) - 1));
  }

 private:
  void start_ray() {
    const dmvr::FixedRay& r = rays_[cur_];
    k_ = r.k_first;
    end_ = r.k_first + (r.count ? r.count - 1 : 0);
    first_ = true;
    stopped_ = pend_stop_ = false;
    pend_skip_ = 0;
  }
  std::vector<dmvr::FixedRay> rays_;
  std::size_t cur_ = 0;
  std::int64_t k_ = 0, end_ = 0, pend_skip_ = 0;
  bool first_ = true, stopped_ = false, pend_stop_ = false;
};

struct Traffic {
  unsigned stall_percent = 0;
  unsigned stop_percent = 0;   // per edge with a presented beat
  unsigned skip_percent = 0;
  unsigned other_percent = 0;  // pulses for other rays
};

struct FrameLog {
  std::uint64_t beats = 0, cycles = 0, bubbles = 0;  // bubbles: ready high, valid low, busy
};

void load_seed(CasterPorts& dut, const Formats& f) {
  const std::vector<std::int64_t> seed = dmvr::make_rsqrt_seed(f);
  for (std::size_t j = 0; j < seed.size(); ++j) {
    dut.seed_write(true, j, static_cast<std::uint64_t>(seed[j]));
    dut.drive(false, true, false, 0, false, 0, 0);
    dut.tick();
  }
  dut.seed_write(false, 0, 0);
}

// One frame through the dut (already reset, seed loaded); every beat compared.
FrameLog run_frame(CasterPorts& dut, const std::string& label, Rng& rng, const FrameRegisters& regs,
                   const Traffic& t) {
  const Layout l(regs.formats);
  Expectation exp(regs);
  dmvr::sim::Watchdog watchdog(label, 5000);
  FrameLog log;
  dut.frame(regs, l);
  dut.drive(true, false, false, 0, false, 0, 0);
  watchdog.cycle(dut.cycle(), true);
  dut.tick();
  std::uint64_t matched = 0;
  const std::uint64_t start = dut.cycle();
  const std::int64_t max_count = std::int64_t{1} << l.P;
  while (!exp.done() || dut.busy()) {
    const bool ready = !rng.percent(t.stall_percent);
    bool stop = false, skip = false;
    unsigned stop_ray = 0, skip_ray = 0;
    std::uint64_t skip_count = 0;
    dut.drive(false, ready, false, 0, false, 0, 0);
    const bool valid = dut.valid();
    Beat presented;
    if (valid) presented = dut.data(l);
    // Pulses, decided against the presented beat.
    bool stop_for_cur = false, skip_for_cur = false;
    std::int64_t m = 0;
    if (valid) {
      if (rng.percent(t.stop_percent)) {
        stop = true;
        stop_ray = presented.ray;
        stop_for_cur = !presented.last;
      } else if (rng.percent(t.other_percent)) {
        stop = true;
        stop_ray = (presented.ray + 2 + rng.below((1u << kRayBits) - 3)) & ((1u << kRayBits) - 1);
      }
      if (rng.percent(t.skip_percent)) {
        skip = true;
        skip_ray = presented.ray;
        switch (rng.below(4)) {
          case 0: m = 0; break;
          case 1: m = 1; break;
          case 2: m = static_cast<std::int64_t>(rng.below(8)); break;
          default: m = static_cast<std::int64_t>(rng.bits(l.P)) % max_count; break;
        }
        if (rng.percent(5)) m = max_count - 1;
        skip_count = static_cast<std::uint64_t>(m);
        skip_for_cur = !presented.last && !presented.empty;
      } else if (rng.percent(t.other_percent)) {
        skip = true;
        skip_ray = (presented.ray + 2 + rng.below((1u << kRayBits) - 3)) & ((1u << kRayBits) - 1);
        skip_count = rng.bits(4);
      }
    }
    dut.drive(false, ready, stop, stop_ray, skip, skip_ray, skip_count);
    bool moved = false;
    if (valid && ready) {
      if (exp.done()) {
        dmvr::sim::fail(label, dut.cycle(), "beat after the frame: " + format(presented));
      }
      const Beat want = exp.next();
      if (!(presented == want)) {
        dmvr::sim::fail(label, dut.cycle(),
                        "beat " + std::to_string(matched) + " = " + format(presented) +
                            ", expected " + format(want));
      }
      exp.observed();
      ++matched;
      moved = true;
    }
    // The pulses apply to the beat after the presented one.
    const bool held = valid && !ready;
    if (skip_for_cur) exp.skip(m, held);
    if (stop_for_cur) exp.stop(held);
    if (ready && !valid && dut.busy()) ++log.bubbles;
    watchdog.cycle(dut.cycle(), moved);
    dut.tick();
  }
  log.beats = matched;
  log.cycles = dut.cycle() - start;
  check_port(label, dut.cycle(), "rays_o", dut.rays(), exp.ray_count());
  // Idle after the frame: no beats.
  for (int i = 0; i < 4; ++i) {
    dut.drive(false, true, false, 0, false, 0, 0);
    check_port(label, dut.cycle(), "smp_valid_o (after the frame)", dut.valid(), false);
    dut.tick();
  }
  return log;
}

// ---- Frames ----

std::int64_t srange(Rng& rng, std::int64_t lo, std::int64_t hi) {  // [lo, hi]
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<std::int64_t>(rng.next() % span);
}

FrameRegisters base_regs(const Formats& f) {
  FrameRegisters r;
  r.formats = f;
  r.rsqrt_seed = dmvr::make_rsqrt_seed(f);
  return r;
}

// Random registers within the formats: origin and direction of every pixel stay in s(P) and
// s(DW) (their extremes are at the corner pixels).
FrameRegisters random_regs(Rng& rng, const Formats& f) {
  const Layout l(f);
  FrameRegisters r = base_regs(f);
  const int sizes[] = {1, 1, 2, 3, 5, 7, 9, 12};
  r.width = sizes[rng.below(8)];
  r.height = sizes[rng.below(8)];
  if (rng.percent(10)) {
    r.width = static_cast<int>(1 + rng.below(40));
    r.height = 1;
  }
  const std::int64_t nmax = std::int64_t{1} << f.dim_bits;
  for (auto& n : r.vol_dim) {
    switch (rng.below(5)) {
      case 0: n = 1; break;
      case 1: n = 2; break;
      case 2: n = nmax; break;
      default: n = srange(rng, 1, std::min<std::int64_t>(nmax, 64)); break;
    }
  }
  const std::int64_t one = std::int64_t{1} << f.pos_frac;
  const std::int64_t omax = (std::int64_t{1} << (l.P - 1)) - 1;
  const std::int64_t dmax = (std::int64_t{1} << (l.DW - 1)) - 1;
  const int span = r.width + r.height;
  const unsigned kind = rng.below(8);
  const bool wide = rng.percent(20);  // a wide field of view (most rays miss)
  for (int a = 0; a < 3; ++a) {
    const std::int64_t lim = (r.vol_dim[a] - 1) * one;
    // Origin: near the box, on a face or edge, or far out (the largest coordinates).
    switch (kind == 7 ? 3 : rng.below(6)) {
      case 0: r.org_00[a] = 0; break;
      case 1: r.org_00[a] = lim; break;
      case 2: r.org_00[a] = srange(rng, 0, lim); break;
      case 3: r.org_00[a] = rng.percent(50) ? omax - one * span : -omax + one * span; break;
      default: r.org_00[a] = srange(rng, -lim - 4 * one, 2 * lim + 4 * one); break;
    }
    const std::int64_t od = rng.percent(30) ? 0 : srange(rng, -one, one);
    r.org_du[a] = od;
    r.org_dv[a] = rng.percent(30) ? 0 : srange(rng, -one, one);
    r.org_00[a] = std::clamp<std::int64_t>(r.org_00[a], -omax + 2 * one * span,
                                           omax - 2 * one * span);
    // Direction: every corner inside s(DW).
    const std::int64_t dd = dmax / (2 * span + 2) / (wide ? 1 : 64);
    r.dir_00[a] = srange(rng, -dmax / 2, dmax / 2);
    r.dir_du[a] = srange(rng, -dd, dd);
    r.dir_dv[a] = srange(rng, -dd, dd);
    const std::int64_t ssmax = (std::int64_t{1} << (f.pos_frac + 5)) - 1;
    switch (rng.below(8)) {
      case 0: r.step_scale[a] = ssmax; break;
      case 1: r.step_scale[a] = srange(rng, 0, 3); break;
      case 2: r.step_scale[a] = srange(rng, 0, ssmax); break;
      default: r.step_scale[a] = srange(rng, one / 4, 4 * one); break;
    }
  }
  // Mostly one STEP_SCALE for all axes (isotropic spacing), so that the aim below holds.
  if (rng.percent(75)) r.step_scale[1] = r.step_scale[2] = r.step_scale[0];
  // Mostly aimed at a random point of the box, so that most rays hit.
  if (rng.percent(75)) {
    std::array<std::int64_t, 3> v{};
    std::int64_t vmax = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t lim = (r.vol_dim[a] - 1) * one;
      v[a] = srange(rng, 0, lim) - r.org_00[a];
      vmax = std::max(vmax, v[a] < 0 ? -v[a] : v[a]);
    }
    if (vmax > 0) {
      for (int a = 0; a < 3; ++a) {
        r.dir_00[a] = static_cast<std::int64_t>(
            static_cast<__int128>(v[a]) * (dmax / 2) / vmax);
      }
    }
  }
  // Zero step components, axis-aligned rays, all-zero directions.
  const unsigned zero = rng.below(8);
  for (int a = 0; a < 3; ++a) {
    if ((zero == 1 && a == 0) || (zero == 2 && a != 1) || zero == 3 || (zero == 4 && a == 2)) {
      r.dir_00[a] = r.dir_du[a] = r.dir_dv[a] = 0;
    }
  }
  if (zero == 5) {  // the largest directions: a corner at -2^(U+2) exactly
    const int a = static_cast<int>(rng.below(3));
    r.dir_00[a] = -dmax - 1;
    r.dir_du[a] = r.dir_dv[a] = 0;
  }
  return r;
}

FrameRegisters scene_regs(const std::string& file, const Formats& f, int w, int h) {
  dmvr::Scene scene = dmvr::load_scene(std::string(DMVR_SOURCE_DIR) + "/assets/scenes/" + file);
  scene.camera.width = w;
  scene.camera.height = h;
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  return dmvr::make_frame_registers(scene, volume, dmvr::VoxelMapping{}, f);
}

std::uint64_t frame_samples(const FrameRegisters& r) { return Expectation(r).total_samples(); }

class CasterPoint : public ::testing::TestWithParam<Point> {};

TEST_P(CasterPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

struct CasterSetup {
  Formats f;
  Bench<CasterPorts> bench;
  explicit CasterSetup(const Point& point)
      : f(dmvr::load_formats(dmvr::config_file(point.config))), bench(kUnit, point) {
    bench.dut->seed_write(false, 0, 0);
    bench.dut->drive(false, true, false, 0, false, 0, 0);
    bench.dut->reset();
    load_seed(*bench.dut, f);
  }
};

// Random frames, plain, with stalls, with stops and skips.
TEST_P(CasterPoint, RandomFrames) {
  const Point& point = GetParam();
  CasterSetup s(point);
  std::uint64_t beats = 0;
  unsigned frames = 0;
  std::uint64_t rays = 0, hits = 0;
  for (unsigned i = 0; i < point.frames; ++i) {
    FrameRegisters r = random_regs(s.bench.rng, s.f);
    for (int tries = 0; frame_samples(r) > 40000 && tries < 50; ++tries) {
      r = random_regs(s.bench.rng, s.f);
    }
    if (frame_samples(r) > 40000) continue;
    Traffic t;
    switch (i % 4) {
      case 0: break;
      case 1: t.stall_percent = 40; break;
      case 2: t = {30, 3, 3, 3}; break;
      default: t = {0, 1, 5, 5}; break;
    }
    beats += run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, t).beats;
    ++frames;
    const Expectation e(r);
    rays += e.ray_count();
    hits += e.hits();
  }
  std::cout << "[dmvr] " << s.bench.label << ": " << frames << " frames, " << rays
            << " rays (" << hits << " hit the box), " << beats << " beats compared\n";
  EXPECT_GE(frames, point.frames / 2);
}

// Real scenes at small sizes: plain at full rate (throughput), then with stalls and pulses.
TEST_P(CasterPoint, Scenes) {
  const Point& point = GetParam();
  CasterSetup s(point);
  const bool netlist = std::string(point.name).rfind("netlist", 0) == 0;
  const int size = netlist ? 8 : 32;
  for (const char* file : {"volume_neghip_persp.json", "volume_headmr_parallel.json",
                           "default.json"}) {
    const FrameRegisters r = scene_regs(file, s.f, size, size - 3);
    const FrameLog plain = run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, Traffic{});
    std::cout << "[dmvr] " << s.bench.label << " " << file << " " << r.width << "x" << r.height
              << ": " << plain.beats << " beats in " << plain.cycles << " cycles ("
              << static_cast<double>(plain.beats) / static_cast<double>(plain.cycles)
              << " samples/clock, " << plain.bubbles << " set-up bubbles)\n";
    Traffic t;
    t.stall_percent = 20;
    t.stop_percent = 2;
    t.skip_percent = 2;
    t.other_percent = 2;
    run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, t);
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, CasterPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
