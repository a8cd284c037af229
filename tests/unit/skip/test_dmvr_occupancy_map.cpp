// Unit test: hdl/skip/dmvr_occupancy_map.sv against dmvr::occupancy_map()
// (cpp_model/include/dmvr/fixed/space_leap.h). Random grids (dimensions up to 2^DIM_BITS,
// sub-cubes of 2 up to the whole volume) whose entries fit, random ranges behind a one-cycle read
// port (lo <= hi, narrow and wide, at 0 and 2^D - 1), tables whose opaque entries are none,
// every one, a single density, runs or random, intervals random, thin (LO = HI), saturated and
// on or beside a range's ends, with and without zero_i; each build's cycles (busy_o high) are
// the documented count, every entry of the packed space is read back (the grid's against the
// model, the rest empty) and empty_o is the model's count. Builds follow each other with the
// table rewritten between them. In the default and narrow configurations, with 64 entries in
// distributed RAM, and on that point's Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/space_leap.h"
#include "dmvr/formats.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/simulation.h"
#include "map_models.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::Formats;
using dmvr::FrameRegisters;
using dmvr::Vec3i;
using dmvr::sim::Rng;
using dmvr::unit::Bits;

constexpr const char* kUnit = "dmvr_occupancy_map";

class MapPorts {
 public:
  virtual ~MapPorts() = default;
  virtual void frame(const FrameRegisters& r, const Formats& f) = 0;
  virtual void drive(bool build, bool tf_we, std::uint64_t tf_addr, bool tf_opaque,
                     std::uint64_t rng_data, std::uint64_t map_addr) = 0;
  virtual bool busy() = 0;
  virtual std::uint64_t rng_addr() = 0;
  virtual bool map_empty() = 0;
  virtual std::uint64_t empty() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
};

