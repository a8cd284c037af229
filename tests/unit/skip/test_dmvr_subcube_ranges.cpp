// Unit test: hdl/skip/dmvr_subcube_ranges.sv against dmvr::subcube_ranges()
// (cpp_model/include/dmvr/fixed/space_leap.h). Random volumes (dimensions of 1 to 40 voxels,
// sub-cubes of 2 to 32 voxels and of the whole volume, densities random, constant, in blobs or at
// the extremes 0 and 2^D - 1) stream in raster order (consecutive voxels update the same entry:
// the read-modify-write forwarding) or in a random order, with random source idles; after each,
// every entry of the grid is read back and compared. Also: the cycles a voxel costs (one per
// sub-cube it updates), fits_o for grids that do and do not fit, a clear's value, and direct
// entry writes read back. In the default and narrow configurations, with 64 entries in
// distributed RAM, and on that point's Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <numeric>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/space_leap.h"
#include "dmvr/fixed/voxel_word.h"
#include "dmvr/formats.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/watchdog.h"
#include "ranges_models.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::Formats;
using dmvr::Vec3i;
using dmvr::sim::Rng;
using dmvr::unit::Bits;

constexpr const char* kUnit = "dmvr_subcube_ranges";

class RangesPorts {
 public:
  virtual ~RangesPorts() = default;
  virtual void grid(int log2_size, const Vec3i& dims, unsigned nb) = 0;
  virtual void drive(bool clear, bool vox_valid, std::uint64_t vox, bool tab_we,
                     std::uint64_t tab_addr, std::uint64_t tab_data, std::uint64_t rd_addr) = 0;
  virtual bool fits() = 0;
  virtual bool busy() = 0;
  virtual bool vox_ready() = 0;
  virtual std::uint64_t rd_data() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class RangesDut final : public RangesPorts {
 public:
  RangesDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void grid(int log2_size, const Vec3i& dims, unsigned nb) override {
    sim_->subcube_log2_i = static_cast<std::uint8_t>(log2_size);
    Bits b(3 * (nb + 1));
    for (unsigned a = 0; a < 3; ++a)
      b.put(a * (nb + 1), nb + 1, static_cast<std::uint64_t>(dims[a]));
    dmvr::unit::to_port(sim_->vol_dim_i, b);
    sim_.eval();
  }
  void drive(bool clear, bool vox_valid, std::uint64_t vox, bool tab_we, std::uint64_t tab_addr,
             std::uint64_t tab_data, std::uint64_t rd_addr) override {
    sim_->clear_i = clear;
    sim_->vox_valid_i = vox_valid;
    sim_->vox_data_i = static_cast<std::remove_reference_t<decltype(sim_->vox_data_i)>>(vox);
    sim_->tab_we_i = tab_we;
    sim_->tab_addr_i = static_cast<std::remove_reference_t<decltype(sim_->tab_addr_i)>>(tab_addr);
    sim_->tab_data_i = static_cast<std::remove_reference_t<decltype(sim_->tab_data_i)>>(tab_data);
    sim_->rd_addr_i = static_cast<std::remove_reference_t<decltype(sim_->rd_addr_i)>>(rd_addr);
    sim_.eval();
  }
  bool fits() override { return sim_->fits_o; }
  bool busy() override { return sim_->busy_o; }
  bool vox_ready() override { return sim_->vox_ready_o; }
  std::uint64_t rd_data() override { return sim_->rd_data_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<RangesPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<RangesDut<V>>(name, seed);
}

struct Point {
  const char* name;
  unsigned map_addr_bits;
  Formats (*built)();
  std::unique_ptr<RangesPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_RANGES_POINT(config, cls, bits) \
  {"rtl_" #config, bits, &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>, &make<cls>},
const std::vector<Point> kPoints = {
    DMVR_RANGES_MODELS(DMVR_RANGES_POINT)
    {"rtl_default_small", 6, &dmvr::sim::package_formats<Vdmvr_subcube_ranges_small_dmvr_fixed_pkg>,
     &make<Vdmvr_subcube_ranges_small>},
#ifdef DMVR_NETLIST
    // The netlist has no package: it is the small point's RTL.
    {"netlist_xc7_small", 6, &dmvr::sim::package_formats<Vdmvr_subcube_ranges_small_dmvr_fixed_pkg>,
     &make<Vdmvr_subcube_ranges_netlist>},
#endif
};
#undef DMVR_RANGES_POINT

// One volume: its densities (x fastest) and sub-cube size.
struct Case {
  Vec3i dims{};
  int log2_size = 1;
  std::vector<std::int64_t> density;
};

class Bench {
 public:
  explicit Bench(const Point& point)
      : point_(point),
        f_(point.built()),
        name_(dmvr::unit::current_test_name()),
        rng_(dmvr::sim::test_seed(name_)),
        dut_(point.make(name_, rng_.next())),
        label_(std::string(kUnit) + "[" + point.name + "]") {
    dut_->drive(false, false, 0, false, 0, 0, 0);
    dut_->reset();
  }

  Rng& rng() { return rng_; }
  const Formats& f() const { return f_; }
  unsigned nb() const { return static_cast<unsigned>(f_.dim_bits); }
  std::int64_t top() const { return (std::int64_t{1} << f_.density_bits) - 1; }

  // A random volume whose grid fits the point's entries.
  Case random_case() {
    Case c;
    const std::int64_t largest = std::min<std::int64_t>(40, std::int64_t{1} << nb());
    for (int attempt = 0;; ++attempt) {
      for (int a = 0; a < 3; ++a) c.dims[a] = 1 + rng_.below(static_cast<std::uint32_t>(largest));
      c.log2_size = rng_.percent(10) ? static_cast<int>(nb()) : 1 + static_cast<int>(rng_.below(5));
      if (dmvr::subcube_grid(c.dims, c.log2_size).entry_bits() <=
          static_cast<int>(point_.map_addr_bits))
        break;
      if (attempt > 1000) ADD_FAILURE() << "no fitting grid drawn";
    }
    const std::size_t n = static_cast<std::size_t>(c.dims[0] * c.dims[1] * c.dims[2]);
    c.density.resize(n);
    const unsigned style = rng_.below(4);
    const std::int64_t base = rng_.below(static_cast<std::uint32_t>(top()) + 1);
    for (std::size_t i = 0; i < n; ++i) {
      switch (style) {
        case 0: c.density[i] = rng_.below(static_cast<std::uint32_t>(top()) + 1); break;
        case 1: c.density[i] = base; break;
        case 2: c.density[i] = rng_.percent(50) ? 0 : top(); break;
        default: c.density[i] = rng_.percent(97) ? 0 : base; break;  // sparse blobs
      }
    }
    return c;
  }

  void set_grid(const Case& c) {
    dut_->grid(c.log2_size, c.dims, nb());
    for (int i = 0; i < 3; ++i) idle();
  }
  void idle() {
    dut_->drive(false, false, 0, false, 0, 0, 0);
    dut_->tick();
  }
  void clear() {
    dut_->drive(true, false, 0, false, 0, 0, 0);
    dut_->tick();
    dmvr::sim::Watchdog watchdog(label_ + " clear",
                                 (std::uint64_t{4} << point_.map_addr_bits) + 100);
    watchdog.cycle(dut_->cycle(), true);
    while (dut_->busy()) {
      idle();
      watchdog.cycle(dut_->cycle(), false);
    }
  }

  // Streams the voxels in `order` (indices into c.density) with `idle_percent` idles; returns
  // the cycles between the first and the last voxel taken.
  std::uint64_t stream(const Case& c, const std::vector<std::size_t>& order,
                       unsigned idle_percent) {
    const unsigned NB = nb();
    std::size_t next = 0;
    std::uint64_t first = 0, last = 0;
    dmvr::sim::Watchdog watchdog(label_ + " voxels", 200);
    watchdog.cycle(dut_->cycle(), true);
    bool valid = false;  // held until the voxel is taken (the valid/ready contract)
    while (next < order.size()) {
      valid = valid || !rng_.percent(idle_percent);
      const std::size_t i = order[next];
      const std::int64_t x = static_cast<std::int64_t>(i) % c.dims[0];
      const std::int64_t y = static_cast<std::int64_t>(i) / c.dims[0] % c.dims[1];
      const std::int64_t z = static_cast<std::int64_t>(i) / (c.dims[0] * c.dims[1]);
      const std::uint64_t beat = static_cast<std::uint64_t>(x) |
                                 static_cast<std::uint64_t>(y) << NB |
                                 static_cast<std::uint64_t>(z) << (2 * NB) |
                                 static_cast<std::uint64_t>(c.density[i]) << (3 * NB);
      dut_->drive(false, valid, beat, false, 0, 0, 0);
      const bool take = valid && dut_->vox_ready();
      if (take) {
        if (next == 0) first = dut_->cycle();
        last = dut_->cycle();
        ++next;
        valid = false;
      }
      dut_->tick();
      watchdog.cycle(dut_->cycle(), take || !valid);
    }
    for (int i = 0; i < 12; ++i) idle();  // the last voxel's updates
    return last - first;
  }

  std::uint64_t read(std::int64_t entry) {
    dut_->drive(false, false, 0, false, 0, 0, static_cast<std::uint64_t>(entry));
    dut_->tick();
    return dut_->rd_data();
  }
  void write(std::int64_t entry, std::uint64_t data) {
    dut_->drive(false, false, 0, true, static_cast<std::uint64_t>(entry), data, 0);
    dut_->tick();
  }

  // Every entry of the grid against the model.
  void expect_ranges(const Case& c, const std::string& what) {
    std::vector<std::uint32_t> words;
    for (std::int64_t d : c.density) words.push_back(dmvr::pack_voxel({d, {0, 0, 0}}, f_));
    const dmvr::SubcubeGrid grid = dmvr::subcube_grid(c.dims, c.log2_size);
    const std::vector<dmvr::DensityRange> want = dmvr::subcube_ranges(words, c.dims, grid, f_);
    const unsigned D = static_cast<unsigned>(f_.density_bits);
    Vec3i s{};
    for (s[2] = 0; s[2] < grid.counts[2]; ++s[2])
      for (s[1] = 0; s[1] < grid.counts[1]; ++s[1])
        for (s[0] = 0; s[0] < grid.counts[0]; ++s[0]) {
          const std::uint64_t got = read(grid.entry(s));
          const dmvr::DensityRange& w = want[static_cast<std::size_t>(grid.index(s))];
          ASSERT_EQ(got & ((std::uint64_t{1} << D) - 1), static_cast<std::uint64_t>(w.lo))
              << label_ << " " << what << ": lo of sub-cube " << s[0] << " " << s[1] << " "
              << s[2] << ", dims " << c.dims[0] << "x" << c.dims[1] << "x" << c.dims[2]
              << ", L " << c.log2_size;
          ASSERT_EQ(got >> D, static_cast<std::uint64_t>(w.hi))
              << label_ << " " << what << ": hi of sub-cube " << s[0] << " " << s[1] << " "
              << s[2] << ", dims " << c.dims[0] << "x" << c.dims[1] << "x" << c.dims[2]
              << ", L " << c.log2_size;
        }
  }

  RangesPorts& dut() { return *dut_; }
  const std::string& label() const { return label_; }
  unsigned map_addr_bits() const { return point_.map_addr_bits; }

 private:
  const Point& point_;
  Formats f_;
  std::string name_;
  Rng rng_;
  std::unique_ptr<RangesPorts> dut_;
  std::string label_;
};

// The sub-cubes a voxel updates: 2^(axes where it is a sub-cube's first voxel and not 0).
std::uint64_t updates(const Case& c, std::size_t i) {
  const std::int64_t v[3] = {static_cast<std::int64_t>(i) % c.dims[0],
                             static_cast<std::int64_t>(i) / c.dims[0] % c.dims[1],
                             static_cast<std::int64_t>(i) / (c.dims[0] * c.dims[1])};
  std::uint64_t n = 1;
  for (std::int64_t x : v)
    if (x != 0 && (x & ((std::int64_t{1} << c.log2_size) - 1)) == 0) n *= 2;
  return n;
}

class Ranges : public ::testing::TestWithParam<Point> {};

TEST_P(Ranges, VolumesAgainstModel) {
  Bench bench(GetParam());
  const int cases = GetParam().map_addr_bits > 6 ? 24 : 16;
  for (int k = 0; k < cases; ++k) {
    const Case c = bench.random_case();
    std::vector<std::size_t> order(c.density.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const bool raster = k % 2 == 0;
    if (!raster)
      for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[bench.rng().below(static_cast<std::uint32_t>(i))]);
    const unsigned idle = k % 3 == 0 ? 0 : (k % 3 == 1 ? 30 : 90);
    bench.set_grid(c);
    EXPECT_TRUE(bench.dut().fits()) << bench.label();
    bench.clear();
    const std::uint64_t cycles = bench.stream(c, order, idle);
    if (idle == 0) {
      // One cycle per update: voxel i + 1 is taken when voxel i issues its last update.
      std::uint64_t want = 0;
      for (std::size_t n = 0; n + 1 < order.size(); ++n) want += updates(c, order[n]);
      EXPECT_EQ(cycles, want) << bench.label() << ": cycles from the first voxel to the last";
    }
    bench.expect_ranges(c, raster ? "raster order" : "random order");
    if (HasFatalFailure()) return;
  }
}

// fits_o against the entry bits; a cleared entry; direct writes read back.
TEST_P(Ranges, FitsClearAndTableWrites) {
  Bench bench(GetParam());
  const unsigned bits = bench.map_addr_bits();
  const std::int64_t top = bench.top();
  for (int k = 0; k < 40; ++k) {
    Case c;
    const std::int64_t largest = std::int64_t{1} << bench.nb();
    for (int a = 0; a < 3; ++a)
      c.dims[a] = 1 + bench.rng().below(static_cast<std::uint32_t>(largest));
    c.log2_size = 1 + static_cast<int>(bench.rng().below(bench.nb()));
    bench.set_grid(c);
    const int need = dmvr::subcube_grid(c.dims, c.log2_size).entry_bits();
    EXPECT_EQ(bench.dut().fits(), need <= static_cast<int>(bits))
        << bench.label() << ": dims " << c.dims[0] << "x" << c.dims[1] << "x" << c.dims[2]
        << ", L " << c.log2_size << " need " << need << " entry bits";
  }
  bench.clear();
  const unsigned D = static_cast<unsigned>(bench.f().density_bits);
  const std::uint64_t cleared = static_cast<std::uint64_t>(top);  // lo = 2^D - 1, hi = 0
  std::vector<std::uint64_t> want(std::size_t{1} << bits, cleared);
  for (int k = 0; k < 200; ++k) {
    const std::size_t e = bench.rng().below(static_cast<std::uint32_t>(want.size()));
    want[e] = bench.rng().bits(2 * D);
    bench.write(static_cast<std::int64_t>(e), want[e]);
  }
  for (std::size_t e = 0; e < want.size(); e += (bits > 6 ? 7 : 1))
    ASSERT_EQ(bench.read(static_cast<std::int64_t>(e)), want[e]) << bench.label() << " entry " << e;
}

INSTANTIATE_TEST_SUITE_P(Sweep, Ranges, ::testing::ValuesIn(kPoints), dmvr::unit::ParamName());

}  // namespace
