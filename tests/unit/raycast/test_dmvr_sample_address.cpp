// Unit test: hdl/raycast/dmvr_sample_address.sv against dmvr::address_sample() (weights, base)
// and the fixed model's neighbour read dmvr::VoxelMemory::read_neighbours(neighbour_box())
// (cpp_model/include/dmvr/fixed/sample_address.h, pipeline.h) for the words, driven by the
// ideal memory (sim/harness/include/dmvr/harness/ideal_memory.h) with fixed and random
// latency, in-order, random and adversarial (youngest first) response orders, response gaps
// and request back-pressure.
// Checked, as a property of the compositing buffer: every out beat equals {weights of
// address_sample(p), the eight clamped words of its neighbourhood, ctl} (an empty beat: ctl
// only, its other fields are don't care), each ray slot's beats (ctl's ray mod RaySlots) in
// their input order, none lost or duplicated (with one ray slot: all beats in input order);
// every request, in order, carries the model's base voxel, level 0 and a tag that no request
// still unanswered has. Positions: random in [0, (n - 1)·2^F], 0, the largest
// (2^DIM_BITS - 1)·2^F (volumes with one axis of 2^DIM_BITS voxels, in turn), exact voxel
// positions, fractions just below 1 and at weight boundaries; axes of 1 voxel; random ctl and
// empty beats; random source idles and sink stalls (unit_test.h). Default and narrow
// configurations, 1 and 8 ray slots, and the Yosys xc7 netlist of the default configuration
// with 8 ray slots.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <iostream>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/pipeline.h"
#include "dmvr/fixed/sample_address.h"
#include "dmvr/formats.h"
#include "dmvr/formats_io.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/ideal_memory.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/stream_dut.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"
#include "sample_address_models.h"
#include "unit_test.h"

namespace {

using dmvr::Formats;
using dmvr::Vec3i;
using dmvr::sim::IdealMemory;
using dmvr::sim::IdealMemoryConfig;
using dmvr::sim::MemRequest;
using dmvr::sim::Rng;
using dmvr::sim::SinkScript;
using dmvr::sim::StreamLog;
using dmvr::sim::TrafficProfile;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_sample_address";
constexpr std::uint64_t kWatchdogCycles = 2000;
constexpr unsigned kRayBits = 8;  // the RTL's default; TagBits is the point's
constexpr unsigned kCtlWidth = 3 + kRayBits;
constexpr std::uint64_t kEmptyBit = 4;  // ctl bit 2
// In -> out latency for a memory answering L cycles after the request: the input skid buffer,
// the slot, the request skid buffer, L, the slot filled, the output skid buffer.
constexpr unsigned kLatencyOverMemory = 4;

// A port value of any width as 32-bit words (the VlWide layout), LSB first.
class Bits {
 public:
  explicit Bits(unsigned width) : width_(width), words_((width + 31) / 32, 0) {}
  unsigned width() const { return width_; }
  std::uint32_t& at(std::size_t i) { return words_.at(i); }
  const std::uint32_t& at(std::size_t i) const { return words_.at(i); }
  std::size_t size() const { return words_.size(); }
  void put(unsigned pos, unsigned n, std::uint64_t v) {
    dmvr::sim::set_port_bits(*this, pos, n, v);
  }
  std::uint64_t get(unsigned pos, unsigned n) const { return dmvr::sim::port_bits(*this, pos, n); }
  void randomise(Rng& rng) {
    for (auto& w : words_) w = static_cast<std::uint32_t>(rng.next());
    if (width_ % 32) words_.back() &= (std::uint32_t{1} << (width_ % 32)) - 1;
  }

