// The fixed model against the float model on every example scene in every configuration: the
// images must stay recognisably the same (the measured figures are in the issue notes and in
// `dmvr compare`), the architectural counts close, and `--config` must reach the model.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "dmvr/fixed_renderer.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/metrics.h"
#include "dmvr/scene_volume.h"

namespace {

namespace fs = std::filesystem;

TEST(FixedVsFloat, EveryExampleSceneInEveryConfiguration) {
  std::vector<fs::path> scenes, configs;
  for (const auto& e : fs::directory_iterator(std::string(DMVR_ASSETS) + "/scenes"))
    if (!dmvr::load_scene(e.path()).surface) scenes.push_back(e.path());
  for (const auto& e : fs::directory_iterator(dmvr::config_file("default").parent_path()))
    configs.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  std::sort(configs.begin(), configs.end());
  for (const fs::path& scene_file : scenes) {
    dmvr::Scene scene = dmvr::load_scene(scene_file);
    scene.camera.width = scene.camera.height = 96;
    const dmvr::Volume volume = dmvr::load_scene_volume(scene);
    const dmvr::FloatVolume fv = dmvr::prepare_float_volume(volume, scene.volume.gradient);
    for (const fs::path& config_file : configs) {
      SCOPED_TRACE(scene_file.stem().string() + " / " + config_file.stem().string());
      const dmvr::Formats formats = dmvr::load_formats(config_file);
      // The float model with this configuration's tables: the difference is arithmetic.
      const dmvr::RenderResult reference = dmvr::FloatRenderer(scene, fv, formats).render();
      const dmvr::FixedVolume xv =
          dmvr::prepare_fixed_volume(volume, scene.volume.gradient, formats);
      const dmvr::RenderResult fixed = dmvr::FixedRenderer(scene, volume, xv, formats).render();
      const dmvr::ImageDifference d = dmvr::compare_images(fixed.image, reference.image);
      std::printf("%-26s %-8s psnr %6.2f dB  max %3d  ssim %.4f  samples %+.4f%%\n",
                  scene_file.stem().c_str(), config_file.stem().c_str(), d.psnr_db,
                  d.max_error, d.ssim,
                  100.0 * (double(fixed.stats.samples) - double(reference.stats.samples)) /
                      double(reference.stats.samples));
      // Floors well under the measured figures (25-61 dB at 256x256): they catch a broken
      // unit, not a precision trade.
      EXPECT_GT(d.psnr_db, 22.0);
      EXPECT_GT(d.ssim, 0.85);
      EXPECT_EQ(fixed.stats.rays, reference.stats.rays);
      // The lattices agree except where a box boundary falls within the position error; with
      // early ray termination the counts also follow where each model's opacity crosses the
      // threshold, so they are compared only without it.
      if (scene.mode == dmvr::RenderMode::mip || scene.early_ray_termination >= 1.0)
        EXPECT_NEAR(double(fixed.stats.samples), double(reference.stats.samples),
                    0.001 * double(reference.stats.samples));
    }
  }
}

}  // namespace
