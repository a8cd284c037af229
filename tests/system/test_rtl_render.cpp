// The verilated dmvr_rpu (`rtl`) against the fixed model on every example scene, in every
// configuration verilated into the build (DMVR_RTL_CONFIGS), with the ideal memory in order
// and reordering and with 1, 3 (in gangs of 2, bursts of 3) and 32 rays in flight: every pixel
// and the architectural counts (rays, samples, terminated rays) identical; so with space leaping
// (and the samples leaped). Then the dmvr
// program's rtl options as a user runs them: --stats, compare, a one-pixel trace, and bad rtl
// options.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dmvr/error.h"
#include "dmvr/fixed/space_leap.h"
#include "dmvr/fixed_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/rpu/rtl_renderer.h"
#include "dmvr/scene_volume.h"
#include "run_dmvr.h"

namespace {

namespace fs = std::filesystem;

// Small images keep CI short; every scene still has rays that miss, graze and terminate.
constexpr int kSize = 32;

// The share of the memories' word reads served from a word cache or an open row.
double served_ratio(const dmvr::MemoryStats& memory) {
  std::uint64_t served = 0, reads = 0;
  for (const dmvr::MemoryUnitStats& m : memory.memories) {
    served += m.row_hits + m.cache_hits;
    reads += m.cache_hits;
    for (const std::uint64_t a : m.bank_accesses) reads += a;
  }
  return reads ? double(served) / double(reads) : 0.0;
}

// The lines of a text file, and its whole text.
std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}
std::string text_of(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The volume scenes among the examples.
std::vector<fs::path> example_scenes() {
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(std::string(DMVR_ASSETS) + "/scenes"))
    if (!dmvr::load_scene(e.path()).surface) scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

// An example scene at kSize x kSize, its volume, and the fixed model's image of it.
struct Reference {
  dmvr::Scene scene;
  dmvr::Volume volume;
  dmvr::RenderResult fixed;
};
Reference reference(const fs::path& scene_file, const dmvr::Formats& formats) {
  Reference r;
  r.scene = dmvr::load_scene(scene_file);
  r.scene.camera.width = r.scene.camera.height = kSize;
  r.volume = dmvr::load_scene_volume(r.scene);
  const dmvr::FixedVolume fv =
      dmvr::prepare_fixed_volume(r.volume, r.scene.volume.gradient, formats);
  r.fixed = dmvr::FixedRenderer(r.scene, r.volume, fv, formats).render();
  return r;
}

TEST(RtlRender, EqualsFixedOnEveryExampleScene) {
  for (const std::string& config : dmvr::rpu::rtl_configs()) {
    const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(config));
    for (const fs::path& scene_file : example_scenes()) {
      const auto [scene, volume, fixed] = reference(scene_file, formats);
      for (const bool reorder : {false, true}) {
        // One ray; 3 in gangs of 2, 3 beats a turn; 32 interleaved beat by beat.
        for (const dmvr::rpu::RayIssue rays : {dmvr::rpu::RayIssue{1, 0, 1}, {3, 2, 3},
                                               {dmvr::rpu::RAY_SLOTS_MAX, 0, 1}}) {
          SCOPED_TRACE(scene_file.stem().string() + " / " + config +
                       (reorder ? " / reordering memory / " : " / in-order memory / ") +
                       std::to_string(rays.slots) + " ray slots, gangs of " +
                       std::to_string(rays.gang) + ", bursts of " + std::to_string(rays.burst));
          dmvr::rpu::RtlOptions options;
          options.config = config;
          options.memory_reorder = reorder;
          options.memory_latency = reorder ? 4 : 3;
          options.memory_jitter = reorder ? 24 : 0;  // (no jitter: answered in order)
          options.rays = rays;
          const dmvr::RenderResult rtl = dmvr::rpu::render_rtl(scene, volume, formats, options);
          ASSERT_TRUE(rtl.stats.hardware.has_value());
          const dmvr::HardwareStats& hw = *rtl.stats.hardware;
          std::printf("%-28s %-7s %-8s R %2u cycles %8llu  samples %7llu  %.3f samples/clock  "
                      "%llu discarded\n",
                      scene_file.stem().c_str(), config.c_str(), reorder ? "reorder" : "in-order",
                      rays.slots, static_cast<unsigned long long>(hw.cycles),
                      static_cast<unsigned long long>(rtl.stats.samples),
                      double(rtl.stats.samples) / double(hw.cycles),
                      static_cast<unsigned long long>(hw.discarded_samples));
          EXPECT_EQ(rtl.image.rgb, fixed.image.rgb);
          EXPECT_EQ(rtl.stats.rays, fixed.stats.rays);
          EXPECT_EQ(rtl.stats.samples, fixed.stats.samples);
          EXPECT_EQ(rtl.stats.terminated_rays, fixed.stats.terminated_rays);
          EXPECT_EQ(hw.ray_slots, rays.slots);
          EXPECT_EQ(hw.ray_gang, rays.gang);
          EXPECT_EQ(hw.ray_burst, rays.burst);
          EXPECT_GT(hw.cycles, rtl.stats.rays);
        }
      }
    }
  }
}

