// Unit test: hdl/raycast/dmvr_ray_caster.sv against dmvr::cast_ray() and
// dmvr::sample_position() (cpp_model/src/fixed/ray_caster.cpp): whole frames, every sample beat
// compared in raster order (the model's positions for k = k_first .. k_first + count - 1 with
// first/last, or the empty beat of a ray that misses), with random sink stalls, and with stop
// pulses injected at random edges for the ray of the presented beat (and for other rays, which
// must be ignored); the expected stream then follows the module header's rules: a stop makes
// the beat after the presented one the ray's last. Space leaping: frames with sub-cubes of
// random size, a random occupancy map answered as dmvr_occupancy_map does (a registered read
// of map_addr_o), in table and interval mode; the beats are the samples docs/interfaces.md §11's
// rule does not leap (dmvr::SubcubeGrid::entry gives the map's entries), each with the count
// leaped before it (a stopped ray's last beat may come anywhere along the samples the rule
// would leap, with that count). Frames: real scenes (make_frame_registers at
// small camera sizes) and random registers (tiny and large steps, zero step components,
// axis-aligned rays, origins on the box faces and edges, rays that miss, 1x1 and odd sizes, the
// largest volume and coordinates). Default and narrow configurations, 8 ray slots (rays in
// flight interleaved: each beat checked against the ray in its slot, pulses also for rays in
// other slots), gangs and bursts (RAY_GANG, RAY_BURST: no ray issues while a ray of an earlier
// gang is unfinished; without leaping, a slot's run of beats ends after RAY_BURST beats, or
// earlier only at its ray's last beat, and lasts longer only while no other ray in flight
// could issue) and the Yosys xc7 netlist of 8 slots (which also runs with RAY_SLOTS 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "caster_models.h"
#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/ray_caster.h"
#include "dmvr/fixed/space_leap.h"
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

// The widths of one point: its formats, RayBits, RaySlots and LeapBits.
struct Layout {
  Layout(const Formats& f, unsigned ray_bits, unsigned ray_slots, unsigned leap_bits = 8)
      : ray_bits(ray_bits), slots(ray_slots), leap_bits(leap_bits),
        slot_bits(static_cast<unsigned>(std::countr_zero(ray_slots))),
        F(static_cast<unsigned>(f.pos_frac)),
        P(static_cast<unsigned>(f.pos_int + f.pos_frac)),
        PX(static_cast<unsigned>(f.dim_bits + f.pos_frac)),
        NB(static_cast<unsigned>(f.dim_bits + 1)),
        DW(static_cast<unsigned>(f.dir_frac + 3)),
        SSW(static_cast<unsigned>(f.pos_frac + 5)) {}
  unsigned ray_bits, slots, leap_bits, slot_bits, F, P, PX, NB, DW, SSW;
  unsigned smp_width() const { return 3 * PX + 3 + ray_bits + leap_bits; }
  unsigned pixel_bits() const { return ray_bits - slot_bits; }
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
  std::int64_t leaped = 0;  // samples leaped before it
  bool operator==(const Beat& o) const {
    // An empty beat's position is don't care.
    return first == o.first && last == o.last && empty == o.empty && ray == o.ray &&
           leaped == o.leaped && (empty || pos == o.pos);
  }
};

std::string format(const Beat& b) {
  std::ostringstream os;
  os << "{pos (" << b.pos[0] << ", " << b.pos[1] << ", " << b.pos[2] << "), first " << b.first
     << ", last " << b.last << ", empty " << b.empty << ", ray " << b.ray << ", leaped "
     << b.leaped << "}";
  return os.str();
}

// ray_slots_i, ray_gang_i and ray_burst_i in a frame.
struct Issue {
  unsigned slots = 1, gang = 0, burst = 1;
};

// Space leaping in a frame: subcube_log2_i (0: off), intervals_i, and the occupancy map by
// entry (1 = empty), as the caster's map port reads it.
struct Leap {
  int log2 = 0;
  bool intervals = false;
  std::vector<std::uint8_t> empty;
};
constexpr unsigned kMapAddrBits = 12;  // the caster's default MapAddrBits

