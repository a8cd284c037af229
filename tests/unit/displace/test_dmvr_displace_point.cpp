// Unit test: hdl/displace/dmvr_displace_point.sv against dmvr::fixed_scan_sample() and
// dmvr::fixed_displace_sample() (cpp_model/include/dmvr/fixed/scan_point.h), bit-exact on every
// output beat (the sample and the displaced point), on every texture request (the taps) and on
// every early sample of a tagged job (tagged_*),
// through scoreboards, with random source idles, sink stalls, texture-port stalls and response
// latencies. Jobs come as the edge walker and the span interpolator make them (row and column
// crossings, span points, vertices) in contexts of 1 to 12 jobs, with the samples' fields random
// and at their extremes (q at 1 and at 1.0, u·q at ±5 units for the divider's saturation, screen
// positions at the guard band, H at its format's ends); a and b are garbage on every job but a
// context's first. Maps of 1 to 40 texels a side, wrapping or clamping, with perspective and
// screen interpolation. Points: the default and the smallest FIFOs (CtxDepth and PendDepth 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "Vdmvr_displace_point.h"
#include "Vdmvr_displace_point_small.h"
#include "dmvr/displace/scan_driver.h"
#include "dmvr/fixed/displace_formats.h"
#include "dmvr/fixed/scan_point.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"
#include "scan_beats.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::FixedPointJob;
using dmvr::FixedSample;
using dmvr::kDisplaceFormats;
using dmvr::sim::Rng;
using dmvr::unit::Bench;
using dmvr::unit::Bits;
using dmvr::unit::ParamName;
using dmvr::unit::garbage_sample;
using dmvr::unit::get_sample;
using dmvr::unit::kSampleBits;
using dmvr::unit::kUnitOne;
using dmvr::unit::pick;
using dmvr::unit::put_sample;
using dmvr::unit::random_sample;

constexpr const char* kUnit = "dmvr_displace_point";
constexpr unsigned kTagBits = 16;
constexpr unsigned SB = kDisplaceFormats.screen_bits;
constexpr unsigned HB = kDisplaceFormats.homog_bits;
constexpr unsigned MB = kDisplaceFormats.map_side_bits;
constexpr unsigned ON = 2 * SB + 1;
constexpr unsigned kJobBits = 5 * SB + ON + 3;
constexpr unsigned kInWidth = kJobBits + 2 * kSampleBits + kTagBits;
constexpr unsigned kOutWidth = kSampleBits + 4 * HB + kTagBits;

class PointPorts {
 public:
  virtual ~PointPorts() = default;
  virtual void frame(bool perspective, bool wrap_u, unsigned width, unsigned height) = 0;
  virtual void drive(bool in_valid, const Bits& in, bool out_ready, bool req_ready,
                     bool rsp_valid, std::uint64_t rsp) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out() = 0;
  virtual bool req_valid() = 0;
  virtual std::uint64_t req() = 0;
  virtual bool rsp_ready() = 0;
  virtual bool tagged_valid() = 0;
  virtual Bits tagged() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class PointDut final : public PointPorts {
 public:
  PointDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void frame(bool perspective, bool wrap_u, unsigned width, unsigned height) override {
    sim_->perspective_i = perspective;
    sim_->wrap_u_i = wrap_u;
    sim_->map_width_i = width;
    sim_->map_height_i = height;
  }
  void drive(bool in_valid, const Bits& in, bool out_ready, bool req_ready, bool rsp_valid,
             std::uint64_t rsp) override {
    sim_->in_valid_i = in_valid;
    dmvr::unit::to_port(sim_->in_data_i, in);
    sim_->out_ready_i = out_ready;
    sim_->tex_req_ready_i = req_ready;
    sim_->tex_rsp_valid_i = rsp_valid;
    sim_->tex_rsp_data_i = rsp;
    sim_.eval();
  }
  bool in_ready() override { return sim_->in_ready_o; }
  bool out_valid() override { return sim_->out_valid_o; }
  Bits out() override { return dmvr::unit::from_port(sim_->out_data_o, kOutWidth); }
  bool req_valid() override { return sim_->tex_req_valid_o; }
  std::uint64_t req() override { return sim_->tex_req_data_o; }
  bool rsp_ready() override { return sim_->tex_rsp_ready_o; }
  bool tagged_valid() override { return sim_->tagged_valid_o; }
  Bits tagged() override {
    return dmvr::unit::from_port(sim_->tagged_data_o, kSampleBits + kTagBits);
  }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<PointPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<PointDut<V>>(name, seed);
}

struct Point {
  const char* name;
  std::unique_ptr<PointPorts> (*make)(const std::string& name, std::uint64_t seed);
};
void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }
const std::vector<Point> kPoints = {
    {"rtl_default", &make<Vdmvr_displace_point>},
    {"rtl_small_fifos", &make<Vdmvr_displace_point_small>},
};