// Space leaping in RTL equals the fixed model's, on every example scene that composites, in
// every configuration: the image, the counts, the samples leaped and the map's empty
// sub-cubes. Sub-cubes of 16 with 16 rays in flight in gangs of 8 (the default issue); the
// smallest size whose grid the map holds with one ray and a reordering memory; the map of zero
// voxels at 16 with 32 rays interleaved beat by beat. The ranges are downloaded through the
// RPU's port for volumes up to 300,000 voxels and written by the back door above.
TEST(RtlRender, LeapingEqualsFixedOnEveryExampleScene) {
  std::uint64_t skipped = 0;
  for (const std::string& config : dmvr::rpu::rtl_configs()) {
    const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(config));
    for (const fs::path& scene_file : example_scenes()) {
      Reference plain = reference(scene_file, formats);
      if (plain.scene.mode == dmvr::RenderMode::mip) continue;
      const dmvr::FixedVolume fv =
          dmvr::prepare_fixed_volume(plain.volume, plain.scene.volume.gradient, formats);
      int smallest = 2;
      while (dmvr::subcube_grid(fv.dims, std::countr_zero(unsigned(smallest))).entry_bits() >
             int(dmvr::rpu::MAP_ADDR_BITS))
        smallest *= 2;
      struct Run {
        int size;
        bool zero, reorder;
        dmvr::rpu::RayIssue rays;
      };
      for (const Run run : {Run{16, false, false, {16, 8, 8}},
                            Run{smallest, false, true, {1, 0, 1}},
                            Run{16, true, false, {dmvr::rpu::RAY_SLOTS_MAX, 0, 1}}}) {
        dmvr::Scene scene = plain.scene;
        scene.hardware.space_leaping = true;
        scene.hardware.subcube_size = run.size;
        scene.hardware.occupancy_zero = run.zero;
        SCOPED_TRACE(scene_file.stem().string() + " / " + config + " / sub-cubes of " +
                     std::to_string(run.size) + (run.zero ? ", zero voxels" : "") + " / " +
                     std::to_string(run.rays.slots) + " ray slots");
        const dmvr::RenderResult fixed =
            dmvr::FixedRenderer(scene, plain.volume, fv, formats).render();
        dmvr::rpu::RtlOptions options;
        options.config = config;
        options.memory_reorder = run.reorder;
        options.memory_latency = run.reorder ? 4 : 3;
        options.memory_jitter = run.reorder ? 24 : 0;
        options.rays = run.rays;
        const dmvr::Vec3i& n = fv.dims;
        options.back_door = n[0] * n[1] * n[2] > 300000;
        const dmvr::RenderResult rtl =
            dmvr::rpu::render_rtl(scene, plain.volume, formats, options);
        ASSERT_TRUE(rtl.stats.hardware && rtl.stats.leap && fixed.stats.leap);
        const dmvr::HardwareStats& hw = *rtl.stats.hardware;
        std::printf("%-28s %-7s L %4d%s R %2u cycles %8llu (map %5llu, ranges %7llu)  samples "
                    "%7llu  skipped %7llu (no leaping: %7llu samples)\n",
                    scene_file.stem().c_str(), config.c_str(), run.size, run.zero ? " zero" : "",
                    run.rays.slots, static_cast<unsigned long long>(hw.cycles),
                    static_cast<unsigned long long>(hw.map_build_cycles),
                    static_cast<unsigned long long>(hw.ranges_load_cycles),
                    static_cast<unsigned long long>(rtl.stats.samples),
                    static_cast<unsigned long long>(rtl.stats.skipped_samples),
                    static_cast<unsigned long long>(plain.fixed.stats.samples));
        EXPECT_EQ(rtl.image.rgb, fixed.image.rgb);
        EXPECT_EQ(rtl.image.rgb, plain.fixed.image.rgb);
        EXPECT_EQ(rtl.stats.rays, fixed.stats.rays);
        EXPECT_EQ(rtl.stats.samples, fixed.stats.samples);
        EXPECT_EQ(rtl.stats.terminated_rays, fixed.stats.terminated_rays);
        EXPECT_EQ(rtl.stats.skipped_samples, fixed.stats.skipped_samples);
        EXPECT_EQ(rtl.stats.leap->subcubes, fixed.stats.leap->subcubes);
        EXPECT_EQ(rtl.stats.leap->empty_subcubes, fixed.stats.leap->empty_subcubes);
        EXPECT_GT(hw.map_build_cycles, 0u);
        EXPECT_EQ(hw.ranges_load_cycles > 0, !options.back_door);
        skipped += rtl.stats.skipped_samples;
      }
    }
  }
  EXPECT_GT(skipped, 0u);
}