class CasterPorts {
 public:
  virtual ~CasterPorts() = default;
  virtual void frame(const FrameRegisters& r, const Layout& l, const Issue& issue,
                     const Leap& leap) = 0;
  virtual void seed_write(bool we, std::uint64_t addr, std::uint64_t data) = 0;
  virtual void drive(bool start, bool ready, bool stop, unsigned stop_ray, bool map_empty) = 0;
  virtual std::uint64_t map_addr() = 0;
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
  void frame(const FrameRegisters& r, const Layout& l, const Issue& issue,
             const Leap& leap) override {
    sim_->subcube_log2_i = static_cast<std::uint8_t>(leap.log2);
    sim_->intervals_i = leap.intervals;
    sim_->ray_slots_i =
        static_cast<std::remove_reference_t<decltype(sim_->ray_slots_i)>>(issue.slots);
    sim_->ray_gang_i = static_cast<std::remove_reference_t<decltype(sim_->ray_gang_i)>>(issue.gang);
    sim_->ray_burst_i = static_cast<std::uint8_t>(issue.burst);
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
  void drive(bool start, bool ready, bool stop, unsigned stop_ray, bool map_empty) override {
    sim_->start_i = start;
    sim_->smp_ready_i = ready;
    sim_->stop_i = stop;
    sim_->stop_ray_i = static_cast<std::remove_reference_t<decltype(sim_->stop_ray_i)>>(stop_ray);
    sim_->map_empty_i = map_empty;
    sim_.eval();
  }
  std::uint64_t map_addr() override { return sim_->map_addr_o; }
  bool valid() override { return sim_->smp_valid_o; }
  Beat data(const Layout& l) override {
    const Bits b = from_port(sim_->smp_data_o, l.smp_width());
    Beat beat;
    for (unsigned a = 0; a < 3; ++a) beat.pos[a] = static_cast<std::int64_t>(b.get(a * l.PX, l.PX));
    const unsigned c = 3 * l.PX;
    beat.first = b.get(c, 1);
    beat.last = b.get(c + 1, 1);
    beat.empty = b.get(c + 2, 1);
    beat.ray = static_cast<unsigned>(b.get(c + 3, l.ray_bits));
    beat.leaped = static_cast<std::int64_t>(b.get(c + 3 + l.ray_bits, l.leap_bits));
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
  unsigned ray_bits, slots, leap_bits;  // RayBits, RaySlots, LeapBits
  unsigned frames;  // random frames per run
  std::unique_ptr<CasterPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_CASTER_POINT(config, cls) \
  {"rtl_" #config, #config, 8, 1, 8, 400, &make<cls>,              \
   &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_CASTER_MODELS(DMVR_CASTER_POINT)
    {"rtl_default_slots8", "default", DMVR_CASTER_SLOTS_RAY_BITS, 8,
     DMVR_CASTER_SLOTS_LEAP_BITS, 400,
     &make<Vdmvr_ray_caster_slots>,
     &dmvr::sim::package_formats<Vdmvr_ray_caster_slots_dmvr_fixed_pkg>},
#ifdef DMVR_NETLIST
    {"netlist_xc7_slots8", "default", DMVR_CASTER_SLOTS_RAY_BITS, 8,
     DMVR_CASTER_SLOTS_LEAP_BITS, 12,
     &make<Vdmvr_ray_caster_slots_netlist>,
     &dmvr::sim::package_formats<Vdmvr_ray_caster_default_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_CASTER_POINT

// ---- The expected stream, with the stop and leaping rules ----

// Every ray's expected beats, with up to `slots` rays in flight: a taken beat belongs to the ray
// in its slot (the low slot_bits of `ray`), or is the first beat of a ray not started yet (the
// earliest whose pixel bits match; with one slot, the next in raster order). With gangs, no ray
// may issue while a ray of an earlier gang is unfinished. With check_bursts (a frame without
// leaping, so that every ray in flight can issue), a slot's run of beats may end before `burst`
// beats only with its ray's last beat, and may go on after them only while no other ray in
// flight could issue. With leaping, a ray's next beat is the first sample from k on that the
// rule does not leap (at most 2^LeapBits - 1 leaped in a row, never k_last).
class Expectation {
 public:
  Expectation(const FrameRegisters& regs, const Layout& l, unsigned slots, const Leap& leap = {},
              unsigned gang = 0, unsigned burst = 1, bool check_bursts = false)
      : l_(l), slots_(slots), gang_(gang), burst_(std::max(burst, 1u)),
        check_bursts_(check_bursts), leap_(leap), in_slot_(slots) {
    if (leap_.log2 != 0) grid_ = dmvr::subcube_grid(regs.vol_dim, leap_.log2);
    for (int py = 0; py < regs.height; ++py) {
      for (int px = 0; px < regs.width; ++px) {
        const dmvr::FixedRay r = dmvr::cast_ray(regs, px, py);
        RayState st;
        st.k = r.k_first;
        rays_.push_back(r);
        state_.push_back(st);
      }
    }
  }
  bool done() const { return finished_ == rays_.size(); }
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
  std::uint64_t leaped() const { return leaped_; }

  // The ray a presented beat belongs to, and what it should be; "" if it is as expected, else
  // the complaint.
  std::string check(const Beat& b, std::size_t& ray) const {
    const unsigned slot = b.ray & (l_.slots - 1);
    if (slot >= slots_) return "slot " + std::to_string(slot) + " is not in use";
    if (in_slot_[slot]) {
      ray = *in_slot_[slot];
    } else {
      const std::uint64_t mask = (std::uint64_t{1} << l_.pixel_bits()) - 1;
      ray = next_;
      while (ray < rays_.size() && (state_[ray].started || (ray & mask) != b.ray >> l_.slot_bits))
        ++ray;
      if (ray == rays_.size() || (slots_ == 1 && ray != next_)) {
        return "a first beat of no ray waiting to start";
      }
    }
    if (gang_ != 0 && first_unfinished_ < ray / gang_ * gang_) {
      return "ray " + std::to_string(ray) + " issues while ray " +
             std::to_string(first_unfinished_) + " of an earlier gang of " +
             std::to_string(gang_) + " is unfinished";
    }
    if (check_bursts_ && burst_ > 1 && last_slot_) {
      const bool other_can_issue = std::any_of(
          in_slot_.begin(), in_slot_.end(), [&](const std::optional<std::size_t>& r) {
            return r && state_[*r].slot != *last_slot_;
          });
      if (slot == *last_slot_ && run_ >= burst_ && other_can_issue) {
        return "slot " + std::to_string(slot) + " issues beat " + std::to_string(run_ + 1) +
               " in a row (bursts of " + std::to_string(burst_) +
               ") while another ray in flight could issue";
      }
      if (slot != *last_slot_ && run_ < burst_ && !last_was_last_) {
        return "slot " + std::to_string(*last_slot_) + "'s burst ends after " +
               std::to_string(run_) + " of " + std::to_string(burst_) + " beats";
      }
    }
    const Beat want = expected(ray, slot, b.leaped);
    if (b == want) return "";
    return "expected " + format(want);
  }
  // The beat of `ray` was taken (check() said so).
  void taken(std::size_t ray, unsigned slot, const Beat& b) {
    RayState& st = state_[ray];
    const bool last = expected(ray, slot, b.leaped).last;
    run_ = last_slot_ == slot ? run_ + 1 : 1;
    last_slot_ = slot;
    last_was_last_ = last;
    leaped_ += static_cast<std::uint64_t>(b.leaped);
    if (!st.started) {
      st.started = true;
      st.slot = slot;
      in_slot_[slot] = ray;
      while (next_ < rays_.size() && state_[next_].started) ++next_;
    }
    st.first = false;
    if (last) {
      in_slot_[slot].reset();
      st.finished = true;
      ++finished_;
      while (first_unfinished_ < rays_.size() && state_[first_unfinished_].finished) {
        ++first_unfinished_;
      }
      return;
    }
    st.k += b.leaped + 1;
    if (st.pend_stop) st.stopped = true;
    st.pend_stop = false;
  }
  // A stop for a ray in flight whose last beat is not taken. held: its beat is presented and
  // not taken, the stop applies after that beat; else to its next beat.
  void stop(std::size_t ray, bool held) {
    RayState& st = state_[ray];
    if (held) {
      st.pend_stop = true;
    } else {
      st.stopped = true;
    }
  }
  // The `ray` field of a started ray.
  unsigned id(std::size_t ray) const {
    const std::uint64_t mask = (std::uint64_t{1} << l_.pixel_bits()) - 1;
    return static_cast<unsigned>(((ray & mask) << l_.slot_bits) | state_[ray].slot);
  }
  // Rays in flight that have begun and whose last beat is not taken (not `except`).
  std::vector<std::size_t> in_flight(std::size_t except) const {
    std::vector<std::size_t> out;
    for (const auto& r : in_slot_) {
      if (r && *r != except && rays_[*r].count != 0) out.push_back(*r);
    }
    return out;
  }
  // A `ray` field that names no ray in a slot (a finished ray's, whose pixel bits no ray in a
  // slot or waiting for one shares), if there is one.
  std::optional<unsigned> idle_id(Rng& rng) const {
    if (next_ == 0) return std::nullopt;
    const std::size_t ray = rng.below(static_cast<std::uint32_t>(next_));
    if (!state_[ray].finished) return std::nullopt;
    const std::uint64_t mask = (std::uint64_t{1} << l_.pixel_bits()) - 1;
    for (std::size_t w = next_; w < std::min(rays_.size(), next_ + 2 * l_.slots + 4); ++w) {
      if ((w & mask) == (ray & mask)) return std::nullopt;
    }
    for (const auto& r : in_slot_) {
      if (r && (*r & mask) == (ray & mask)) return std::nullopt;
    }
    return id(ray);
  }

 private:
  struct RayState {
    std::int64_t k = 0;  // the first sample after the ray's last beat
    bool first = true, stopped = false, pend_stop = false, started = false, finished = false;
    unsigned slot = 0;
  };
  // The map's entry of sample k's sub-cube.
  std::int64_t entry(const dmvr::FixedRay& r, std::int64_t k) const {
    const dmvr::Vec3i p = dmvr::sample_position(r, k);
    const unsigned sh = l_.F + static_cast<unsigned>(leap_.log2);
    return grid_.entry({p[0] >> sh, p[1] >> sh, p[2] >> sh});
  }
  // Whether the rule leaps sample k (not k_last) of ray r.
  bool leaps(const dmvr::FixedRay& r, std::int64_t k) const {
    const std::int64_t e = entry(r, k);
    if (leap_.empty.at(static_cast<std::size_t>(e)) == 0) return false;
    return !leap_.intervals || (k != r.k_first && entry(r, k - 1) == e);
  }
  // The ray's next beat without a stop: the samples leaped from st.k on.
  std::int64_t run_from(const dmvr::FixedRay& r, const RayState& st) const {
    const std::int64_t last = r.k_first + r.count - 1, cap = (std::int64_t{1} << l_.leap_bits) - 1;
    std::int64_t n = 0;
    if (leap_.log2 != 0)
      while (st.k + n < last && n < cap && leaps(r, st.k + n)) ++n;
    return n;
  }
  // A stopped ray's last beat may come after any part of that run, with its count (`leaped`,
  // the presented beat's, if it is one of those).
  Beat expected(std::size_t ray, unsigned slot, std::int64_t leaped) const {
    const RayState& st = state_[ray];
    const std::uint64_t mask = (std::uint64_t{1} << l_.pixel_bits()) - 1;
    Beat b;
    b.ray = static_cast<unsigned>(((ray & mask) << l_.slot_bits) | slot);
    const dmvr::FixedRay& r = rays_[ray];
    if (r.count == 0) {
      b.first = b.last = b.empty = true;
      return b;
    }
    const std::int64_t run = run_from(r, st);
    b.leaped = st.stopped && leaped >= 0 && leaped <= run ? leaped : run;
    const std::int64_t k = st.k + b.leaped;
    const dmvr::Vec3i p = dmvr::sample_position(r, k);
    for (int a = 0; a < 3; ++a) b.pos[a] = p[a];
    b.first = st.first;
    b.last = st.stopped || k == r.k_first + r.count - 1;
    return b;
  }
  Layout l_;
  unsigned slots_, gang_, burst_;
  bool check_bursts_;
  Leap leap_;
  dmvr::SubcubeGrid grid_;
  std::vector<dmvr::FixedRay> rays_;
  std::vector<RayState> state_;
  std::vector<std::optional<std::size_t>> in_slot_;  // the ray in each slot
  std::size_t next_ = 0;                             // the first ray not started
  std::size_t finished_ = 0;
  std::size_t first_unfinished_ = 0;
  std::uint64_t leaped_ = 0;  // by the beats taken
  // The slot of the last beat taken, the beats it took in a row, and whether that beat was
  // its ray's last.
  std::optional<unsigned> last_slot_;
  unsigned run_ = 0;
  bool last_was_last_ = false;
};

struct Traffic {
  unsigned stall_percent = 0;
  unsigned stop_percent = 0;   // per edge with a presented beat
  unsigned other_percent = 0;  // stops for other rays: in flight, or in no slot
};

struct FrameLog {
  std::uint64_t beats = 0, cycles = 0, bubbles = 0;  // bubbles: ready high, valid low, busy
  std::uint64_t leaped = 0;                          // samples leaped by the beats
};

void load_seed(CasterPorts& dut, const Formats& f) {
  const std::vector<std::int64_t> seed = dmvr::make_rsqrt_seed(f);
  for (std::size_t j = 0; j < seed.size(); ++j) {
    dut.seed_write(true, j, static_cast<std::uint64_t>(seed[j]));
    dut.drive(false, true, false, 0, false);
    dut.tick();
  }
  dut.seed_write(false, 0, 0);
}

// The slots a RAY_SLOTS value uses.
unsigned slots_used(unsigned ray_slots, const Layout& l) {
  return std::clamp(ray_slots, 1u, l.slots);
}

// One frame through the dut (already reset, seed loaded) with `issue` and `leap` on its ports;
// every beat compared. The map port answers as dmvr_occupancy_map's registered read (without
// leaping, with noise the caster must ignore).
FrameLog run_frame(CasterPorts& dut, const std::string& label, Rng& rng, const FrameRegisters& regs,
                   const Layout& l, const Issue& issue, const Traffic& t, const Leap& leap = {}) {
  Expectation exp(regs, l, slots_used(issue.slots, l), leap, issue.gang, issue.burst,
                  t.other_percent == 0 && leap.log2 == 0);
  if (l.slots > 1 && exp.ray_count() > (std::size_t{1} << l.pixel_bits())) {
    dmvr::sim::fail(label, dut.cycle(), "frame too large for the ray field's pixel bits");
  }
  dmvr::sim::Watchdog watchdog(label, 5000);
  FrameLog log;
  dut.frame(regs, l, issue, leap);
  bool map_empty = false;  // the map's answer to the last cycle's map_addr_o
  const auto answer = [&] {
    const std::uint64_t addr = dut.map_addr();
    dut.tick();
    map_empty = leap.log2 != 0 ? leap.empty.at(addr) != 0 : rng.percent(50);
  };
  dut.drive(true, false, false, 0, map_empty);
  watchdog.cycle(dut.cycle(), true);
  answer();
  std::uint64_t matched = 0;
  const std::uint64_t start = dut.cycle();
  while (!exp.done() || dut.busy()) {
    const bool ready = !rng.percent(t.stall_percent);
    bool stop = false;
    unsigned stop_ray = 0;
    dut.drive(false, ready, false, 0, map_empty);
    const bool valid = dut.valid();
    Beat presented;
    std::size_t ray = 0;  // the presented beat's
    if (valid) {
      presented = dut.data(l);
      if (exp.done()) {
        dmvr::sim::fail(label, dut.cycle(), "beat after the frame: " + format(presented));
      }
      const std::string wrong = exp.check(presented, ray);
      if (!wrong.empty()) {
        dmvr::sim::fail(label, dut.cycle(), "beat " + std::to_string(matched) + " = " +
                                                format(presented) + ": " + wrong);
      }
    }
    // A stop, decided against the presented beat: for its ray, for another ray in flight (its
    // next beat), or for a ray in no slot (ignored).
    std::optional<std::size_t> stop_for;
    bool stop_held = false;
    if (valid) {
      if (rng.percent(t.stop_percent)) {
        stop = true;
        stop_ray = presented.ray;
        if (!presented.last) stop_for = ray;
        stop_held = !ready;
      } else if (rng.percent(t.other_percent)) {
        const std::vector<std::size_t> flying = exp.in_flight(ray);
        std::optional<unsigned> id;
        if (!flying.empty() && rng.percent(50)) {
          stop_for = flying[rng.below(static_cast<std::uint32_t>(flying.size()))];
          id = exp.id(*stop_for);
        } else {
          id = exp.idle_id(rng);
        }
        stop = id.has_value();
        stop_ray = id.value_or(0);
      }
    }
    dut.drive(false, ready, stop, stop_ray, map_empty);
    bool moved = false;
    if (valid && ready) {
      exp.taken(ray, presented.ray & (l.slots - 1), presented);
      ++matched;
      moved = true;
    }
    // The stop applies to the beat after the presented one.
    if (stop_for) exp.stop(*stop_for, stop_held && *stop_for == ray);
    if (ready && !valid && dut.busy()) ++log.bubbles;
    watchdog.cycle(dut.cycle(), moved);
    answer();
  }
  log.beats = matched;
  log.cycles = dut.cycle() - start;
  log.leaped = exp.leaped();
  check_port(label, dut.cycle(), "rays_o", dut.rays(), exp.ray_count());
  // Idle after the frame: no beats.
  for (int i = 0; i < 4; ++i) {
    dut.drive(false, true, false, 0, map_empty);
    check_port(label, dut.cycle(), "smp_valid_o (after the frame)", dut.valid(), false);
    answer();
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
  const Layout l(f, 1, 1);  // the formats' widths only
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

// Leaping with sub-cubes of 2^log2 (the smallest size from there whose grid fits the map's
// entries), interval or table mode, and a map with about `empty_percent` of its entries empty.
Leap make_leap(Rng& rng, const FrameRegisters& r, int log2, unsigned empty_percent) {
  Leap leap;
  leap.log2 = log2;
  while (dmvr::subcube_grid(r.vol_dim, leap.log2).entry_bits() > static_cast<int>(kMapAddrBits))
    ++leap.log2;
  leap.intervals = rng.percent(50);
  leap.empty.resize(std::size_t{1} << kMapAddrBits);
  for (auto& e : leap.empty) e = rng.percent(empty_percent);
  return leap;
}

Leap random_leap(Rng& rng, const FrameRegisters& r) {
  if (rng.percent(40)) return {};
  const unsigned empty[] = {0, 30, 70, 90, 100};
  return make_leap(rng, r, static_cast<int>(1 + rng.below(static_cast<std::uint32_t>(
                               r.formats.dim_bits))),
                   empty[rng.below(5)]);
}

std::uint64_t frame_samples(const FrameRegisters& r) {
  return Expectation(r, Layout(r.formats, 1, 1), 1).total_samples();
}

class CasterPoint : public ::testing::TestWithParam<Point> {};

TEST_P(CasterPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

struct CasterSetup {
  Formats f;
  Layout l;
  Bench<CasterPorts> bench;
  explicit CasterSetup(const Point& point)
      : f(dmvr::load_formats(dmvr::config_file(point.config))),
        l(f, point.ray_bits, point.slots, point.leap_bits),
        bench(kUnit, point) {
    bench.dut->seed_write(false, 0, 0);
    bench.dut->drive(false, true, false, 0, false);
    bench.dut->reset();
    load_seed(*bench.dut, f);
  }
};

// Random frames, plain, with stalls, with stops; most with leaping; with slots, RAY_SLOTS from
// 0 (one slot) to more than RaySlots (all of them).
TEST_P(CasterPoint, RandomFrames) {
  const Point& point = GetParam();
  CasterSetup s(point);
  std::uint64_t beats = 0;
  unsigned frames = 0;
  std::uint64_t rays = 0, hits = 0, leaped = 0;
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
      case 2: t = {30, 3, 3}; break;
      default: t = {0, 1, 5}; break;
    }
    Issue issue{point.slots};
    if (point.slots > 1 && i % 3 != 0) {
      issue.slots = s.bench.rng.below(point.slots + 3);
      issue.gang = s.bench.rng.percent(50) ? 0 : s.bench.rng.below(point.slots + 1);
      issue.burst = s.bench.rng.percent(50) ? s.bench.rng.below(2) : s.bench.rng.below(10);
    }
    const FrameLog log = run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, s.l, issue, t,
                                   random_leap(s.bench.rng, r));
    beats += log.beats;
    leaped += log.leaped;
    ++frames;
    const Expectation e(r, s.l, 1);
    rays += e.ray_count();
    hits += e.hits();
  }
  std::cout << "[dmvr] " << s.bench.label << ": " << frames << " frames, " << rays
            << " rays (" << hits << " hit the box), " << beats << " beats compared, " << leaped
            << " samples leaped\n";
  EXPECT_GE(frames, point.frames / 2);
  // (The netlist's dozen frames may all miss the box: its Scenes run leaps.)
  if (point.frames >= 100) EXPECT_GT(leaped, 0u);
}

// Real scenes at small sizes: plain at full rate (throughput), then with stalls and stops, then
// leaping with sub-cubes of 2 and 16 over a map 70 % empty, at full rate and with stops.
TEST_P(CasterPoint, Scenes) {
  const Point& point = GetParam();
  CasterSetup s(point);
  const bool netlist = std::string(point.name).rfind("netlist", 0) == 0;
  const int size = netlist ? 8 : 32;
  for (const char* file : {"volume_neghip_persp.json", "volume_headmr_parallel.json",
                           "default.json"}) {
    const FrameRegisters r = scene_regs(file, s.f, size, size - 3);
    const FrameLog plain =
        run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, s.l, {point.slots}, Traffic{});
    std::cout << "[dmvr] " << s.bench.label << " " << file << " " << r.width << "x" << r.height
              << ": " << plain.beats << " beats in " << plain.cycles << " cycles ("
              << static_cast<double>(plain.beats) / static_cast<double>(plain.cycles)
              << " samples/clock, " << plain.bubbles << " set-up bubbles)\n";
    Traffic t;
    t.stall_percent = 20;
    t.stop_percent = 2;
    t.other_percent = 2;
    run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, s.l, {point.slots}, t);
    for (int log2 : {1, 4}) {
      const Leap leap = make_leap(s.bench.rng, r, log2, 70);
      const FrameLog leaping = run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, s.l,
                                         {point.slots}, Traffic{}, leap);
      std::cout << "[dmvr] " << s.bench.label << " " << file << " sub-cubes of "
                << (1 << leap.log2) << (leap.intervals ? ", intervals" : ", table") << ": "
                << leaping.beats << " beats and " << leaping.leaped << " leaped in "
                << leaping.cycles << " cycles\n";
      EXPECT_EQ(leaping.beats + leaping.leaped, plain.beats) << file;
      run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, s.l, {point.slots}, t, leap);
    }
    if (point.slots > 1) {  // in gangs of half the slots, bursts of 4, with stalls and stops
      const Issue gangs{point.slots, point.slots / 2, 4};
      t.other_percent = 0;
      run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, s.l, gangs, Traffic{});
      run_frame(*s.bench.dut, s.bench.label, s.bench.rng, r, s.l, gangs, t);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, CasterPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