struct Beat {  // one job as it goes in
  FixedPointJob job;
  bool first = false;
  FixedSample a{}, b{};
  std::uint64_t tag = 0;
};

Bits encode(const Beat& beat) {
  Bits bits(kInWidth);
  unsigned pos = 0;
  const auto put = [&](unsigned n, int64_t v) {
    bits.put(pos, n, dmvr::unit::mask(v, n));
    pos += n;
  };
  const FixedPointJob& j = beat.job;
  put(SB, j.t_num), put(SB, j.t_den), put(SB, j.x), put(SB, j.y), put(ON, j.offset_num);
  put(SB, j.offset_den), put(1, j.offset_on_y), put(1, j.vertex), put(1, beat.first);
  put_sample(bits, pos, beat.a);
  put_sample(bits, pos + kSampleBits, beat.b);
  bits.put(pos + 2 * kSampleBits, kTagBits, beat.tag);
  return bits;
}

struct Out {
  FixedSample sample{};
  std::array<int64_t, 4> point{};
  std::uint64_t tag = 0;
  bool operator==(const Out& o) const {
    return sample.key() == o.sample.key() && sample.u == o.sample.u && sample.v == o.sample.v &&
           point == o.point && tag == o.tag;
  }
};

std::string format(const Out& o) {
  std::ostringstream os;
  const FixedSample& s = o.sample;
  os << "{tag " << o.tag << ", sx " << s.sx << ", sy " << s.sy << ", z " << s.z << ", q " << s.q
     << ", uq " << s.uq << ", vq " << s.vq << ", u " << s.u << ", v " << s.v << ", M (";
  for (const int64_t m : s.maximal) os << m << " ";
  os << "), H (";
  for (const int64_t p : o.point) os << p << " ";
  os << ")}";
  return os.str();
}

Out decode(const Bits& bits) {
  Out o;
  o.sample = get_sample(bits, 0);
  for (unsigned c = 0; c < 4; ++c)
    o.point[c] = dmvr::unit::sext(bits.get(kSampleBits + c * HB, HB), HB);
  o.tag = bits.get(kSampleBits + 4 * HB, kTagBits);
  return o;
}

// ---- stimulus ----
struct Map {
  std::vector<std::uint16_t> texels;
  dmvr::FixedMapPort port;
};

Map random_map(Rng& rng) {
  Map m;
  const auto side = [&] { return 1 + static_cast<int>(rng.below(rng.percent(20) ? 2 : 40)); };
  m.port.width = side();
  m.port.height = side();
  m.port.wrap_u = rng.percent(50);
  m.texels.resize(static_cast<std::size_t>(m.port.width) * m.port.height);
  for (std::uint16_t& t : m.texels)
    t = rng.percent(20) ? (rng.percent(50) ? 0 : 65535) : static_cast<std::uint16_t>(rng.bits(16));
  m.port.texels = m.texels.data();
  return m;
}

int64_t centre(int64_t i) { return i * 256 + 128; }