// A grid the RTL's map cannot hold is one error naming the key.
TEST(RtlRender, LeapingRefusesAGridTheMapCannotHold) {
  const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file("default"));
  Reference r = reference(fs::path(DMVR_ASSETS) / "scenes" / "volume_neghip_persp.json", formats);
  r.scene.hardware.space_leaping = true;
  r.scene.hardware.subcube_size = 2;  // 32^3 sub-cubes: 15 bits
  try {
    dmvr::rpu::render_rtl(r.scene, r.volume, formats, {});
    FAIL() << "no error";
  } catch (const dmvr::Error& e) {
    EXPECT_NE(std::string(e.what()).find("hardware.subcube_size 2"), std::string::npos)
        << e.what();
  }
}

// The SDRAM voxel memory (dmvr_voxel_memory on simulated SDRAMs) changes time, never results:
// every example scene equal to the fixed model in every organisation in RTL, the scenes taking
// the configurations in turn (so each organisation sees both, and both variants: in one
// configuration CAS latency 2, the linear bank map, full address FIFOs, one ray in flight and
// the volume downloaded through the write port; in the other 3, the xy map, but for the linear
// baseline, which has none, FIFOs of one word, the word caches, 8 rays in flight in gangs of 4
// and bursts of 8, and the volume loaded by the back door), with every SDRAM rule checked on the
// way.
// One test per organisation, so that ctest runs them side by side (cubic64 takes longest).
class RtlSdram : public testing::TestWithParam<dmvr::MemoryOrganisation> {};

TEST_P(RtlSdram, MemoryChangesTimeNeverResults) {
  const dmvr::MemoryOrganisation organisation = GetParam();
  const std::vector<std::string> configs = dmvr::rpu::rtl_configs();
  const std::vector<fs::path> scenes = example_scenes();
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const fs::path& scene_file = scenes[i];
    const std::string& config = configs[i % configs.size()];
    const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(config));
    const bool first_config = i % configs.size() == 0;
    const auto [scene, volume, fixed] = reference(scene_file, formats);
    const bool second = first_config == (organisation != dmvr::MemoryOrganisation::Cubic8);
    SCOPED_TRACE(scene_file.stem().string() + " / " + config + " / sdram " +
                 dmvr::to_string(organisation));
    dmvr::rpu::RtlOptions options;
    options.config = config;
    options.sdram = true;
    options.organisation = organisation;
    options.cas_latency = second ? 3 : 2;
    options.xy_bank_map = second && organisation != dmvr::MemoryOrganisation::Linear;
    options.address_fifo_limit = second ? 1 : options.address_fifo_limit;
    options.word_cache = second;
    options.back_door = second;
    options.rays = second ? dmvr::rpu::RayIssue{8, 4, 8} : dmvr::rpu::RayIssue{1, 0, 1};
    const dmvr::RenderResult rtl = dmvr::rpu::render_rtl(scene, volume, formats, options);
    ASSERT_TRUE(rtl.stats.hardware && rtl.stats.hardware->memory);
    const dmvr::HardwareStats& hw = *rtl.stats.hardware;
    const double served = served_ratio(*hw.memory);
    std::printf("%-28s %-7s %-7s cycles %8llu  samples %7llu  %.3f samples/clock  "
                "%.3f from a cache or an open row\n",
                scene_file.stem().c_str(), config.c_str(),
                dmvr::to_string(organisation).c_str(),
                static_cast<unsigned long long>(hw.cycles),
                static_cast<unsigned long long>(rtl.stats.samples),
                double(rtl.stats.samples) / double(hw.cycles), served);
    EXPECT_EQ(rtl.image.rgb, fixed.image.rgb);
    EXPECT_EQ(rtl.stats.rays, fixed.stats.rays);
    EXPECT_EQ(rtl.stats.samples, fixed.stats.samples);
    EXPECT_EQ(rtl.stats.terminated_rays, fixed.stats.terminated_rays);
    EXPECT_EQ(hw.memory->load_cycles > 0, !second);
    EXPECT_EQ(hw.memory->organisation, dmvr::to_string(organisation));
    std::size_t memories = 8;
    if (organisation == dmvr::MemoryOrganisation::Dimm4) memories = 4;
    if (organisation == dmvr::MemoryOrganisation::Cubic64) memories = 64;
    EXPECT_EQ(hw.memory->memories.size(), memories);
    EXPECT_GT(served, 0.0);
  }
}

