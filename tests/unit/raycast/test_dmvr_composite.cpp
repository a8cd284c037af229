// Unit test: hdl/raycast/dmvr_composite.sv against dmvr::composite(),
// dmvr::composite_pixel() and dmvr::mip_pixel() (cpp_model/src/fixed/composite.cpp) used as
// render_ray_fixed() uses them (cpp_model/src/fixed/pipeline.cpp): a transparent sample is not
// composited, the first composited sample with Acc >= ERT ends the ray, terminated = it was not
// the ray's last sample. Random rays (lengths 0 via `empty`, 1, short and long; colours and
// alphas from 0 to 1.0, opaque runs; terminated rays whose tail the caster cut short), frames
// of ERT values from 0 to 2^Q, random source idles and sink stalls, in the default and narrow
// configurations and on the Yosys xc7 netlist of 8 slots. Every pixel beat is
// scoreboarded; stop_o and discarded_o, samples_o, skipped_o are compared with the model at
// every cycle (stop_o and stop_ray_o one cycle after the terminating sample is taken, the
// counters counting the beats taken so far; every beat carries a random leaped count, which
// skipped_o adds for the composited ones only, a cycle later).
// MIP frames (one beat per ray, random tables, empty rays) alternate with compositing frames.
// With ray slots (RaySlots 8) the rays interleave beat by beat (each slot's in order), so every
// slot's Acc, Col and dropping state are exercised side by side.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <iostream>
#include <memory>
#include <ostream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "composite_models.h"
#include "dmvr/fixed/composite.h"
#include "dmvr/fixed/frame_registers.h"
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
#include "dmvr/harness/watchdog.h"
#include "unit_test.h"