// One context's jobs: a vertex, a row or column walk along an edge, or a span.
std::vector<Beat> random_context(Rng& rng, std::uint64_t& tag) {
  const int64_t span = rng.percent(50) ? 64 * 256 : int64_t{1} << (SB - 1);
  FixedSample a = random_sample(rng, span), b = random_sample(rng, span);
  std::vector<FixedPointJob> jobs;
  const unsigned kind = rng.below(4);
  const unsigned count = 1 + rng.below(12);
  if (kind == 0) {  // a vertex
    b = a;
    jobs.push_back({.t_num = 0, .t_den = 1, .x = a.sx, .y = a.sy, .vertex = true});
  } else if (kind == 1) {  // row crossings: n in [0, dy]
    if (b.sy < a.sy) std::swap(a, b);
    const int64_t dy = std::max<int64_t>(b.sy - a.sy, 1), dx = b.sx - a.sx;
    for (unsigned k = 0; k < count; ++k) {
      const int64_t n = b.sy == a.sy ? 0 : pick(rng, 0, dy);
      jobs.push_back({.t_num = n, .t_den = dy, .x = a.sx, .y = a.sy + n,
                      .offset_num = n * dx, .offset_den = dy});
    }
  } else if (kind == 2) {  // column crossings: m in [0, |dx|]
    const int64_t dx = b.sx - a.sx, adx = std::max<int64_t>(dx < 0 ? -dx : dx, 1);
    const int64_t dy = b.sy - a.sy;
    for (unsigned k = 0; k < count; ++k) {
      const int64_t m = b.sx == a.sx ? 0 : pick(rng, 0, adx);
      jobs.push_back({.t_num = m, .t_den = adx, .x = a.sx + (dx < 0 ? -m : m), .y = a.sy,
                      .offset_num = m * dy, .offset_den = adx, .offset_on_y = true});
    }
  } else {  // span points at pixel centres between a and b
    if (b.sx < a.sx) std::swap(a, b);
    const int64_t den = std::max<int64_t>(b.sx - a.sx, 1);
    for (unsigned k = 0; k < count; ++k) {
      const int64_t num = b.sx == a.sx ? 0 : pick(rng, 0, den);
      jobs.push_back({.t_num = num, .t_den = den, .x = centre((a.sx + num) >> 8), .y = a.sy});
    }
  }
  std::vector<Beat> beats;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    Beat beat{jobs[k], k == 0, a, b, tag++ & ((1u << kTagBits) - 1)};
    if (k > 0) beat.a = garbage_sample(rng), beat.b = garbage_sample(rng);
    beats.push_back(beat);
  }
  return beats;
}

// ---- the run ----
struct Traffic {
  const char* name;
  unsigned idle, stall, req_stall, rsp_gap, latency;  // percentages, latency in cycles (max)
};
void PrintTo(const Traffic& t, std::ostream* os) { *os << t.name; }
const std::vector<Traffic> kTraffic = {
    {"full_rate", 0, 0, 0, 0, 0},
    {"idle30_stall30", 30, 30, 20, 20, 6},
    {"slow_memory", 0, 10, 50, 50, 40},
    {"stall90", 10, 90, 10, 10, 3},
};

struct TexRequest {
  std::uint64_t taps;  // i0, i1, j0, j1
  std::uint64_t ready_at;
};

std::uint64_t expected_taps(const FixedSample& s, const dmvr::FixedMapPort& m) {
  const dmvr::DisplaceTaps tu = dmvr::displace_taps(s.u, m.width, m.wrap_u);
  const dmvr::DisplaceTaps tv = dmvr::displace_taps(s.v, m.height, false);
  return static_cast<std::uint64_t>(tu.i0) | static_cast<std::uint64_t>(tu.i1) << MB |
         static_cast<std::uint64_t>(tv.i0) << 2 * MB | static_cast<std::uint64_t>(tv.i1) << 3 * MB;
}

class DisplacePoint : public ::testing::TestWithParam<std::tuple<Point, Traffic>> {};