// Ray queueing hides the early-ray-termination loop: with more rays in flight fewer samples
// are issued after their ray's stop and the frame takes fewer cycles (the perspective neghip
// scene, whose opaque surface stops most rays, on the ideal memory).
TEST(RtlRender, MoreRaysInFlightDiscardLess) {
  const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file("default"));
  const auto [scene, volume, fixed] =
      reference(fs::path(DMVR_ASSETS) / "scenes" / "volume_neghip_persp.json", formats);
  ASSERT_GT(fixed.stats.terminated_rays, 100u);
  std::uint64_t discarded = 0, cycles = 0;
  for (const unsigned ray_slots : {1u, 4u, dmvr::rpu::RAY_SLOTS_MAX}) {
    dmvr::rpu::RtlOptions options;
    options.rays = {ray_slots, 0, 1};  // interleaved beat by beat
    const dmvr::RenderResult rtl = dmvr::rpu::render_rtl(scene, volume, formats, options);
    const dmvr::HardwareStats& hw = *rtl.stats.hardware;
    std::printf("R %2u: %llu cycles, %llu samples discarded\n", ray_slots,
                static_cast<unsigned long long>(hw.cycles),
                static_cast<unsigned long long>(hw.discarded_samples));
    if (ray_slots > 1) {
      EXPECT_LT(hw.discarded_samples, discarded) << ray_slots << " ray slots";
      EXPECT_LT(hw.cycles, cycles) << ray_slots << " ray slots";
    }
    discarded = hw.discarded_samples;
    cycles = hw.cycles;
  }
}

// Gangs keep the rays in flight at one depth, so their samples share SDRAM rows and cached
// words: 8 rays in flight in gangs of 4 with bursts of 8 are served from a cache or an open row
// more often than 8 rays interleaved beat by beat, and take fewer cycles than those and than one
// ray (the perspective neghip scene at 48x48 on cubic8 SDRAM with the word caches).
TEST(RtlRender, GangsKeepSdramRowsOpen) {
  const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file("default"));
  dmvr::Scene scene =
      dmvr::load_scene(fs::path(DMVR_ASSETS) / "scenes" / "volume_neghip_persp.json");
  scene.camera.width = scene.camera.height = 48;
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  struct Run {
    std::uint64_t cycles = 0;
    double served = 0;  // from a cache or an open row, of the word reads
  };
  const auto run = [&](const dmvr::rpu::RayIssue& rays) {
    dmvr::rpu::RtlOptions options;
    options.sdram = true;
    options.back_door = true;
    options.word_cache = true;
    options.rays = rays;
    const dmvr::HardwareStats hw =
        *dmvr::rpu::render_rtl(scene, volume, formats, options).stats.hardware;
    const Run r{hw.cycles, served_ratio(*hw.memory)};
    std::printf("R %u, gangs of %u, bursts of %u: %llu cycles, %.3f from a cache or an open row\n",
                rays.slots, rays.gang, rays.burst, static_cast<unsigned long long>(r.cycles),
                r.served);
    return r;
  };
  const Run one = run({1, 0, 1}), interleaved = run({8, 0, 1}), gangs = run({8, 4, 8});
  EXPECT_GT(gangs.served, interleaved.served);
  EXPECT_LT(gangs.cycles, interleaved.cycles);
  EXPECT_LT(gangs.cycles, one.cycles);
}