template <class V>
class MapDut final : public MapPorts {
 public:
  MapDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void frame(const FrameRegisters& r, const Formats& f) override {
    const unsigned nb = static_cast<unsigned>(f.dim_bits);
    const unsigned iw = static_cast<unsigned>(f.density_bits + f.weight_bits + 1);
    sim_->subcube_log2_i = static_cast<std::uint8_t>(r.subcube_log2);
    Bits dims(3 * (nb + 1));
    for (unsigned a = 0; a < 3; ++a)
      dims.put(a * (nb + 1), nb + 1, static_cast<std::uint64_t>(r.vol_dim[a]));
    dmvr::unit::to_port(sim_->vol_dim_i, dims);
    sim_->class_mode_i = r.intervals;
    sim_->interval_count_i = static_cast<std::uint8_t>(r.interval_count);
    Bits lo(8 * iw), hi(8 * iw);
    for (unsigned i = 0; i < 8; ++i) {
      lo.put(i * iw, iw, static_cast<std::uint64_t>(r.interval[i].lo));
      hi.put(i * iw, iw, static_cast<std::uint64_t>(r.interval[i].hi));
    }
    dmvr::unit::to_port(sim_->interval_lo_i, lo);
    dmvr::unit::to_port(sim_->interval_hi_i, hi);
    sim_->zero_i = r.occupancy_zero;
    sim_.eval();
  }
  void drive(bool build, bool tf_we, std::uint64_t tf_addr, bool tf_opaque,
             std::uint64_t rng_data, std::uint64_t map_addr) override {
    sim_->build_i = build;
    sim_->tf_we_i = tf_we;
    sim_->tf_addr_i = static_cast<std::remove_reference_t<decltype(sim_->tf_addr_i)>>(tf_addr);
    sim_->tf_opaque_i = tf_opaque;
    sim_->rng_data_i = static_cast<std::remove_reference_t<decltype(sim_->rng_data_i)>>(rng_data);
    sim_->map_addr_i = static_cast<std::remove_reference_t<decltype(sim_->map_addr_i)>>(map_addr);
    sim_.eval();
  }
  bool busy() override { return sim_->busy_o; }
  std::uint64_t rng_addr() override { return sim_->rng_addr_o; }
  bool map_empty() override { return sim_->map_empty_o; }
  std::uint64_t empty() override { return sim_->empty_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<MapPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<MapDut<V>>(name, seed);
}

struct Point {
  const char* name;
  unsigned map_addr_bits;
  Formats (*built)();
  std::unique_ptr<MapPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_MAP_POINT(config, cls, bits) \
  {"rtl_" #config, bits, &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>, &make<cls>},
const std::vector<Point> kPoints = {
    DMVR_MAP_MODELS(DMVR_MAP_POINT)
    {"rtl_default_small", 6, &dmvr::sim::package_formats<Vdmvr_occupancy_map_small_dmvr_fixed_pkg>,
     &make<Vdmvr_occupancy_map_small>},
#ifdef DMVR_NETLIST
    // The netlist has no package: it is the small point's RTL.
    {"netlist_xc7_small", 6, &dmvr::sim::package_formats<Vdmvr_occupancy_map_small_dmvr_fixed_pkg>,
     &make<Vdmvr_occupancy_map_netlist>},
#endif
};
#undef DMVR_MAP_POINT

class OccupancyMap : public ::testing::TestWithParam<Point> {};

TEST_P(OccupancyMap, BuildsAgainstModel) {
  const Point& point = GetParam();
  const Formats f = point.built();
  const std::string name = dmvr::unit::current_test_name();
  const std::string label = std::string(kUnit) + "[" + point.name + "]";
  Rng rng(dmvr::sim::test_seed(name));
  std::unique_ptr<MapPorts> dut = point.make(name, rng.next());
  const unsigned D = static_cast<unsigned>(f.density_bits);
  const unsigned W = static_cast<unsigned>(f.weight_bits);
  const std::int64_t top = (std::int64_t{1} << D) - 1;
  const std::int64_t interval_top = (std::int64_t{1} << (D + W + 1)) - 1;
  const std::size_t entries = std::size_t{1} << point.map_addr_bits;
  dut->drive(false, false, 0, false, 0, 0);
  dut->reset();

  FrameRegisters r;
  r.formats = f;
  r.tf.assign(std::size_t{1} << D, dmvr::TfEntry{});
  const int builds = point.map_addr_bits > 6 ? 60 : 40;
  std::uint64_t seen[2][2] = {};  // [intervals][empty]: sub-cubes of the grid
  for (int k = 0; k < builds; ++k) {
    // The grid.
    for (;;) {
      const std::int64_t largest = std::int64_t{1} << f.dim_bits;
      for (int a = 0; a < 3; ++a)
        r.vol_dim[a] = 1 + rng.below(static_cast<std::uint32_t>(rng.percent(50) ? 40 : largest));
      r.subcube_log2 = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(f.dim_bits)));
      if (dmvr::subcube_grid(r.vol_dim, r.subcube_log2).entry_bits() <=
          static_cast<int>(point.map_addr_bits))
        break;
    }
    const dmvr::SubcubeGrid grid = dmvr::subcube_grid(r.vol_dim, r.subcube_log2);
    // The ranges, per entry of the whole RAM (outside the grid: junk the build must not count).
    std::vector<std::uint64_t> ram(entries);
    for (std::uint64_t& e : ram) {
      std::int64_t lo = rng.below(static_cast<std::uint32_t>(top) + 1);
      const std::uint64_t width = rng.percent(70) ? rng.below(8) : rng.bits(D);
      std::int64_t hi = std::min(top, lo + static_cast<std::int64_t>(width));
      if (rng.percent(5)) lo = 0;
      if (rng.percent(5)) hi = top;
      e = static_cast<std::uint64_t>(lo) | static_cast<std::uint64_t>(hi) << D;
    }
    // The classification: a table of opaque entries (rewritten every other build) or intervals.
    r.intervals = rng.percent(40);
    r.occupancy_zero = rng.percent(25);
    r.interval_count = 1 + static_cast<int>(rng.below(8));
    for (dmvr::IntervalRegister& iv : r.interval) {
      iv.lo = rng.below(static_cast<std::uint32_t>(interval_top) + 1);
      iv.hi = rng.percent(20) ? iv.lo
                              : std::min(interval_top,
                                         iv.lo + static_cast<std::int64_t>(rng.bits(D + W - 2)));
      if (rng.percent(10)) iv.hi = interval_top;  // saturated above the largest density
      // Bounds on a range's ends, or one unit beside them: the compares' edges.
      const std::uint64_t e = ram[rng.below(static_cast<std::uint32_t>(entries))];
      const std::int64_t lo = static_cast<std::int64_t>(e & static_cast<std::uint64_t>(top)) << W;
      const std::int64_t hi = static_cast<std::int64_t>(e >> D) << W;
      const std::int64_t beside = static_cast<std::int64_t>(rng.below(3)) - 1;
      if (rng.percent(30)) {
        iv.hi = std::clamp<std::int64_t>(lo + beside, 0, interval_top);
        iv.lo = std::max<std::int64_t>(0, iv.hi - static_cast<std::int64_t>(rng.below(3 << W)));
      } else if (rng.percent(40)) {
        iv.lo = std::clamp<std::int64_t>(hi + beside, 0, interval_top);
        iv.hi = std::min(interval_top, iv.lo + static_cast<std::int64_t>(rng.below(3 << W)));
      }
    }
    if (k % 2 == 0) {
      const unsigned style = rng.below(5);
      const std::int64_t one = rng.below(static_cast<std::uint32_t>(top) + 1);
      for (std::size_t j = 0; j < r.tf.size(); ++j) {
        bool opaque = false;
        switch (style) {
          case 0: break;                                         // none
          case 1: opaque = true; break;                          // every one
          case 2: opaque = static_cast<std::int64_t>(j) == one; break;  // one density
          case 3: opaque = static_cast<std::int64_t>(j) >= one; break;  // a run to the top
          default: opaque = rng.percent(3); break;
        }
        r.tf[j].a = opaque;
        dut->drive(false, true, j, opaque, 0, 0);
        dut->tick();
      }
    }
    std::vector<dmvr::DensityRange> ranges(static_cast<std::size_t>(grid.size()));
    Vec3i c{};
    for (c[2] = 0; c[2] < grid.counts[2]; ++c[2])
      for (c[1] = 0; c[1] < grid.counts[1]; ++c[1])
        for (c[0] = 0; c[0] < grid.counts[0]; ++c[0]) {
          const std::uint64_t e = ram[static_cast<std::size_t>(grid.entry(c))];
          ranges[static_cast<std::size_t>(grid.index(c))] = {
              static_cast<std::int64_t>(e & static_cast<std::uint64_t>(top)),
              static_cast<std::int64_t>(e >> D)};
        }
    const dmvr::OccupancyMap want = dmvr::occupancy_map(ranges, grid, r);

    // The build: the ranges behind a registered read port.
    dut->frame(r, f);
    for (int i = 0; i < 3; ++i) {
      dut->drive(false, false, 0, false, 0, 0);
      dut->tick();
    }
    std::uint64_t rng_data = 0;
    dut->drive(true, false, 0, false, rng_data, 0);
    std::uint64_t cycles = 0;
    do {
      const std::uint64_t addr = dut->rng_addr();
      dut->tick();
      ++cycles;
      rng_data = ram[addr & (entries - 1)];
      dut->drive(false, false, 0, false, rng_data, 0);
      ASSERT_LT(cycles, 200000u) << label << ": the build does not end";
    } while (dut->busy());
    // The edge that takes build_i, then busy_o's cycles.
    const std::uint64_t want_cycles = 1 + (r.intervals ? 0 : (std::uint64_t{1} << D) + 2) +
                                      (std::uint64_t{1} << grid.entry_bits()) + 3;
    EXPECT_EQ(cycles, want_cycles) << label << ": build cycles";
    EXPECT_EQ(dut->empty(), static_cast<std::uint64_t>(want.empty_subcubes)) << label;

    for (std::uint64_t e = 0; e < (std::uint64_t{1} << grid.entry_bits()); ++e) {
      dut->drive(false, false, 0, false, 0, e);
      dut->tick();
      Vec3i s{};
      std::uint64_t rest = e;
      for (int a = 0; a < 3; ++a) {
        s[a] = static_cast<std::int64_t>(rest & ((std::uint64_t{1} << grid.field_bits(a)) - 1));
        rest >>= grid.field_bits(a);
      }
      const bool in_grid = s[0] < grid.counts[0] && s[1] < grid.counts[1] && s[2] < grid.counts[2];
      if (in_grid) ++seen[r.intervals][want.empty(s)];
      ASSERT_EQ(dut->map_empty(), !in_grid || want.empty(s))
          << label << " build " << k << ": entry " << e << " (sub-cube " << s[0] << " " << s[1]
          << " " << s[2] << (in_grid ? "" : ", outside the grid") << "), "
          << (r.intervals ? "intervals" : "table") << (r.occupancy_zero ? ", zero voxels" : "");
    }
  }
  for (int mode = 0; mode < 2; ++mode)
    for (int empty = 0; empty < 2; ++empty)
      EXPECT_GT(seen[mode][empty], 0u) << label << (mode ? ": intervals" : ": table")
                                       << (empty ? ", empty" : ", occupied") << " sub-cubes";
}

INSTANTIATE_TEST_SUITE_P(Sweep, OccupancyMap, ::testing::ValuesIn(kPoints),
                         dmvr::unit::ParamName());

}  // namespace
