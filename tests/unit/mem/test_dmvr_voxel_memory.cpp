// Unit test: hdl/mem/dmvr_voxel_memory.sv (cubic addressing on eight dmvr_sdram_ctrl, on four
// of 64 bits in dimm4 or on 64 in cubic64, or the linear baseline's words on eight) on simulated
// SDRAMs,
// through dmvr::sim::SdramVoxelMemory. The volume goes in through the host write port and every
// word reads back from the SDRAMs' rows where dmvr::VoxelLayout puts it; then random samples
// (scattered, and walking like rays, for row hits) with random request idles and response
// stalls get exactly dmvr::VoxelMemory::read_neighbours() of their base, in order with their
// tags, in CAS latency 2 and 3, both bank maps, address FIFO limits of 1, 3 and 8 words and
// with and without the word caches (their hits exactly a reference cache's), at volume sizes
// odd and even (the linear baseline's samples in one to four passes), in every organisation,
// and on the Yosys xc7 netlists of cubic8 and dimm4 (cubic64's, eight times their logic, would
// double the suite's build, and the linear baseline's costs CI more than its address logic
// adds), those under the busiest traffic only (request idles and response stalls of 10 % and
// 90 %: the netlists simulate about 20 times more slowly).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <iterator>
#include <numeric>
#include <tuple>
#include <string>
#include <vector>

#include "Vdmvr_voxel_memory.h"
#include "Vdmvr_voxel_memory_cubic64.h"
#include "Vdmvr_voxel_memory_dimm4.h"
#include "Vdmvr_voxel_memory_linear.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_voxel_memory_netlist.h"
#include "Vdmvr_voxel_memory_dimm4_netlist.h"
#endif
#include "dmvr/fixed/sample_address.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/watchdog.h"
#include "dmvr/mem/sdram_voxel_memory.h"
#include "unit_test.h"

namespace {

using dmvr::BankMap;
using dmvr::MemoryOrganisation;
using dmvr::Vec3i;
using dmvr::sim::kMaxMemories;
using dmvr::sim::SdramMemoryConfig;
using dmvr::sim::SdramVoxelMemory;

constexpr unsigned kTagBits = 4, kDimBits = 12;  // as verilated (sim/mem/CMakeLists.txt)

struct Case {
  const char* name;
  Vec3i dims;
  unsigned cas_latency;
  BankMap bank_map;
  bool walk;  // bases walk by small steps (rays) instead of jumping anywhere
  unsigned address_fifo_limit;
  bool word_cache;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

struct Result {
  std::uint64_t samples = 0, row_hits = 0, row_misses = 0;
};

// The reference of one memory's word cache: fully associative, the oldest word replaced.
class WordCacheModel {
 public:
  bool read(const dmvr::WordLocation& w) {
    if (std::find(lines_.begin(), lines_.end(), w) != lines_.end()) return true;
    if (lines_.size() < dmvr::sim::kCacheWords) {
      lines_.push_back(w);
    } else {
      lines_[oldest_] = w;
      oldest_ = (oldest_ + 1) % dmvr::sim::kCacheWords;
    }
    return false;
  }