INSTANTIATE_TEST_SUITE_P(Organisations, RtlSdram,
                         testing::ValuesIn(dmvr::rpu::rtl_organisations()),
                         [](const auto& info) { return dmvr::to_string(info.param); });

// A small copy of the perspective neghip scene (its volume path made absolute).
class RtlCli : public dmvr::test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    nlohmann::json scene;
    std::ifstream(std::string(DMVR_ASSETS) + "/scenes/volume_neghip_persp.json") >> scene;
    scene["camera"]["width"] = 24;
    scene["camera"]["height"] = 20;
    const fs::path volume = scene["volume"]["file"].get<std::string>();
    if (volume.is_relative())
      scene["volume"]["file"] =
          (fs::path(DMVR_ASSETS) / "scenes" / volume).lexically_normal().string();
    std::ofstream(scene_file()) << scene.dump(2);
  }
  fs::path scene_file() const { return dir_ / "scene.json"; }
};

TEST_F(RtlCli, RenderWritesImageAndHardwareStats) {
  const auto r = dmvr::test::run("render " + scene_file().string() + " --model rtl -o " +
                                 (dir_ / "out.png").string() + " --stats " +
                                 (dir_ / "stats.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json stats;
  std::ifstream(dir_ / "stats.json") >> stats;
  EXPECT_EQ(stats["model"], "rtl");
  EXPECT_EQ(stats["rays"], 24 * 20);
  EXPECT_GT(stats["cycles"].get<double>(), stats["samples"].get<double>());
  EXPECT_GT(stats["samples_per_clock"].get<double>(), 0.0);
  EXPECT_EQ(stats["stall_cycles"].size(), 8u);
}

TEST_F(RtlCli, SdramStatsAndImageAsTheIdealMemory) {
  const std::string base = "render " + scene_file().string() + " --model rtl -o ";
  const auto ideal = dmvr::test::run(base + (dir_ / "ideal.png").string());
  ASSERT_EQ(ideal.status, 0) << ideal.output;
  const auto sdram = dmvr::test::run(base + (dir_ / "sdram.png").string() +
                                     " --memory sdram --cas-latency 3 --stats " +
                                     (dir_ / "stats.json").string());
  ASSERT_EQ(sdram.status, 0) << sdram.output;
  const auto as_ideal = [&](const std::string& image) {
    std::ifstream a(dir_ / "ideal.png", std::ios::binary), b(dir_ / image, std::ios::binary);
    return std::equal(std::istreambuf_iterator<char>(a), {}, std::istreambuf_iterator<char>(b),
                      {});
  };
  EXPECT_TRUE(as_ideal("sdram.png")) << "the sdram image differs from the ideal memory's";
  nlohmann::json stats;
  std::ifstream(dir_ / "stats.json") >> stats;
  EXPECT_EQ(stats["memory"], "sdram");
  EXPECT_EQ(stats["organisation"], "cubic8");
  ASSERT_EQ(stats["memories"].size(), 8u);
  const double ratio = stats["page_hit_ratio"].get<double>();
  EXPECT_GT(ratio, 0.5);
  EXPECT_LE(ratio, 1.0);
  EXPECT_TRUE(stats["cache_hit_ratio"].is_null());
  EXPECT_EQ(stats["word_cache"], false);
  EXPECT_EQ(stats["cache_hits"], 0);
  EXPECT_GT(stats["frames_per_second_at_100mhz"].get<double>(), 0.0);
  EXPECT_EQ(stats["volume_load"], "write_port");
  EXPECT_GT(stats["load_cycles"].get<double>(), 0.0);
  EXPECT_EQ(stats["address_fifo_limit"], 8);
  const std::uint64_t cycles = stats["cycles"].get<std::uint64_t>();
  std::uint64_t accesses = 0;
  for (const auto& m : stats["memories"]) {
    ASSERT_EQ(m["bank_accesses"].size(), 4u);
    for (const auto& a : m["bank_accesses"]) accesses += a.get<std::uint64_t>();
    // A refresh holds its memory for tRFC (7) cycles at least.
    EXPECT_GE(m["refresh_cycles"].get<std::uint64_t>(), 7 * m["refreshes"].get<std::uint64_t>());
    EXPECT_LT(m["stall_cycles"].get<std::uint64_t>(), cycles);
  }
  EXPECT_EQ(accesses, stats["memory_accesses"].get<std::uint64_t>());
  EXPECT_EQ(stats["word_reads"], accesses);

  // Address FIFOs of one word, the volume by the back door: the same image, no faster.
  const auto step = dmvr::test::run(base + (dir_ / "step.png").string() +
                                    " --memory sdram --cas-latency 3 --address-fifo 1 "
                                    "--back-door --stats " + (dir_ / "step.json").string());
  ASSERT_EQ(step.status, 0) << step.output;
  EXPECT_TRUE(as_ideal("step.png"));
  nlohmann::json step_stats;
  std::ifstream(dir_ / "step.json") >> step_stats;
  EXPECT_EQ(step_stats["address_fifo_limit"], 1);
  EXPECT_EQ(step_stats["volume_load"], "back_door");
  EXPECT_EQ(step_stats["load_cycles"], 0);
  EXPECT_GE(step_stats["cycles"].get<std::uint64_t>(), cycles);

  // The word caches: the same image, some word reads served without the SDRAM. (The reads are
  // not the uncached run's: with another timing, other samples are issued past a ray's end.)
  const auto cached = dmvr::test::run(base + (dir_ / "cache.png").string() +
                                      " --memory sdram --word-cache --stats " +
                                      (dir_ / "cache.json").string());
  ASSERT_EQ(cached.status, 0) << cached.output;
  EXPECT_TRUE(as_ideal("cache.png"));
  nlohmann::json cache_stats;
  std::ifstream(dir_ / "cache.json") >> cache_stats;
  EXPECT_EQ(cache_stats["word_cache"], true);
  const std::uint64_t cache_hits = cache_stats["cache_hits"].get<std::uint64_t>();
  EXPECT_GT(cache_hits, 0u);
  const std::uint64_t reads = cache_stats["word_reads"].get<std::uint64_t>();
  EXPECT_EQ(cache_stats["memory_accesses"].get<std::uint64_t>() + cache_hits, reads);
  EXPECT_DOUBLE_EQ(cache_stats["cache_hit_ratio"].get<double>(),
                   static_cast<double>(cache_hits) / static_cast<double>(reads));
  std::uint64_t per_memory = 0;
  for (const auto& m : cache_stats["memories"]) per_memory += m["cache_hits"].get<std::uint64_t>();
  EXPECT_EQ(per_memory, cache_hits);
}

TEST_F(RtlCli, CompareReportsRtlIdenticalToFixed) {
  const auto r = dmvr::test::run("compare " + scene_file().string() +
                                 " --models rtl,fixed --memory-reorder --json " +
                                 (dir_ / "cmp.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json cmp;
  std::ifstream(dir_ / "cmp.json") >> cmp;
  ASSERT_EQ(cmp["pairs"].size(), 1u);
  EXPECT_EQ(cmp["pairs"][0]["identical_fraction"], 1.0);
  EXPECT_EQ(cmp["stats"]["rtl"]["samples"], cmp["stats"]["fixed"]["samples"]);
}

// A one-pixel trace holds only that ray's cycles: much smaller than the whole frame's.
TEST_F(RtlCli, TracePixelIsSmallerThanTheWholeFrame) {
  const std::string base = "render " + scene_file().string() + " --model rtl -o " +
                           (dir_ / "out.png").string() + " --trace ";
  const auto whole = dmvr::test::run(base + (dir_ / "all.fst").string());
  ASSERT_EQ(whole.status, 0) << whole.output;
  const auto one = dmvr::test::run(base + (dir_ / "pixel.fst").string() + " --trace-pixel 12,10");
  ASSERT_EQ(one.status, 0) << one.output;
  ASSERT_TRUE(fs::exists(dir_ / "pixel.fst"));
  EXPECT_GT(fs::file_size(dir_ / "pixel.fst"), 0u);
  EXPECT_LT(fs::file_size(dir_ / "pixel.fst") * 4, fs::file_size(dir_ / "all.fst"));
}

TEST_F(RtlCli, BadRtlOptionsAreOneErrorWithoutOutput) {
  const std::string out = (dir_ / "bad.png").string();
  const std::string scene = scene_file().string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render " + scene + " --model fixed --trace t.fst -o " + out, "need the rtl model"},
      {"render " + scene + " --model rtl --trace-pixel 1,1 -o " + out, "need --trace"},
      {"render " + scene + " --model rtl --trace " + (dir_ / "t.fst").string() +
           " --trace-pixel 24,0 -o " + out,
       "outside the 24x20 image"},
      {"render " + scene + " --model rtl --trace " + (dir_ / "t.fst").string() +
           " --trace-window 5:5 -o " + out,
       "is empty"},
      {"render " + scene + " --model rtl --trace " + (dir_ / "t.fst").string() +
           " --trace-window 5-9 -o " + out,
       "expected two non-negative integers"},
      {"render " + scene + " --model rtl --config wide -o " + out, "not verilated"},
      {"render " + scene + " --model fixed --memory sdram -o " + out, "need the rtl model"},
      {"render " + scene + " --model fixed --ray-slots 4 -o " + out, "need the rtl model"},
      {"render " + scene + " --model fixed --ray-burst 4 -o " + out, "need the rtl model"},
      {"render " + scene + " --model rtl --ray-slots 4 --ray-gang 5 -o " + out,
       "--ray-gang 5 is more than --ray-slots 4"},
      {"render " + scene + " --model rtl --memory sdram --memory-reorder -o " + out,
       "are for --memory ideal"},
      {"render " + scene + " --model rtl --memory sdram --memory-jitter 4 -o " + out,
       "are for --memory ideal"},
      {"render " + scene + " --model fixed --memory-jitter 4 -o " + out, "need the rtl model"},
      {"render " + scene + " --model rtl --cas-latency 3 -o " + out, "are for --memory sdram"},
      {"render " + scene + " --model rtl --address-fifo 2 -o " + out, "are for --memory sdram"},
      {"render " + scene + " --model rtl --back-door -o " + out, "are for --memory sdram"},
      {"render " + scene + " --model rtl --word-cache -o " + out, "are for --memory sdram"},
      {"render " + scene + " --model rtl --organisation dimm4 -o " + out,
       "are for --memory sdram"},
      {"render " + scene + " --model rtl --memory sdram --organisation linear --bank-map xy -o " +
           out,
       "has no bank map"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const auto r = dmvr::test::run(args);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  // Values outside an option's set are usage errors: CLI11's status and message.
  for (const std::string& args :
       {"render " + scene + " --model rtl --memory sdram --cas-latency 4 -o " + out,
        "render " + scene + " --model rtl --memory dram -o " + out,
        "render " + scene + " --model rtl --memory sdram --bank-map zz -o " + out,
        "render " + scene + " --model rtl --memory sdram --organisation cubic16 -o " + out,
        "render " + scene + " --model rtl --memory sdram --address-fifo 0 -o " + out,
        "render " + scene + " --model rtl --memory sdram --address-fifo 9 -o " + out,
        "render " + scene + " --model rtl --memory-jitter 100001 -o " + out,
        "render " + scene + " --model rtl --ray-slots 0 -o " + out,
        "render " + scene + " --model rtl --ray-slots 33 -o " + out,
        "render " + scene + " --model rtl --ray-gang 33 -o " + out,
        "render " + scene + " --model rtl --ray-burst 0 -o " + out,
        "render " + scene + " --model rtl --ray-burst 256 -o " + out}) {
    SCOPED_TRACE(args);
    const auto r = dmvr::test::run(args);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("not in "), std::string::npos) << r.output;  // set or range
    EXPECT_FALSE(fs::exists(out));
  }
}

// The chapter 5 study script on a tiny run: two views, two memories, one volume; its tables and
// charts appear, every point is a CSV row, the SDRAM's image is the ideal memory's, and a second
// run renders nothing (resumed).
class MemoryStudy : public dmvr::test::TempDirTest {};

TEST_F(MemoryStudy, TinyRunWritesTablesAndResumes) {
  const std::string cmd = "DMVR_BIN=" DMVR_BIN " DMVR_DATA=" DMVR_SHARED_DATA
                          " python3 " DMVR_SCRIPTS "/memory-study --out " + dir_.string() +
                          " --size 10 --views 2 --volumes neghip --memories ideal,cubic8_xy";
  const auto first = dmvr::test::run_command(cmd);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("4 points, 0 already"), std::string::npos) << first.output;
  const std::vector<std::string> lines = lines_of(dir_ / "memory-study" / "results.csv");
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].rfind("volume,view,memory,cycles,", 0), 0u) << lines[0];
  const std::string text = text_of(dir_ / "memory-study.md");
  EXPECT_NE(text.find("| `cubic8_xy` | 2 |"), std::string::npos) << text;
  EXPECT_EQ(text.find("**no**"), std::string::npos) << "an image differs from the ideal's";
  EXPECT_TRUE(fs::exists(dir_ / "memory-study" / "row_misses.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "memory-study" / "speed.svg"));

  const auto again = dmvr::test::run_command(cmd);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("4 points, 4 already"), std::string::npos) << again.output;
  const auto bad = dmvr::test::run_command(cmd + ",cubic9");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("unknown memory 'cubic9'"), std::string::npos) << bad.output;
}

// The chapter 6 study script on a tiny run: one volume, the ideal memory, R = 1 and 4 at one
// view and R = 4 at two, no synthesis; its table and chart appear, every point is a CSV row,
// R = 4's images are R = 1's, and a second run renders nothing.
class RayStudy : public dmvr::test::TempDirTest {};

TEST_F(RayStudy, TinyRunWritesTablesAndResumes) {
  const std::string cmd = "DMVR_BIN=" DMVR_BIN " DMVR_DATA=" DMVR_SHARED_DATA
                          " python3 " DMVR_SCRIPTS "/ray-study --out " + dir_.string() +
                          " --size 10 --views 2 --few-views 1 --volumes neghip --memories ideal"
                          " --rays 1,4 --full-rays 4 --no-synth";
  const auto first = dmvr::test::run_command(cmd);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("3 points, 0 already"), std::string::npos) << first.output;
  const std::vector<std::string> lines = lines_of(dir_ / "ray-study" / "results.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("volume,view,memory,ray_slots,cycles,", 0), 0u) << lines[0];
  const std::string text = text_of(dir_ / "ray-study.md");
  EXPECT_NE(text.find("| 4 | 2 |"), std::string::npos) << text;  // R = 4 over both views
  EXPECT_NE(text.find("| yes |"), std::string::npos) << text;
  EXPECT_EQ(text.find("**no**"), std::string::npos) << "an image differs from R = 1's";
  EXPECT_TRUE(fs::exists(dir_ / "ray-study" / "speed.svg"));

  const auto again = dmvr::test::run_command(cmd);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("3 points, 3 already"), std::string::npos) << again.output;
  const auto bad = dmvr::test::run_command(cmd + " --rays 0");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("rays in flight must be 1..32"), std::string::npos) << bad.output;
}

