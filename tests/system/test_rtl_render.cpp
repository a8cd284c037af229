// The verilated dmvr_rpu (`rtl`) against the fixed model on every example scene, in every
// configuration verilated into the build (DMVR_RTL_CONFIGS), with the ideal memory in order
// and reordering: every pixel and the architectural counts (rays, samples, terminated rays)
// identical. Then the dmvr program's rtl options as a user runs them: --stats, compare, a
// one-pixel trace, and bad rtl options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dmvr/fixed_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/rpu/rtl_renderer.h"
#include "dmvr/scene_volume.h"
#include "run_dmvr.h"

namespace {

namespace fs = std::filesystem;

// Small images keep CI short; every scene still has rays that miss, graze and terminate.
constexpr int kSize = 32;

std::vector<fs::path> example_scenes() {
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(std::string(DMVR_ASSETS) + "/scenes"))
    scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

TEST(RtlRender, EqualsFixedOnEveryExampleScene) {
  for (const std::string& config : dmvr::rpu::rtl_configs()) {
    const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(config));
    for (const fs::path& scene_file : example_scenes()) {
      dmvr::Scene scene = dmvr::load_scene(scene_file);
      scene.camera.width = scene.camera.height = kSize;
      const dmvr::Volume volume = dmvr::load_scene_volume(scene);
      const dmvr::FixedVolume fv =
          dmvr::prepare_fixed_volume(volume, scene.volume.gradient, formats);
      const dmvr::RenderResult fixed = dmvr::FixedRenderer(scene, volume, fv, formats).render();
      for (const bool reorder : {false, true}) {
        SCOPED_TRACE(scene_file.stem().string() + " / " + config +
                     (reorder ? " / reordering memory" : " / in-order memory"));
        dmvr::rpu::RtlOptions options;
        options.config = config;
        options.memory_reorder = reorder;
        options.memory_latency = reorder ? 12 : 3;
        const dmvr::RenderResult rtl = dmvr::rpu::render_rtl(scene, volume, formats, options);
        ASSERT_TRUE(rtl.stats.hardware.has_value());
        const dmvr::HardwareStats& hw = *rtl.stats.hardware;
        std::printf("%-28s %-7s %-8s cycles %8llu  samples %7llu  %.3f samples/clock\n",
                    scene_file.stem().c_str(), config.c_str(), reorder ? "reorder" : "in-order",
                    static_cast<unsigned long long>(hw.cycles),
                    static_cast<unsigned long long>(rtl.stats.samples),
                    double(rtl.stats.samples) / double(hw.cycles));
        EXPECT_EQ(rtl.image.rgb, fixed.image.rgb);
        EXPECT_EQ(rtl.stats.rays, fixed.stats.rays);
        EXPECT_EQ(rtl.stats.samples, fixed.stats.samples);
        EXPECT_EQ(rtl.stats.terminated_rays, fixed.stats.terminated_rays);
        EXPECT_GT(hw.cycles, rtl.stats.rays);
      }
    }
  }
}

// The SDRAM voxel memory (dmvr_voxel_memory on simulated SDRAMs, the volume downloaded through
// its write port) changes time, never results: every example scene equal to the fixed model in
// both configurations (CAS latency 2 with the linear bank map, 3 with the xy one), with every
// SDRAM rule checked on the way.
TEST(RtlRender, SdramMemoryChangesTimeNeverResults) {
  for (const std::string& config : dmvr::rpu::rtl_configs()) {
    const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(config));
    const bool second = config != dmvr::rpu::rtl_configs().front();
    for (const fs::path& scene_file : example_scenes()) {
      SCOPED_TRACE(scene_file.stem().string() + " / " + config + " / sdram");
      dmvr::Scene scene = dmvr::load_scene(scene_file);
      scene.camera.width = scene.camera.height = kSize;
      const dmvr::Volume volume = dmvr::load_scene_volume(scene);
      const dmvr::FixedVolume fv =
          dmvr::prepare_fixed_volume(volume, scene.volume.gradient, formats);
      const dmvr::RenderResult fixed = dmvr::FixedRenderer(scene, volume, fv, formats).render();
      dmvr::rpu::RtlOptions options;
      options.config = config;
      options.sdram = true;
      options.cas_latency = second ? 3 : 2;
      options.xy_bank_map = second;
      const dmvr::RenderResult rtl = dmvr::rpu::render_rtl(scene, volume, formats, options);
      ASSERT_TRUE(rtl.stats.hardware && rtl.stats.hardware->memory);
      const dmvr::HardwareStats& hw = *rtl.stats.hardware;
      std::uint64_t hits = 0, accesses = 0;
      for (const dmvr::MemoryUnitStats& m : hw.memory->memories) {
        hits += m.row_hits;
        for (const std::uint64_t a : m.bank_accesses) accesses += a;
      }
      std::printf("%-28s %-7s sdram    cycles %8llu  samples %7llu  %.3f samples/clock  "
                  "%.3f page hits\n",
                  scene_file.stem().c_str(), config.c_str(),
                  static_cast<unsigned long long>(hw.cycles),
                  static_cast<unsigned long long>(rtl.stats.samples),
                  double(rtl.stats.samples) / double(hw.cycles), double(hits) / double(accesses));
      EXPECT_EQ(rtl.image.rgb, fixed.image.rgb);
      EXPECT_EQ(rtl.stats.rays, fixed.stats.rays);
      EXPECT_EQ(rtl.stats.samples, fixed.stats.samples);
      EXPECT_EQ(rtl.stats.terminated_rays, fixed.stats.terminated_rays);
      EXPECT_GT(hw.memory->load_cycles, 0u);
      EXPECT_GT(accesses, 0u);
    }
  }
}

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
  std::ifstream a(dir_ / "ideal.png", std::ios::binary), b(dir_ / "sdram.png", std::ios::binary);
  EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(a), {},
                         std::istreambuf_iterator<char>(b), {}))
      << "the sdram image differs from the ideal memory's";
  nlohmann::json stats;
  std::ifstream(dir_ / "stats.json") >> stats;
  EXPECT_EQ(stats["memory"], "sdram");
  EXPECT_EQ(stats["organisation"], "cubic8");
  ASSERT_EQ(stats["memories"].size(), 8u);
  const double ratio = stats["page_hit_ratio"].get<double>();
  EXPECT_GT(ratio, 0.5);
  EXPECT_LE(ratio, 1.0);
  EXPECT_TRUE(stats["cache_hit_ratio"].is_null());
  EXPECT_GT(stats["frames_per_second_at_100mhz"].get<double>(), 0.0);
  EXPECT_GT(stats["load_cycles"].get<double>(), 0.0);
  std::uint64_t accesses = 0;
  for (const auto& m : stats["memories"]) {
    ASSERT_EQ(m["bank_accesses"].size(), 4u);
    for (const auto& a : m["bank_accesses"]) accesses += a.get<std::uint64_t>();
  }
  EXPECT_EQ(accesses, stats["memory_accesses"].get<std::uint64_t>());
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
      {"render " + scene + " --model rtl --memory sdram --memory-reorder -o " + out,
       "are for --memory ideal"},
      {"render " + scene + " --model rtl --cas-latency 3 -o " + out, "are for --memory sdram"},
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
        "render " + scene + " --model rtl --memory sdram --bank-map zz -o " + out}) {
    SCOPED_TRACE(args);
    const auto r = dmvr::test::run(args);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("not in {"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