 private:
  unsigned width_;
  std::vector<std::uint32_t> words_;
};

template <class Port>
void to_port(Port& port, const Bits& bits) {
  if constexpr (std::is_integral_v<Port>) {
    port = static_cast<Port>(bits.get(0, bits.width()));
  } else {
    for (std::size_t i = 0; i < bits.size(); ++i) port.at(i) = bits.at(i);
  }
}
template <class Port>
Bits from_port(const Port& port, unsigned width) {
  Bits bits(width);
  if constexpr (std::is_integral_v<Port>) {
    bits.put(0, width, static_cast<std::uint64_t>(port));
  } else {
    for (std::size_t i = 0; i < bits.size(); ++i) bits.at(i) = port.at(i);
  }
  return bits;
}

// The stream formats of one configuration (the module header's layout).
struct Layout {
  Layout(const Formats& formats, unsigned tag_bits, unsigned rays)
      : f(formats), dim(static_cast<unsigned>(f.dim_bits)),
        frac(static_cast<unsigned>(f.pos_frac)), w(static_cast<unsigned>(f.weight_bits)),
        px(dim + frac), tag(tag_bits), slots(1u << tag_bits), ray_slots(rays) {}
  unsigned smp_width() const { return 3 * px + kCtlWidth; }
  unsigned out_width() const { return 3 * (w + 1) + 8 * 32 + kCtlWidth; }
  // The ray slot of a beat: the low bits of ctl's ray (bits 3 up).
  unsigned ray_slot(std::uint64_t ctl) const {
    return static_cast<unsigned>((ctl >> 3) & (ray_slots - 1));
  }
  // ctl with its ray slot set to `slot`.
  std::uint64_t in_ray_slot(std::uint64_t ctl, unsigned slot) const {
    return (ctl & ~(std::uint64_t{ray_slots - 1} << 3)) | std::uint64_t{slot} << 3;
  }
  Formats f;
  unsigned dim, frac, w, px;
  unsigned tag, slots;  // TagBits, 2^TagBits
  unsigned ray_slots;   // RaySlots
};

struct Sample {
  Vec3i pos{};
  std::uint64_t ctl = 0;
  bool empty() const { return ctl & kEmptyBit; }
};

Bits encode(const Layout& l, const Sample& s) {
  Bits bits(l.smp_width());
  for (unsigned a = 0; a < 3; ++a) bits.put(a * l.px, l.px, static_cast<std::uint64_t>(s.pos[a]));
  bits.put(3 * l.px, kCtlWidth, s.ctl);
  return bits;
}

// An out beat. Equality: ctl, and for a sample (not an empty beat) weights and words too.
struct Result {
  Vec3i weight{};
  IdealMemory::Words words{};
  std::uint64_t ctl = 0;
  bool operator==(const Result& o) const {
    if (ctl != o.ctl) return false;
    if (ctl & kEmptyBit) return true;
    return weight == o.weight && words == o.words;
  }
};

Result decode(const Layout& l, const Bits& bits) {
  Result r;
  for (unsigned a = 0; a < 3; ++a) {
    r.weight[a] = static_cast<int64_t>(bits.get(a * (l.w + 1), l.w + 1));
  }
  const unsigned vox = 3 * (l.w + 1);
  for (unsigned i = 0; i < 8; ++i) {
    r.words[i] = static_cast<std::uint32_t>(bits.get(vox + 32 * i, 32));
  }
  r.ctl = bits.get(vox + 8 * 32, kCtlWidth);
  return r;
}

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{w (" << r.weight[0] << ", " << r.weight[1] << ", " << r.weight[2] << "), words"
     << std::hex;
  for (auto w : r.words) os << " " << w;
  os << ", ctl 0x" << r.ctl << (r.ctl & kEmptyBit ? " empty" : "") << "}";
  return os.str();
}

// What the request of a sample must carry: its slot's tag, the model's base voxel, level 0.
std::string format_req(const MemRequest& r) {
  std::ostringstream os;
  os << "{tag " << r.tag << ", base (" << r.base[0] << ", " << r.base[1] << ", " << r.base[2]
     << "), level " << r.level << "}";
  return os.str();
}

// ---- The volume and the stimulus ----

struct Volume {
  Volume(const Vec3i& dims, Rng& rng)
      : words(static_cast<std::size_t>(dims[0] * dims[1] * dims[2])) {
    for (auto& w : words) w = static_cast<std::uint32_t>(rng.next());
    memory.dims = dims;
    memory.words = &words;
  }
  std::vector<std::uint32_t> words;
  dmvr::VoxelMemory memory;
};

// Volume shapes: one axis of the largest size 2^DIM_BITS in turn (so the largest position
// (2^DIM_BITS - 1)·2^F occurs on every axis), axes of one voxel, small odd sizes.
std::vector<Vec3i> shapes(const Layout& l) {
  const int64_t big = int64_t{1} << l.dim;
  return {{big, 3, 2}, {2, big, 3}, {3, 2, big}, {1, 1, 1}, {17, 9, 5}, {big, 1, 4}, {1, 5, 1}};
}

// One coordinate in [0, (n - 1)·2^F]: the ends, exact voxels, fractions just below 1 and at
// weight boundaries are common.
int64_t coordinate(Rng& rng, const Layout& l, int64_t n) {
  const int64_t one = int64_t{1} << l.frac;
  const int64_t lim = (n - 1) * one;
  const int64_t step = int64_t{1} << (l.frac - l.w);  // one weight unit
  // Uniform in [0, m).
  const auto below = [&](int64_t m) {
    return static_cast<int64_t>(rng.below(static_cast<std::uint32_t>(m)));
  };
  switch (rng.below(12)) {
    case 0: return 0;
    case 1: return lim;
    case 2: return below(n) * one;
    case 3:
      return n > 1 ? below(n - 1) * one + one - 1 : 0;
    case 4: {  // at or just below a weight boundary
      if (n == 1) return 0;
      const int64_t v = below(n - 1) * one;
      const int64_t k = below(int64_t{1} << l.w);
      return std::min(lim, v + k * step - (rng.percent(50) ? 1 : 0) + (k == 0 ? 1 : 0));
    }
    case 5: return lim - static_cast<int64_t>(rng.below(4)) * (lim > 4 ? 1 : 0);
    default: return static_cast<int64_t>(rng.next() % static_cast<std::uint64_t>(lim + 1));
  }
}

Sample random_sample(Rng& rng, const Layout& l, const Vec3i& dims, unsigned empty_percent) {
  Sample s;
  const bool empty = rng.percent(empty_percent);
  s.ctl = rng.bits(kCtlWidth) & ~kEmptyBit;
  if (empty) {
    s.ctl |= kEmptyBit | 3;  // first = last = empty = 1
    for (auto& p : s.pos) p = static_cast<int64_t>(rng.bits(l.px));  // no position: junk
  } else {
    for (unsigned a = 0; a < 3; ++a) s.pos[a] = coordinate(rng, l, dims[a]);
  }
  return s;
}

std::vector<Sample> random_samples(Rng& rng, const Layout& l, const Vec3i& dims, unsigned n,
                                   unsigned empty_percent = 10) {
  std::vector<Sample> out;
  for (unsigned i = 0; i < n; ++i) out.push_back(random_sample(rng, l, dims, empty_percent));
  return out;
}

Result expected(const Layout& l, const dmvr::VoxelMemory& memory, const Sample& s) {
  Result r;
  r.ctl = s.ctl;
  if (s.empty()) return r;
  const dmvr::SampleAddress a = dmvr::address_sample(s.pos, l.f);
  r.weight = a.weight;
  r.words = memory.read_neighbours(dmvr::neighbour_box(a.base, memory.dims));
  return r;
}

// ---- The dut ----

class AddrPorts {
 public:
  virtual ~AddrPorts() = default;
  virtual void drive(bool smp_valid, const Bits& smp_data, bool req_ready, bool rsp_valid,
                     unsigned tag_bits, std::uint64_t rsp_tag,
                     const IdealMemory::Words& rsp_words, bool out_ready) = 0;
  virtual bool smp_ready() = 0;
  virtual bool req_valid() = 0;
  virtual MemRequest req(unsigned tag_bits, unsigned dim_bits) = 0;
  virtual bool rsp_ready() = 0;
  virtual bool out_valid() = 0;
  virtual Bits out_data(unsigned width) = 0;
  virtual std::uint64_t outstanding() = 0;
  virtual std::uint64_t wait_slot() = 0;
  virtual std::uint64_t wait_req() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class AddrDut final : public AddrPorts {
 public:
  AddrDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void drive(bool smp_valid, const Bits& smp_data, bool req_ready, bool rsp_valid,
             unsigned tag_bits, std::uint64_t rsp_tag, const IdealMemory::Words& rsp_words,
             bool out_ready) override {
    sim_->smp_valid_i = smp_valid;
    to_port(sim_->smp_data_i, smp_data);
    sim_->req_ready_i = req_ready;
    sim_->rsp_valid_i = rsp_valid;
    dmvr::sim::pack_mem_rsp(sim_->rsp_data_i, tag_bits, rsp_tag, rsp_words);
    sim_->out_ready_i = out_ready;
    sim_.eval();
  }
  bool smp_ready() override { return sim_->smp_ready_o; }
  bool req_valid() override { return sim_->req_valid_o; }
  MemRequest req(unsigned tag_bits, unsigned dim_bits) override {
    return dmvr::sim::unpack_mem_req(sim_->req_data_o, tag_bits, dim_bits);
  }
  bool rsp_ready() override { return sim_->rsp_ready_o; }
  bool out_valid() override { return sim_->out_valid_o; }
  Bits out_data(unsigned width) override { return from_port(sim_->out_data_o, width); }
  std::uint64_t outstanding() override { return sim_->outstanding_o; }
  std::uint64_t wait_slot() override { return sim_->wait_slot_o; }
  std::uint64_t wait_req() override { return sim_->wait_req_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<AddrPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<AddrDut<V>>(name, seed);
}

// One verilated model: its configuration, the widths its package was built with.
struct Point {
  const char* name;
  const char* config;
  unsigned tag_bits;   // the model's TagBits
  unsigned ray_slots;  // and RaySlots
  unsigned beats;  // per random run (the netlist simulates more slowly)
  Formats (*built)();
  std::unique_ptr<AddrPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_SAMPLE_ADDRESS_POINT(name, config, tag_bits, ray_slots, cls)                   \
  {"rtl_" #name,  #config, tag_bits, ray_slots, 4000,                                       \
   &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>, &make<cls>},
const std::vector<Point> kPoints = {
    DMVR_SAMPLE_ADDRESS_MODELS(DMVR_SAMPLE_ADDRESS_POINT)
#ifdef DMVR_NETLIST
    // The netlist has no package: it is the default configuration's RTL, with 8 ray slots.
    {"netlist_xc7_default_slots8", "default", 4, 8, 1500,
     &dmvr::sim::package_formats<Vdmvr_sample_address_default_dmvr_fixed_pkg>,
     &make<Vdmvr_sample_address_netlist>},
#endif
};
#undef DMVR_SAMPLE_ADDRESS_POINT

Layout layout(const Point& point) {
  return Layout(dmvr::load_formats(dmvr::config_file(point.config)), point.tag_bits,
                point.ray_slots);
}

// Memory behaviours of the sweep.
struct MemoryProfile {
  const char* name;
  IdealMemoryConfig config;
};
void PrintTo(const MemoryProfile& m, std::ostream* os) { *os << m.name; }

const std::vector<MemoryProfile> kMemoryProfiles = {
    {"mem_lat1", {1, 0, false, 64, 0}},
    {"mem_lat4_jit8_reorder", {4, 8, true, 64, 10}},
    {"mem_lat12_jit4_reorder_gap30", {12, 4, true, 64, 30}},
    {"mem_lat30_jit30_reorder", {30, 30, true, 64, 0}},
    {"mem_lat2_jit6_reorder_max3", {2, 6, true, 3, 20}},
    {"mem_lat2_jit40_youngest_first", {2, 40, true, 64, 0, true}},
};

// What a run saw beyond the stream log.
struct RunLog {
  StreamLog log;
  std::uint64_t requests = 0;
  std::uint64_t wait_slot = 0, wait_req = 0;
  std::uint64_t max_outstanding = 0;  // the unit's outstanding_o
  std::uint64_t overtakes = 0;        // out beats that left before an older beat
};

// The samples through the dut and the memory: every out beat compared with the model, in
// order per ray slot (with one ray slot: in input order), and every request, in order, its tag
// unused by the requests not answered yet; then 4 drained cycles in which nothing more comes
// out.
RunLog run(AddrPorts& dut, const std::string& label, Rng& rng, const Layout& l,
           const dmvr::VoxelMemory& voxels, const std::vector<Sample>& samples,
           const TrafficProfile& profile, const IdealMemoryConfig& mem_config,
           const SinkScript& script = {}) {
  dmvr::sim::StreamSource source(rng, profile.idle_percent);
  dmvr::sim::StreamSink sink(rng, profile.stall_percent);
  IdealMemory memory(voxels, mem_config, rng);
  // Per ray slot: the beats to come, and their input indices (to see overtaking).
  std::vector<dmvr::sim::Scoreboard<Result>> scoreboards;
  for (unsigned c = 0; c < l.ray_slots; ++c) {
    scoreboards.emplace_back(label + " ray slot " + std::to_string(c), format);
  }
  std::vector<std::deque<std::size_t>> indices(l.ray_slots);
  std::set<std::size_t> inside;  // input indices of the beats taken and not out yet
  std::size_t matched = 0;
  dmvr::sim::Scoreboard<MemRequest> requests(label + " mem_req", format_req);
  dmvr::sim::Watchdog watchdog(label, kWatchdogCycles);
  for (std::size_t i = 0; i < samples.size(); ++i) source.push(i);
  RunLog run;
  StreamLog& log = run.log;
  Bits idle(l.smp_width());
  IdealMemory::Words junk{};
  dut.drive(false, idle, false, false, l.tag, 0, junk, false);
  dut.reset();
  memory.reset();
  std::set<std::uint64_t> unanswered;  // tags of the requests the memory has not answered
  while (matched < samples.size()) {
    if (script) script(dut.cycle(), sink);
    const bool in_valid = source.valid();
    const std::size_t index = static_cast<std::size_t>(source.data());
    if (!in_valid) idle.randomise(rng);  // garbage while idle: the unit must not take it
    const bool rsp_valid = memory.rsp_valid();
    std::uint64_t rsp_tag = memory.rsp_tag();
    IdealMemory::Words rsp_words = memory.rsp_words();
    if (!rsp_valid) {  // garbage on an idle response bus too
      rsp_tag = rng.bits(l.tag);
      for (auto& w : rsp_words) w = static_cast<std::uint32_t>(rng.next());
    }
    const bool req_ready = memory.req_ready();
    dut.drive(in_valid, in_valid ? encode(l, samples[index]) : idle, req_ready, rsp_valid,
              l.tag, rsp_tag, rsp_words, sink.ready());
    dmvr::sim::check_port(label, dut.cycle(), "rsp_ready_o", dut.rsp_ready(), 1);
    const bool smp_ready = dut.smp_ready(), req_valid = dut.req_valid();
    const bool out_valid = dut.out_valid(), rsp_ready = dut.rsp_ready();
    run.max_outstanding = std::max(run.max_outstanding, dut.outstanding());
    bool moved = false;
    log.in_stalls += smp_ready ? 0 : 1;
    if (source.edge(smp_ready)) {
      const Sample& s = samples[index];
      scoreboards[l.ray_slot(s.ctl)].expect(expected(l, voxels, s));
      indices[l.ray_slot(s.ctl)].push_back(index);
      inside.insert(index);
      if (!s.empty()) {
        MemRequest r;  // tag 0: checked apart
        r.base = dmvr::address_sample(s.pos, l.f).base;
        requests.expect(r);
      }
      log.in_at.push_back(dut.cycle());
      moved = true;
    }
    const bool req_fire = req_valid && req_ready;
    MemRequest req;
    if (req_fire) {
      req = dut.req(l.tag, l.dim);
      if (!unanswered.insert(req.tag).second) {
        dmvr::sim::fail(label, dut.cycle(),
                        "mem_req tag " + std::to_string(req.tag) + " is already unanswered");
      }
      MemRequest untagged = req;
      untagged.tag = 0;
      requests.observe(untagged, dut.cycle());
      moved = true;
    }
    const bool rsp_fire = rsp_valid && rsp_ready;
    if (rsp_fire) unanswered.erase(rsp_tag);
    moved |= rsp_fire;
    memory.step(req_fire, req.tag, req.base, rsp_fire);
    if (sink.edge(out_valid)) {
      const Result out = decode(l, dut.out_data(l.out_width()));
      const unsigned c = l.ray_slot(out.ctl);
      scoreboards[c].observe(out, dut.cycle());  // fails on a beat not due in its ray slot
      const std::size_t in_index = indices[c].front();
      indices[c].pop_front();
      if (in_index != *inside.begin()) {
        ++run.overtakes;
        if (l.ray_slots == 1) {  // (another ray slot's beats are its scoreboard's)
          dmvr::sim::fail(label, dut.cycle(),
                          "input beat " + std::to_string(in_index) + " passed input beat " +
                              std::to_string(*inside.begin()));
        }
      }
      inside.erase(in_index);
      ++matched;
      log.out_at.push_back(dut.cycle());
      moved = true;
    }
    log.max_inside = std::max<std::uint64_t>(log.max_inside, log.in_at.size() - log.out_at.size());
    watchdog.cycle(dut.cycle(), moved);
    dut.tick();
  }
  for (int i = 0; i < 4; ++i) {
    dut.drive(false, idle, memory.req_ready(), false, l.tag, 0, junk, true);
    dmvr::sim::check_port(label, dut.cycle(), "out_valid_o (drained)", dut.out_valid(), false);
    dmvr::sim::check_port(label, dut.cycle(), "req_valid_o (drained)", dut.req_valid(), false);
    dmvr::sim::check_port(label, dut.cycle(), "outstanding_o (drained)", dut.outstanding(), 0);
    dut.tick();
  }
  for (const auto& scoreboard : scoreboards) scoreboard.finish(dut.cycle());
  requests.finish(dut.cycle());
  if (source.pending() != 0) {
    dmvr::sim::fail(label, dut.cycle(),
                    std::to_string(source.pending()) + " beat(s) never went in");
  }
  if (memory.requests() != memory.responses() || memory.outstanding() != 0) {
    dmvr::sim::fail(label, dut.cycle(), "memory requests and responses differ");
  }
  run.requests = memory.requests();
  run.wait_slot = dut.wait_slot();
  run.wait_req = dut.wait_req();
  return run;
}

class SampleAddressRandom
    : public ::testing::TestWithParam<std::tuple<Point, TrafficProfile, MemoryProfile>> {};

// Random samples in a volume shape picked by the seed, random idles, stalls and memory: every
// beat and request equals the model's.
TEST_P(SampleAddressRandom, MatchesModel) {
  const auto& [point, profile, mem] = GetParam();
  const Layout l = layout(point);
  Bench<AddrPorts> bench(kUnit, point);
  const auto all = shapes(l);
  const Vec3i dims = all[bench.rng.below(static_cast<std::uint32_t>(all.size()))];
  Volume volume(dims, bench.rng);
  const std::vector<Sample> samples = random_samples(bench.rng, l, dims, point.beats);
  const RunLog r = run(*bench.dut, bench.label, bench.rng, l, volume.memory, samples, profile,
                       mem.config);
  EXPECT_EQ(r.log.out_at.size(), samples.size());
  EXPECT_LE(r.max_outstanding, l.slots);
}

INSTANTIATE_TEST_SUITE_P(Sweep, SampleAddressRandom,
                         ::testing::Combine(::testing::ValuesIn(kPoints),
                                            ::testing::ValuesIn(dmvr::unit::kTrafficProfiles),
                                            ::testing::ValuesIn(kMemoryProfiles)),
                         ParamName());

class SampleAddressPoint : public ::testing::TestWithParam<Point> {};

// The generated package's widths are the configuration's (formats_check.h).
TEST_P(SampleAddressPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// Every volume shape, with extreme positions on every axis (0, the largest, exact voxels,
// fractions just below 1), reordering memory, idles and stalls.
TEST_P(SampleAddressPoint, EveryShape) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<AddrPorts> bench(kUnit, point);
  for (const Vec3i& dims : shapes(l)) {
    Volume volume(dims, bench.rng);
    std::vector<Sample> samples = random_samples(bench.rng, l, dims, 400, 5);
    // The eight corners of the position box, exactly.
    for (unsigned c = 0; c < 8; ++c) {
      Sample s;
      for (unsigned a = 0; a < 3; ++a) s.pos[a] = (c >> a) & 1 ? (dims[a] - 1) << l.frac : 0;
      s.ctl = bench.rng.bits(kCtlWidth) & ~kEmptyBit;
      samples.push_back(s);
    }
    run(*bench.dut, bench.label, bench.rng, l, volume.memory, samples, {"idle30_stall30", 30, 30},
        {3, 10, true, 64, 10});
  }
}

// Only empty beats, then only samples, then alternating: order kept across both paths.
TEST_P(SampleAddressPoint, EmptyBeats) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<AddrPorts> bench(kUnit, point);
  const Vec3i dims = {9, 4, 6};
  Volume volume(dims, bench.rng);
  std::vector<Sample> samples = random_samples(bench.rng, l, dims, 100, 100);
  for (const auto& s : random_samples(bench.rng, l, dims, 100, 0)) samples.push_back(s);
  for (const auto& s : random_samples(bench.rng, l, dims, 300, 50)) samples.push_back(s);
  run(*bench.dut, bench.label, bench.rng, l, volume.memory, samples, {"idle10_stall10", 10, 10},
      {20, 20, true, 64, 0});
}

// One sample per clock through a memory of latency L = 2^TagBits - 2 (in order, no gaps): in
// and out gapless, each beat L + 4 cycles after it went in, smp_ready_o never low.
TEST_P(SampleAddressPoint, FullThroughput) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<AddrPorts> bench(kUnit, point);
  const Vec3i dims = {5, 7, 3};
  Volume volume(dims, bench.rng);
  const unsigned beats = 600;
  // (With several ray slots an empty beat may pass the samples before it.)
  std::vector<Sample> samples = random_samples(bench.rng, l, dims, beats,
                                               l.ray_slots == 1 ? 10 : 0);
  samples.front().ctl &= ~kEmptyBit;  // the latency is that of a sample
  if (l.slots < 3) GTEST_SKIP() << "no memory latency >= 1 gives full throughput with 2 slots";
  const unsigned latency = l.slots - 2;
  const RunLog r = run(*bench.dut, bench.label, bench.rng, l, volume.memory, samples,
                       {"none", 0, 0}, {latency, 0, false, 64, 0});
  dmvr::unit::expect_full_throughput(r.log, beats, latency + kLatencyOverMemory);
  EXPECT_EQ(r.wait_slot, 0u);
  EXPECT_EQ(r.wait_req, 0u);
}

// Samples per clock against the memory latency (in order, no gaps, no idles or stalls): 1 up
// to L = 2^TagBits - 2, then 2^TagBits / (L + 2) (a slot lives L + 2 cycles). Printed.
TEST_P(SampleAddressPoint, ThroughputAgainstLatency) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<AddrPorts> bench(kUnit, point);
  const Vec3i dims = {5, 7, 3};
  Volume volume(dims, bench.rng);
  const unsigned beats = 800;
  const unsigned n = l.slots;
  std::vector<unsigned> latencies = {1u, 8u, n - 1, n + 6, 2 * n + 8};
  if (n > 2) latencies.push_back(n - 2);
  std::sort(latencies.begin(), latencies.end());
  latencies.erase(std::unique(latencies.begin(), latencies.end()), latencies.end());
  for (unsigned latency : latencies) {
    const std::vector<Sample> samples = random_samples(bench.rng, l, dims, beats, 0);
    const RunLog r = run(*bench.dut, bench.label, bench.rng, l, volume.memory, samples,
                         {"none", 0, 0}, {latency, 0, false, 64, 0});
    const double cycles = static_cast<double>(r.log.out_at.back() - r.log.out_at.front());
    const double rate = (beats - 1) / cycles;
    const double predicted = std::min(1.0, double(n) / double(latency + 2));
    std::cout << bench.label << ": memory latency " << latency << ": " << rate
              << " samples/clock (predicted " << predicted << "), wait_slot " << r.wait_slot
              << "\n";
    EXPECT_NEAR(rate, predicted, 0.03 * predicted) << "latency " << latency;
    if (latency + 2 > n) {
      EXPECT_GT(r.wait_slot, 0u);
    } else {
      EXPECT_EQ(r.wait_slot, 0u);
    }
  }
}

// The sink stops for a long time: the unit fills (input skid buffer 2, every slot, output skid
// buffer 2), refuses input, and afterwards delivers every beat once, in order.
TEST_P(SampleAddressPoint, BackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<AddrPorts> bench(kUnit, point);
  const Vec3i dims = {5, 7, 3};
  Volume volume(dims, bench.rng);
  const std::vector<Sample> samples = random_samples(bench.rng, l, dims, 400, 10);
  const RunLog r = run(*bench.dut, bench.label, bench.rng, l, volume.memory, samples,
                       {"busy", 0, 20}, {4, 4, true, 64, 0}, dmvr::sim::stall_sink(20, 120));
  EXPECT_EQ(r.log.max_inside, 2 + l.slots + 2);
  EXPECT_EQ(r.max_outstanding, l.slots);
  EXPECT_GE(r.log.in_stalls, 50u);
  EXPECT_GT(r.wait_slot, 50u);
}

// The memory takes at most two requests at a time: the request path back-pressures.
TEST_P(SampleAddressPoint, RequestBackPressure) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  Bench<AddrPorts> bench(kUnit, point);
  const Vec3i dims = {5, 7, 3};
  Volume volume(dims, bench.rng);
  const std::vector<Sample> samples = random_samples(bench.rng, l, dims, 400, 10);
  const RunLog r = run(*bench.dut, bench.label, bench.rng, l, volume.memory, samples,
                       {"none", 0, 0}, {6, 0, true, 2, 0});
  // With few slots, the slots run out before the request buffer fills.
  if (l.slots > 4) {
    EXPECT_GT(r.wait_req, 50u);
  }
}