// The chapter 7 study script on a tiny run: neghip, sub-cubes of 8 and 16 at one view, the
// default size over two views in the fixed model and one in RTL; its tables and charts appear,
// every point is a CSV row, every image (model and RTL, any map) is the view's, and a second
// run renders nothing.
class LeapStudy : public dmvr::test::TempDirTest {};

TEST_F(LeapStudy, TinyRunWritesTablesAndResumes) {
  const std::string cmd = "DMVR_BIN=" DMVR_BIN " DMVR_DATA=" DMVR_SHARED_DATA
                          " python3 " DMVR_SCRIPTS "/leap-study --out " + dir_.string() +
                          " --size 10 --views 2 --rtl-views 1 --volumes neghip --sizes 8,16";
  const auto first = dmvr::test::run_command(cmd);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("8 points, 0 already"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("3 RTL points, 0 already"), std::string::npos) << first.output;
  EXPECT_EQ(lines_of(dir_ / "leap-study" / "results.csv").size(), 9u);
  const std::vector<std::string> rtl = lines_of(dir_ / "leap-study" / "rtl.csv");
  ASSERT_EQ(rtl.size(), 4u);
  EXPECT_EQ(rtl[0].rfind("volume,view,map,subcube_size,cycles,", 0), 0u) << rtl[0];
  const std::string text = text_of(dir_ / "leap-study.md");
  EXPECT_NE(text.find("| neghip | classification |"), std::string::npos) << text;
  EXPECT_NE(text.find("table 7.3"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir_ / "leap-study" / "empty.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "leap-study" / "fps.svg"));

  const auto again = dmvr::test::run_command(cmd);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("8 points, 8 already"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("3 RTL points, 3 already"), std::string::npos) << again.output;
  const auto bad = dmvr::test::run_command(cmd + " --rtl-views 3");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--rtl-views 0..views"), std::string::npos) << bad.output;
}

}  // namespace