TEST_P(DisplacePoint, MatchesModel) {
  const auto& [point, traffic] = GetParam();
  Bench<PointPorts> bench(kUnit, point, traffic.name);
  Rng& rng = bench.rng;
  PointPorts& dut = *bench.dut;
  for (unsigned frame = 0; frame < 4; ++frame) {
    const bool perspective = rng.percent(60);
    const Map map = random_map(rng);
    const std::string label = bench.label + " frame " + std::to_string(frame);
    std::vector<Beat> beats;
    std::uint64_t tag = 0;
    while (beats.size() < 3000) {
      const std::vector<Beat> context = random_context(rng, tag);
      beats.insert(beats.end(), context.begin(), context.end());
    }
    dmvr::sim::Scoreboard<Out> outputs(label, format);
    dmvr::sim::Scoreboard<std::uint64_t> requests(label + " texture request");
    // A tagged job's sample, early: u and v undivided unless perspective and wrapping.
    dmvr::sim::Scoreboard<Out> tagged(label + " tagged", format);
    const bool tagged_divided = perspective && map.port.wrap_u;
    dmvr::sim::Watchdog watchdog(label, 200 + 4 * traffic.latency);
    dut.frame(perspective, map.port.wrap_u, static_cast<unsigned>(map.port.width),
              static_cast<unsigned>(map.port.height));
    dut.drive(false, Bits(kInWidth), false, false, false, 0);
    dut.reset();
    std::deque<TexRequest> memory;  // requests taken, answered in order
    std::size_t next = 0;
    bool in_valid = false, rsp_valid = false;
    std::vector<std::uint64_t> out_at;
    FixedSample a{}, b{};  // the context, from its first job
    while (next < beats.size() || outputs.outstanding() > 0) {
      if (!in_valid && next < beats.size()) in_valid = !rng.percent(traffic.idle);
      const bool out_ready = !rng.percent(traffic.stall);
      const bool req_ready = !rng.percent(traffic.req_stall);
      // A response, once offered, stays until taken.
      rsp_valid = rsp_valid || (!memory.empty() && memory.front().ready_at <= dut.cycle() &&
                                !rng.percent(traffic.rsp_gap));
      const std::uint64_t rsp =
          rsp_valid ? dmvr::displace::texture_response(map.port, memory.front().taps) : 0;
      dut.drive(in_valid, in_valid ? encode(beats[next]) : Bits(kInWidth), out_ready, req_ready,
                rsp_valid, rsp);
      bool moved = false;
      if (in_valid && dut.in_ready()) {
        const Beat& beat = beats[next];
        if (beat.first) a = beat.a, b = beat.b;
        Out expected;
        expected.sample = dmvr::fixed_scan_sample(a, b, beat.job, perspective);
        expected.point = dmvr::fixed_displace_sample(expected.sample, map.port);
        expected.tag = beat.tag;
        outputs.expect(expected);
        requests.expect(expected_taps(expected.sample, map.port));
        if (beat.tag != 0) {
          Out early;
          early.sample = expected.sample;
          if (!tagged_divided) early.sample.u = early.sample.uq, early.sample.v = early.sample.vq;
          early.tag = beat.tag;
          tagged.expect(early);
        }
        ++next;
        in_valid = false;
        moved = true;
      }
      if (dut.req_valid() && req_ready) {
        requests.observe(dut.req(), dut.cycle());
        memory.push_back({dut.req(), dut.cycle() + 1 + rng.below(traffic.latency + 1)});
        moved = true;
      }
      if (rsp_valid && dut.rsp_ready()) {
        memory.pop_front();
        rsp_valid = false;
        moved = true;
      }
      if (dut.tagged_valid()) {
        const Bits bits = dut.tagged();
        Out early;
        early.sample = get_sample(bits, 0);
        early.tag = bits.get(kSampleBits, kTagBits);
        tagged.observe(early, dut.cycle());
      }
      if (dut.out_valid() && out_ready) {
        outputs.observe(decode(dut.out()), dut.cycle());
        out_at.push_back(dut.cycle());
        moved = true;
      }
      watchdog.cycle(dut.cycle(), moved);
      dut.tick();
    }
    outputs.finish(dut.cycle());
    requests.finish(dut.cycle());
    tagged.finish(dut.cycle());
    EXPECT_TRUE(memory.empty());
    if (traffic.idle == 0 && traffic.stall == 0 && traffic.req_stall == 0 &&
        traffic.latency == 0 && std::string(point.name) == "rtl_default") {
      dmvr::unit::expect_gapless(out_at, "output");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Points, DisplacePoint,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(kTraffic)),
                         ParamName());

}  // namespace