namespace {

using dmvr::Formats;
using dmvr::sim::check_port;
using dmvr::sim::Rng;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_composite";
constexpr std::uint64_t kWatchdogCycles = 2000;
constexpr unsigned kLatency = 3;  // ending sample in -> pixel out
constexpr unsigned kRayBits = 8;   // the RTL's default RayBits
constexpr unsigned kLeapBits = 8;  // and LeapBits

// The unit's ports behind a class-independent face.
class CompositePorts {
 public:
  virtual ~CompositePorts() = default;
  virtual void drive(bool in_valid, std::uint64_t in_data, bool pixel_ready,
                     std::uint64_t ert, bool mip) = 0;
  virtual bool in_ready() = 0;
  virtual bool pixel_valid() = 0;
  virtual std::uint64_t pixel_data() = 0;
  virtual bool stop() = 0;
  virtual std::uint64_t stop_ray() = 0;
  virtual std::uint64_t discarded() = 0;
  virtual std::uint64_t samples() = 0;
  virtual std::uint64_t skipped() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class CompositeDut final : public CompositePorts {
 public:
  CompositeDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void drive(bool in_valid, std::uint64_t in_data, bool pixel_ready,
             std::uint64_t ert, bool mip) override {
    dmvr::sim::drive_in(sim_.dut(), in_valid, in_data);
    sim_->pixel_ready_i = pixel_ready;
    sim_->ert_i = static_cast<std::remove_reference_t<decltype(sim_->ert_i)>>(ert);
    sim_->mip_i = mip;
    sim_.eval();
  }
  bool in_ready() override { return sim_->in_ready_o; }
  bool pixel_valid() override { return sim_->pixel_valid_o; }
  std::uint64_t pixel_data() override { return sim_->pixel_data_o; }
  bool stop() override { return sim_->stop_o; }
  std::uint64_t stop_ray() override { return sim_->stop_ray_o; }
  std::uint64_t discarded() override { return sim_->discarded_o; }
  std::uint64_t samples() override { return sim_->samples_o; }
  std::uint64_t skipped() override { return sim_->skipped_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

// One verilated model: its configuration, the widths its package was built with.
struct Point {
  const char* name;
  const char* config;
  Formats (*built)();
  std::unique_ptr<CompositePorts> (*make)(const std::string& name, std::uint64_t seed);
  unsigned slots;  // RaySlots
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

template <class V>
std::unique_ptr<CompositePorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<CompositeDut<V>>(name, seed);
}

#define DMVR_COMPOSITE_POINT(config, cls) \
  {"rtl_" #config, #config, &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>, &make<cls>, 1},
const std::vector<Point> kPoints = {
    DMVR_COMPOSITE_MODELS(DMVR_COMPOSITE_POINT)
    {"rtl_default_slots8", "default",
     &dmvr::sim::package_formats<Vdmvr_composite_slots_dmvr_fixed_pkg>,
     &make<Vdmvr_composite_slots>, 8},
#ifdef DMVR_NETLIST
    // The netlist has no package: it is the default configuration's RTL.
    {"netlist_xc7_slots8", "default",
     &dmvr::sim::package_formats<Vdmvr_composite_default_dmvr_fixed_pkg>,
     &make<Vdmvr_composite_slots_netlist>, 8},
#endif
};
#undef DMVR_COMPOSITE_POINT

// ---- stimulus and reference ----

// One input beat and what the model says the unit does with it.
struct Beat {
  std::uint64_t data = 0;
  bool terminates = false;  // reaches ERT before the ray's last sample: stop_o next cycle
  bool dropped = false;     // after the terminating sample: taken, dropped, counted
  bool composited = false;  // counted by samples_o
  std::uint64_t leaped = 0; // its ctl leaped field, which skipped_o adds if composited
  std::uint64_t ray = 0;    // its ctl ray field
  bool ends = false;        // its ray's pixel follows it: `pixel` (rgb, terminated, ray)
  std::uint64_t pixel = 0;
};

struct Ray {
  std::vector<Beat> beats;
  std::uint64_t pixel = 0;  // rgb | terminated << 24
  bool terminated = false;
  // Marks the beat after which the pixel comes: the terminating one, else the last.
  void mark_end(std::uint64_t id) {
    auto end = std::find_if(beats.begin(), beats.end(), [](const Beat& b) {
      return b.terminates;
    });
    if (end == beats.end()) --end;
    end->ends = true;
    end->pixel = pixel | id << 25;
  }
};

class Stimulus {
 public:
  Stimulus(const Formats& f, Rng& rng) : f_(f), rng_(rng) {}

  // Bit position of the ctl field (first, last, empty, ray).
  unsigned ctl_lsb() const { return 3 * (f_.color_bits + 1) + f_.alpha_bits + 1; }

  // A random leaped count: mostly 0, often 1 or the largest.
  std::uint64_t leaped() {
    const unsigned r = rng_.below(10);
    return r < 5 ? 0 : r < 7 ? 1 : r < 8 ? (std::uint64_t{1} << kLeapBits) - 1
                                         : rng_.bits(kLeapBits);
  }

  std::uint64_t pack(const std::array<std::int64_t, 3>& c, std::int64_t a, bool first,
                     bool last, bool empty, std::uint64_t ray, std::uint64_t leaped) const {
    const unsigned cw = f_.color_bits + 1;
    std::uint64_t d = 0;
    for (int i = 0; i < 3; ++i) d |= static_cast<std::uint64_t>(c[i]) << (i * cw);
    d |= static_cast<std::uint64_t>(a) << (3 * cw);
    const std::uint64_t ctl = std::uint64_t{first} | std::uint64_t{last} << 1 |
                              std::uint64_t{empty} << 2 | ray << 3 | leaped << (3 + kRayBits);
    return d | ctl << ctl_lsb();
  }

  // The next ray's ctl ray field (a sequence number modulo 2^kRayBits).
  std::uint64_t next_ray() { return next_ray_++ & ((1u << kRayBits) - 1); }

  // Unit values in [0, 2^bits]: the ends and tiny values are common.
  std::int64_t unit_value(unsigned bits, unsigned zero_pct, unsigned one_pct) {
    const std::int64_t one = std::int64_t{1} << bits;
    const unsigned r = rng_.below(100);
    if (r < zero_pct) return 0;
    if (r < zero_pct + one_pct) return one;
    if (r < zero_pct + one_pct + 8) return 1 + rng_.below(3);
    if (r < zero_pct + one_pct + 14) return one - rng_.below(3);
    return rng_.below(static_cast<std::uint32_t>(one) + 1);
  }

  // A ray of n lattice samples (0: one empty beat), run through the model.
  Ray ray(std::int64_t n, std::int64_t ert, bool allow_cut = true) {
    dmvr::FrameRegisters regs;
    regs.formats = f_;
    regs.ert = ert;
    Ray ray;
    const std::uint64_t id = next_ray();
    if (n == 0) {
      // The empty beat's other fields are ignored: random bits there.
      const std::uint64_t junk = rng_.bits(ctl_lsb());
      ray.beats.push_back({junk | pack({0, 0, 0}, 0, true, true, true, id, leaped()), false,
                           false, false, 0, id});
      ray.pixel = 0;
      ray.mark_end(id);
      return ray;
    }
    // Per ray: how opaque, and maybe a run of opaque samples.
    const unsigned style = rng_.below(5);
    const bool run = rng_.percent(30);
    const std::int64_t run_from = rng_.below(static_cast<std::uint32_t>(n));
    const std::int64_t run_to = run_from + 1 + rng_.below(8);
    dmvr::Accumulator acc;
    bool ended = false;
    std::int64_t cut_at = n;  // beats [0, cut_at) are sent
    for (std::int64_t k = 0; k < n; ++k) {
      std::array<std::int64_t, 3> c;
      for (auto& ch : c) ch = unit_value(f_.color_bits, 10, 10);
      std::int64_t a;
      if (run && k >= run_from && k < run_to) {
        a = std::int64_t{1} << f_.alpha_bits;
      } else if (style == 0) {  // faint: many tiny and zero alphas
        a = rng_.percent(50) ? 0 : static_cast<std::int64_t>(rng_.below(1u << std::min(
                                         f_.alpha_bits, 3)));
      } else if (style == 1) {  // mostly transparent
        a = rng_.percent(80) ? 0 : unit_value(f_.alpha_bits, 0, 10);
      } else {
        a = unit_value(f_.alpha_bits, 25, 15);
      }
      const bool last = k == n - 1;
      const std::uint64_t leap = leaped();
      Beat beat{pack(c, a, k == 0, last, false, id, leap), false, false, false, leap, id};
      if (ended) {
        beat.dropped = true;
      } else if (a != 0) {
        dmvr::ShadedSample s;
        for (int i = 0; i < 3; ++i) s.colour.c[i] = c[i];
        s.alpha = a;
        if (dmvr::composite(acc, s, regs)) {
          ended = true;
          ray.terminated = k < n - 1;
          beat.terminates = ray.terminated;
          // The caster may have cut the ray short after the stop: its last issued beat then
          // carries `last`.
          if (ray.terminated && allow_cut && rng_.percent(40)) {
            cut_at = k + 1 + 1 + rng_.below(static_cast<std::uint32_t>(n - 1 - k));
          }
        }
      }
      beat.composited = !beat.dropped;
      ray.beats.push_back(beat);
    }
    if (cut_at < n) {
      ray.beats.resize(static_cast<std::size_t>(cut_at));
      ray.beats.back().data |= std::uint64_t{1} << (ctl_lsb() + 1);
    }
    const std::array<std::uint8_t, 3> px = dmvr::composite_pixel(acc, f_);
    ray.pixel = px[0] | (std::uint64_t{px[1]} << 8) | (std::uint64_t{px[2]} << 16) |
                (std::uint64_t{ray.terminated} << 24);
    ray.mark_end(id);
    return ray;
  }

  // A MIP ray: its one beat is the classified largest density, TF[j] of a random table (an
  // exact table point, so the lookup returns the entry whatever tf_frac_bits), or the empty
  // beat of a ray without samples (the model's largest density -1).
  Ray mip_ray(const dmvr::FrameRegisters& regs) {
    Ray ray;
    const std::uint64_t id = next_ray();
    const bool empty = rng_.percent(10);
    const std::int64_t j = rng_.below(static_cast<std::uint32_t>(regs.tf.size()));
    const dmvr::TfEntry& e = regs.tf[static_cast<std::size_t>(j)];
    const std::uint64_t data =
        empty ? rng_.bits(ctl_lsb()) | pack({0, 0, 0}, 0, true, true, true, id, leaped())
              : pack({e.r, e.g, e.b}, e.a, true, true, false, id, leaped());
    ray.beats.push_back({data, false, false, false, 0, id});
    const std::array<std::uint8_t, 3> px =
        dmvr::mip_pixel(empty ? -1 : j << f_.weight_bits, regs);
    ray.pixel = px[0] | (std::uint64_t{px[1]} << 8) | (std::uint64_t{px[2]} << 16);
    ray.mark_end(id);
    return ray;
  }

  // A random MIP table with the extremes 0 and 1.0 common.
  dmvr::FrameRegisters mip_registers() {
    dmvr::FrameRegisters regs;
    regs.formats = f_;
    regs.mip = true;
    regs.tf.resize(std::size_t{1} << f_.density_bits);
    for (dmvr::TfEntry& e : regs.tf) {
      e = {unit_value(f_.color_bits, 10, 10), unit_value(f_.color_bits, 10, 10),
           unit_value(f_.color_bits, 10, 10), unit_value(f_.alpha_bits, 10, 10)};
    }
    return regs;
  }

  // Random length: 0 and 1 often, mostly short, sometimes long.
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

// ERT values of a run's frames: never before full (2^Q), 0 (the first composited sample),
// tiny, the usual 0.95, and random.
std::vector<std::int64_t> ert_values(const Formats& f, Rng& rng) {
  const std::int64_t one = std::int64_t{1} << f.accum_bits;
  return {one, 0, 1, 1 + rng.below(16), (one * 95 + 50) / 100, one - 1,
          rng.below(static_cast<std::uint32_t>(one) + 1)};
}

// ---- the run ----

struct Frame {
  std::int64_t ert;
  std::vector<Ray> rays;
  bool mip = false;
};

struct RunStats {
  StreamLog log;
  std::uint64_t pixels = 0, samples = 0, terminated = 0, discarded = 0, skipped = 0;
  std::uint64_t graded = 0;  // pixels with a channel strictly between 0 and 255
};

// Sends every frame's beats through the dut (draining between frames, where ERT changes) and
// checks pixels (scoreboard), stop_o and discarded_o (every cycle).
RunStats run(const TrafficProfile& profile, const std::vector<Frame>& frames,
             Bench<CompositePorts>& bench, unsigned slots) {
  CompositePorts& dut = *bench.dut;
  Rng traffic_rng(bench.rng.next());
  dmvr::sim::StreamSource source(traffic_rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(traffic_rng, profile.stall_percent);
  dmvr::sim::Scoreboard<> pixels(bench.label + " pixel");
  dmvr::sim::Watchdog watchdog(bench.label, kWatchdogCycles);
  RunStats stats;
  std::deque<Beat> sent;            // annotations of the beats in the source, in order
  bool stop_next = false;           // the model's stop_o for the coming cycle
  std::uint64_t stop_ray = 0;       // the model's stop_ray_o when stop_o is high
  std::uint64_t discarded = 0;      // the model's discarded_o
  std::uint64_t samples = 0;        // the model's samples_o
  std::uint64_t skipped = 0;        // the model's skipped_o
  std::uint64_t skipped_next = 0;   // the beat taken last, added at the coming edge
  const auto check_counters = [&] {
    check_port(bench.label, dut.cycle(), "stop_o", dut.stop(), stop_next);
    if (stop_next) check_port(bench.label, dut.cycle(), "stop_ray_o", dut.stop_ray(), stop_ray);
    check_port(bench.label, dut.cycle(), "discarded_o", dut.discarded(), discarded);
    check_port(bench.label, dut.cycle(), "samples_o", dut.samples(), samples);
    check_port(bench.label, dut.cycle(), "skipped_o", dut.skipped(), skipped);
  };

  dut.drive(false, 0, false, 0, false);
  dut.reset();
  for (const Frame& frame : frames) {
    std::vector<std::vector<Beat>> rays;
    for (const Ray& ray : frame.rays) rays.push_back(ray.beats);
    const auto slot_of = [&](std::size_t r) { return rays[r].front().ray & (slots - 1); };
    for (const Beat& beat : dmvr::unit::interleave_slots(rays, slots, slot_of, bench.rng)) {
      source.push(beat.data);
      sent.push_back(beat);
      if (beat.ends) pixels.expect(beat.pixel);
    }
    while (pixels.outstanding() != 0 || source.pending() != 0) {
      const bool in_valid = source.valid();
      const std::uint64_t in_data = source.data();
      dut.drive(in_valid, in_data, sink.ready(), static_cast<std::uint64_t>(frame.ert),
                frame.mip);
      check_counters();
      bool moved = false;
      const bool in_ready = dut.in_ready();
      stats.log.in_stalls += in_ready ? 0 : 1;
      stop_next = false;
      skipped += skipped_next;
      skipped_next = 0;
      if (source.edge(in_ready)) {
        const Beat beat = sent.front();
        sent.pop_front();
        stop_next = beat.terminates;
        stop_ray = beat.ray;
        discarded += beat.dropped ? 1 : 0;
        samples += beat.composited && !frame.mip ? 1 : 0;
        skipped_next = beat.composited && !frame.mip ? beat.leaped : 0;
        stats.log.in_at.push_back(dut.cycle());
        moved = true;
      }
      const bool pixel_valid = dut.pixel_valid();
      const std::uint64_t pixel = dut.pixel_data();
      if (sink.edge(pixel_valid)) {
        pixels.observe(pixel, dut.cycle());
        stats.log.out_at.push_back(dut.cycle());
        moved = true;
      }
      watchdog.cycle(dut.cycle(), moved);
      dut.tick();
    }
    // Drained: nothing more comes out; ERT may change.
    for (int i = 0; i < 3; ++i) {
      dut.drive(false, 0, true, static_cast<std::uint64_t>(frame.ert), frame.mip);
      check_counters();
      check_port(bench.label, dut.cycle(), "pixel_valid_o (drained)", dut.pixel_valid(), false);
      stop_next = false;
      skipped += skipped_next;
      skipped_next = 0;
      dut.tick();
    }
    for (const Ray& ray : frame.rays) {
      stats.pixels += 1;
      stats.samples += ray.beats.size();
      stats.terminated += ray.terminated ? 1 : 0;
      for (int i = 0; i < 3; ++i) {
        const std::uint64_t ch = (ray.pixel >> (8 * i)) & 0xff;
        if (ch != 0 && ch != 255) {
          stats.graded += 1;
          break;
        }
      }
    }
  }
  pixels.finish(dut.cycle());
  stats.discarded = discarded;
  stats.skipped = skipped;
  return stats;
}

Formats formats_of(const Point& point) {
  const Formats f = dmvr::load_formats(dmvr::config_file(point.config));
  dmvr::sim::require_formats(point.name, point.built(), f);
  return f;
}

class CompositeRandom : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile>> {};

// Random rays in frames of every ERT kind: every pixel, stop and discard as the model says.
TEST_P(CompositeRandom, MatchesModel) {
  const auto& [point, profile] = GetParam();
  Bench<CompositePorts> bench(kUnit, point, profile.name);
  const Formats f = formats_of(point);
  Stimulus stim(f, bench.rng);
  std::vector<Frame> frames;
  for (const std::int64_t ert : ert_values(f, bench.rng)) {
    Frame frame{ert, {}};
    for (int i = 0; i < 150; ++i) frame.rays.push_back(stim.ray(stim.length(), ert));
    frames.push_back(std::move(frame));
  }
  const RunStats stats = run(profile, frames, bench, point.slots);
  std::cout << bench.label << ": " << stats.pixels << " pixels, " << stats.samples
            << " input beats, " << stats.terminated << " terminated rays, " << stats.discarded
            << " discarded beats, " << stats.graded << " graded pixels compared\n";
  EXPECT_GT(stats.terminated, 50u);
  EXPECT_GT(stats.pixels - stats.terminated, 300u);
  EXPECT_GT(stats.graded, 300u);
  EXPECT_GT(stats.discarded, 100u);
  EXPECT_GT(stats.skipped, 1000u);
}

// MIP frames between compositing frames: every ray one beat, the pixel of mip_pixel(), no
// stop, nothing discarded or counted; compositing works as before after a MIP frame.
TEST_P(CompositeRandom, MipMatchesModel) {
  const auto& [point, profile] = GetParam();
  Bench<CompositePorts> bench(kUnit, point, profile.name);
  const Formats f = formats_of(point);
  Stimulus stim(f, bench.rng);
  const std::int64_t ert = (std::int64_t{1} << f.accum_bits) * 95 / 100;
  std::vector<Frame> frames;
  for (int n = 0; n < 3; ++n) {
    const dmvr::FrameRegisters regs = stim.mip_registers();
    Frame mip{0, {}, true};
    for (int i = 0; i < 400; ++i) mip.rays.push_back(stim.mip_ray(regs));
    frames.push_back(std::move(mip));
    Frame composite{ert, {}};
    for (int i = 0; i < 40; ++i) composite.rays.push_back(stim.ray(stim.length(), ert));
    frames.push_back(std::move(composite));
  }
  const RunStats stats = run(profile, frames, bench, point.slots);
  EXPECT_GT(stats.graded, 600u);
  EXPECT_EQ(stats.pixels, 3u * 440u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, CompositeRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles)),
                         ParamName());

class CompositePoint : public ::testing::TestWithParam<Point> {};

// Without idles or stalls: rays of one sample give one pixel per clock, kLatency cycles after
// the sample; long rays are taken one sample per clock (the Acc/Col recurrence never waits).
TEST_P(CompositePoint, FullThroughput) {
  const Point& point = GetParam();
  Bench<CompositePorts> bench(kUnit, point);
  const Formats f = formats_of(point);
  Stimulus stim(f, bench.rng);
  const std::int64_t one = std::int64_t{1} << f.accum_bits;
  Frame short_rays{one, {}};
  for (int i = 0; i < 400; ++i) short_rays.rays.push_back(stim.ray(i % 5 == 0 ? 0 : 1, one));
  const RunStats a = run({"none", 0, 0}, {short_rays}, bench, point.slots);
  dmvr::unit::expect_full_throughput(a.log, 400, kLatency);

  Frame long_rays{(one * 95 + 50) / 100, {}};
  for (int i = 0; i < 20; ++i) long_rays.rays.push_back(stim.ray(200, long_rays.ert, false));
  const RunStats b = run({"none", 0, 0}, {long_rays}, bench, point.slots);
  EXPECT_EQ(b.log.in_at.size(), 20u * 200u);
  dmvr::unit::expect_gapless(b.log.in_at, "input");
  EXPECT_EQ(b.log.in_stalls, 0u);
}

// The sink stops for a long time while short rays arrive: the unit holds its pixels, refuses
// input, loses nothing, and resumes.
TEST_P(CompositePoint, BackPressure) {
  const Point& point = GetParam();
  Bench<CompositePorts> bench(kUnit, point);
  const Formats f = formats_of(point);
  Stimulus stim(f, bench.rng);
  Frame frame{std::int64_t{1} << f.accum_bits, {}};
  for (int i = 0; i < 300; ++i) frame.rays.push_back(stim.ray(bench.rng.below(3), frame.ert));
  const RunStats stats = run({"busy", 0, 97}, {frame}, bench, point.slots);
  EXPECT_GT(stats.log.in_stalls, 200u);
}

INSTANTIATE_TEST_SUITE_P(Sweep, CompositePoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