 private:
  std::vector<dmvr::WordLocation> lines_;
  unsigned oldest_ = 0;
};

template <class V, MemoryOrganisation organisation>
Result run(const std::string& name, const Case& c, const dmvr::sim::TrafficProfile& traffic,
           dmvr::sim::Rng& rng) {
  std::vector<std::uint32_t> words(static_cast<std::size_t>(c.dims[0] * c.dims[1] * c.dims[2]));
  for (auto& w : words) w = static_cast<std::uint32_t>(rng.next());
  const dmvr::VoxelMemory voxels{c.dims, &words};
  SdramMemoryConfig config;
  config.organisation = organisation;
  config.timing.t_init = 200;
  config.cas_latency = c.cas_latency;
  // The linear baseline has no bank map.
  config.bank_map = organisation == MemoryOrganisation::Linear ? BankMap::Linear : c.bank_map;
  config.t_refi = 300;  // refreshes often, so that they meet the traffic
  config.address_fifo_limit = c.address_fifo_limit;
  config.word_cache = c.word_cache;
  SdramVoxelMemory<V> memory(name, rng.next(), voxels, config, kTagBits, kDimBits,
                             dmvr::sim::TraceRequest::from_env(name));
  memory.load();

  // Every word written is in the SDRAM where the layout says.
  std::uint64_t checked = 0;
  memory.layout().for_each_word(voxels, [&](const dmvr::WordLocation& w, std::uint64_t word) {
    if (memory.sdram(w.memory).peek(w.bank, w.row, w.column) != word) {
      ADD_FAILURE() << "memory " << w.memory << " bank " << w.bank << " row " << w.row
                    << " column " << w.column << " holds the wrong word";
    }
    ++checked;
  });
  EXPECT_GT(checked, 0u);

  const unsigned samples = 3000;
  std::deque<std::pair<std::uint64_t, dmvr::sim::IdealMemory::Words>> expected;
  Vec3i base{0, 0, 0};
  bool have = false;
  unsigned sent = 0, tag = 0;
  std::uint64_t sample_words = 0;  // the words the samples read, from the layout
  std::array<WordCacheModel, kMaxMemories> caches;
  std::array<std::uint64_t, kMaxMemories> cache_hits{};
  dmvr::sim::Watchdog watchdog(name, 5000);
  watchdog.cycle(memory.cycle(), true);  // from the end of the download
  while (sent < samples || !expected.empty()) {
    if (!have && sent < samples && !rng.percent(traffic.idle_percent)) {
      for (int a = 0; a < 3; ++a) {
        const int64_t n = c.dims[a];
        base[a] = c.walk ? std::clamp<int64_t>(base[a] + rng.below(3) - 1, 0, n - 1)
                         : rng.below(static_cast<std::uint32_t>(n));
      }
      have = true;
    }
    const bool req_fire = have && memory.req_ready();
    const bool rsp_ready = !rng.percent(traffic.stall_percent);
    const bool rsp_fire = memory.rsp_valid() && rsp_ready;
    if (rsp_fire) {
      if (expected.empty()) dmvr::sim::fail(name, memory.cycle(), "a response without a request");
      dmvr::sim::check_port(name, memory.cycle(), "rsp tag", memory.rsp_tag(),
                            expected.front().first);
      for (unsigned i = 0; i < 8; ++i) {
        dmvr::sim::check_port(name, memory.cycle(), "rsp word", memory.rsp_words()[i],
                              expected.front().second[i], " (neighbour " + std::to_string(i) + ")");
      }
      expected.pop_front();
    }
    if (req_fire) {
      expected.emplace_back(tag, voxels.read_neighbours(dmvr::neighbour_box(base, c.dims)));
      for (const dmvr::WordLocation& w : memory.layout().neighbourhood(base).words) {
        ++sample_words;
        if (c.word_cache && caches[w.memory].read(w)) ++cache_hits[w.memory];
      }
      have = false;
      ++sent;
    }
    memory.step(req_fire, tag, base, rsp_fire);
    if (req_fire) tag = (tag + 1) % (1u << kTagBits);
    watchdog.cycle(memory.cycle(), req_fire || rsp_fire);
  }
  Result r;
  r.samples = samples;
  const auto counters = memory.counters();
  std::uint64_t columns = 0;
  for (unsigned m = 0; m < memory.memories(); ++m) {
    r.row_hits += counters.row_hits[m];
    r.row_misses += counters.row_misses[m];
    const dmvr::sim::SdramCounters& sdram = memory.sdram(m).counters();
    EXPECT_EQ(counters.row_misses[m], sdram.activates) << "memory " << m;
    EXPECT_GT(counters.refreshes[m], 0u) << "memory " << m;
    // Every refresh but the last has had its tRFC; the last may be in it when the run stops.
    EXPECT_GE(counters.refresh_cycles[m], config.timing.t_rfc * (counters.refreshes[m] - 1))
        << "memory " << m;
    EXPECT_LT(counters.stall_cycles[m], memory.cycle()) << "memory " << m;
    EXPECT_EQ(sdram.unwritten_reads, 0u) << "memory " << m;
    EXPECT_EQ(counters.cache_hits[m], cache_hits[m]) << "memory " << m;
    columns += sdram.read_words + sdram.write_words + cache_hits[m];
  }
  // Each sample's words are read once each, from the SDRAM or a cache; the download wrote each
  // word once.
  EXPECT_EQ(sample_words, (organisation == MemoryOrganisation::Dimm4 ? 4u : 8u) * samples);
  EXPECT_EQ(columns, sample_words + checked);
  if (c.word_cache && c.walk) {
    EXPECT_GT(std::accumulate(cache_hits.begin(), cache_hits.end(), std::uint64_t{0}), 0u);
  }
  EXPECT_LE(r.row_hits, columns);
  return r;
}

struct Point {
  const char* name;
  MemoryOrganisation organisation;
  Result (*run)(const std::string&, const Case&, const dmvr::sim::TrafficProfile&,
                dmvr::sim::Rng&);
};
void PrintTo(const Point& p, std::ostream* os) { *os << p.name; }

template <class V, MemoryOrganisation organisation>
constexpr Point point(const char* name) {
  return {name, organisation, &run<V, organisation>};
}

const std::vector<Point> kRtlPoints = {
    point<Vdmvr_voxel_memory, MemoryOrganisation::Cubic8>("rtl"),
    point<Vdmvr_voxel_memory_dimm4, MemoryOrganisation::Dimm4>("rtl_dimm4"),
    point<Vdmvr_voxel_memory_cubic64, MemoryOrganisation::Cubic64>("rtl_cubic64"),
    point<Vdmvr_voxel_memory_linear, MemoryOrganisation::Linear>("rtl_linear"),
};
const std::vector<Point> kNetlistPoints = {
#ifdef DMVR_NETLIST
    point<Vdmvr_voxel_memory_netlist, MemoryOrganisation::Cubic8>("netlist"),
    point<Vdmvr_voxel_memory_dimm4_netlist, MemoryOrganisation::Dimm4>("netlist_dimm4"),
#endif
};

const std::vector<Case> kCases = {
    {"odd_cl2_linear_walk_cache", {13, 9, 6}, 2, BankMap::Linear, true, 8, true},
    {"even_cl3_linear_scatter_fifo1", {16, 16, 16}, 3, BankMap::Linear, false, 1, false},
    {"wide_cl2_xy_walk_fifo3", {40, 18, 5}, 2, BankMap::Xy, true, 3, false},
    {"flat_cl3_xy_scatter_cache", {33, 2, 1}, 3, BankMap::Xy, false, 8, true},
};
// Stored lines of 16 words: the linear baseline puts each sample's words in two memories, four
// each, so four passes (the cases above take one, three, two and two).
const Case kLines16 = {"lines16_cl2_linear_walk_fifo2_cache", {15, 6, 4}, 2, BankMap::Linear,
                       true, 2, true};
// Over 32 voxels in y and z: cubic64's samples cross blocks (of 32 voxels) on every axis, which
// the cases above do only in x.
const Case kTall = {"tall_cl2_xy_walk_cache", {9, 34, 35}, 2, BankMap::Xy, true, 8, true};
std::vector<Point> points_of(const std::vector<Point>& all, MemoryOrganisation organisation) {
  std::vector<Point> points;
  std::copy_if(all.begin(), all.end(), std::back_inserter(points),
               [&](const Point& p) { return p.organisation == organisation; });
  return points;
}

class VoxelMemory : public testing::TestWithParam<
                        std::tuple<Point, Case, dmvr::sim::TrafficProfile>> {};

TEST_P(VoxelMemory, SamplesReadTheirEightNeighbours) {
  const auto& [point, c, traffic] = GetParam();
  dmvr::sim::Rng rng(dmvr::sim::test_seed(dmvr::unit::current_test_name()));
  const Result r = point.run(dmvr::unit::current_test_name(), c, traffic, rng);
  EXPECT_GT(r.row_hits, 0u);
}

// The organisation asked for must be the model's: dimm4's four memories are not cubic8's eight,
// cubic64's 64 are not, and the linear baseline's eight are not cubic8's. The linear baseline
// has no bank map.
template <class V>
void construct(const SdramMemoryConfig& config) {
  std::vector<std::uint32_t> words(8, 0);
  const dmvr::VoxelMemory voxels{{2, 2, 2}, &words};
  SdramVoxelMemory<V>("voxel_memory", 1, voxels, config, kTagBits, kDimBits);
}

TEST(VoxelMemoryConfig, OrganisationOtherThanTheModelsIsAnError) {
  SdramMemoryConfig config;
  config.organisation = MemoryOrganisation::Cubic8;
  EXPECT_THROW(construct<Vdmvr_voxel_memory_dimm4>(config), dmvr::Error);
  EXPECT_THROW(construct<Vdmvr_voxel_memory_cubic64>(config), dmvr::Error);
  config.organisation = MemoryOrganisation::Dimm4;
  EXPECT_THROW(construct<Vdmvr_voxel_memory>(config), dmvr::Error);
  config.organisation = MemoryOrganisation::Cubic64;
  EXPECT_THROW(construct<Vdmvr_voxel_memory>(config), dmvr::Error);
  EXPECT_NO_THROW(construct<Vdmvr_voxel_memory_cubic64>(config));
  config.organisation = MemoryOrganisation::Linear;
  EXPECT_THROW(construct<Vdmvr_voxel_memory>(config), dmvr::Error);
  config.bank_map = BankMap::Xy;
  EXPECT_THROW(construct<Vdmvr_voxel_memory_linear>(config), dmvr::Error);
  config.bank_map = BankMap::Linear;
  EXPECT_NO_THROW(construct<Vdmvr_voxel_memory_linear>(config));
}

const std::vector<dmvr::sim::TrafficProfile> kTraffic = {dmvr::unit::kTrafficProfiles[0],
                                                         dmvr::unit::kTrafficProfiles[3],
                                                         dmvr::unit::kTrafficProfiles[4]};

INSTANTIATE_TEST_SUITE_P(Mem, VoxelMemory,
                         testing::Combine(testing::ValuesIn(kRtlPoints), testing::ValuesIn(kCases),
                                          testing::ValuesIn(kTraffic)),
                         dmvr::unit::ParamName());
INSTANTIATE_TEST_SUITE_P(MemLinear, VoxelMemory,
                         testing::Combine(testing::ValuesIn(points_of(kRtlPoints,
                                                                      MemoryOrganisation::Linear)),
                                          testing::Values(kLines16), testing::ValuesIn(kTraffic)),
                         dmvr::unit::ParamName());
INSTANTIATE_TEST_SUITE_P(MemCubic64, VoxelMemory,
                         testing::Combine(testing::ValuesIn(points_of(kRtlPoints,
                                                                      MemoryOrganisation::Cubic64)),
                                          testing::Values(kTall), testing::ValuesIn(kTraffic)),
                         dmvr::unit::ParamName());
#ifdef DMVR_NETLIST
INSTANTIATE_TEST_SUITE_P(MemNetlist, VoxelMemory,
                         testing::Combine(testing::ValuesIn(kNetlistPoints),
                                          testing::ValuesIn(kCases),
                                          testing::Values(dmvr::unit::kTrafficProfiles[4])),
                         dmvr::unit::ParamName());
#endif

}  // namespace