// Slow responses answered youngest first: with several ray slots, beats of other slots pass a
// beat whose words are late, and the same beats spread over the ray slots take fewer cycles
// than in one slot (where they leave in input order). Printed.
TEST_P(SampleAddressPoint, RaySlotsOvertakeSlowResponses) {
  const Point& point = GetParam();
  const Layout l = layout(point);
  if (l.ray_slots == 1) GTEST_SKIP() << "one ray slot: beats leave in input order";
  Bench<AddrPorts> bench(kUnit, point);
  const Vec3i dims = {5, 7, 3};
  Volume volume(dims, bench.rng);
  const IdealMemoryConfig slow = {2, 40, true, 64, 0, true};
  std::vector<Sample> spread = random_samples(bench.rng, l, dims, 800, 0);
  std::vector<Sample> one_slot = spread;
  for (std::size_t i = 0; i < spread.size(); ++i) {
    spread[i].ctl = l.in_ray_slot(spread[i].ctl, static_cast<unsigned>(i % l.ray_slots));
    one_slot[i].ctl = l.in_ray_slot(one_slot[i].ctl, 0);
  }
  const RunLog a = run(*bench.dut, bench.label, bench.rng, l, volume.memory, one_slot,
                       {"none", 0, 0}, slow);
  const RunLog b = run(*bench.dut, bench.label, bench.rng, l, volume.memory, spread,
                       {"none", 0, 0}, slow);
  const auto cycles = [](const RunLog& r) { return r.log.out_at.back() - r.log.in_at.front(); };
  std::cout << bench.label << ": 800 beats, youngest-first memory: one ray slot " << cycles(a)
            << " cycles, " << l.ray_slots << " ray slots " << cycles(b) << " cycles ("
            << b.overtakes << " beats passed an older one)\n";
  EXPECT_EQ(a.overtakes, 0u);
  EXPECT_GT(b.overtakes, 100u);
  EXPECT_LT(cycles(b) * 10, cycles(a) * 9);
}

INSTANTIATE_TEST_SUITE_P(Sweep, SampleAddressPoint, ::testing::ValuesIn(kPoints), ParamName());

// ---- The ideal memory on its own (no dut): timing, order, back-pressure, clamping ----

// Requests on consecutive edges; returns, per request (by tag), the edge its response moved.
std::vector<std::uint64_t> drive_memory(IdealMemory& memory, unsigned requests,
                                        std::vector<std::uint64_t>* order = nullptr) {
  std::vector<std::uint64_t> at(requests, 0);
  unsigned sent = 0, received = 0;
  for (std::uint64_t edge = 0; received < requests; ++edge) {
    EXPECT_LT(edge, 100000u) << "the memory stopped answering";
    if (edge >= 100000u) break;
    const bool req_fire = sent < requests && memory.req_ready();
    const bool rsp_fire = memory.rsp_valid();
    if (rsp_fire) {
      at[memory.rsp_tag()] = edge;
      if (order) order->push_back(memory.rsp_tag());
      ++received;
    }
    memory.step(req_fire, sent, Vec3i{0, 0, 0}, rsp_fire);
    sent += req_fire ? 1 : 0;
  }
  return at;
}

TEST(IdealMemory, FixedLatencyInOrder) {
  Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  std::vector<std::uint32_t> words(8, 7);
  dmvr::VoxelMemory voxels{{2, 2, 2}, &words};
  for (unsigned latency : {1u, 2u, 9u}) {
    IdealMemory memory(voxels, {latency, 0, false, 64, 0}, rng);
    memory.reset();
    const auto at = drive_memory(memory, 50);
    for (unsigned i = 0; i < at.size(); ++i) EXPECT_EQ(at[i], i + latency) << "request " << i;
    EXPECT_EQ(memory.requests(), 50u);
    EXPECT_EQ(memory.responses(), 50u);
    EXPECT_EQ(memory.max_outstanding(), latency);
  }
}

TEST(IdealMemory, ReorderJitterGapsAndBackPressure) {
  Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  std::vector<std::uint32_t> words(8, 7);
  dmvr::VoxelMemory voxels{{2, 2, 2}, &words};
  IdealMemory memory(voxels, {3, 10, true, 5, 20}, rng);
  memory.reset();
  std::vector<std::uint64_t> order;
  drive_memory(memory, 400, &order);
  EXPECT_FALSE(std::is_sorted(order.begin(), order.end())) << "no response was reordered";
  EXPECT_EQ(memory.max_outstanding(), 5u);
  std::sort(order.begin(), order.end());
  for (unsigned i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i) << "lost or duplicated";
}

// The words of a request are the fixed model's neighbour read, each index clamped to n - 1.
TEST(IdealMemory, ClampedNeighbours) {
  Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  const Vec3i dims = {3, 1, 2};
  std::vector<std::uint32_t> words(6);
  for (unsigned i = 0; i < words.size(); ++i) words[i] = 100 + i;
  dmvr::VoxelMemory voxels{dims, &words};
  IdealMemory memory(voxels, {1, 0, false, 64, 0}, rng);
  memory.reset();
  memory.step(true, 3, Vec3i{2, 0, 1}, false);  // the last voxel: every neighbour is itself
  ASSERT_TRUE(memory.rsp_valid());
  EXPECT_EQ(memory.rsp_tag(), 3u);
  for (unsigned i = 0; i < 8; ++i) EXPECT_EQ(memory.rsp_words()[i], 105u) << i;
  memory.step(true, 4, Vec3i{1, 0, 0}, true);
  ASSERT_TRUE(memory.rsp_valid());
  const IdealMemory::Words expected = {101, 102, 101, 102, 104, 105, 104, 105};
  EXPECT_EQ(memory.rsp_words(), expected);
}

}  // namespace
