// Model throughput at the example scenes' 256x256, one thread and two (the fixed model also with
// space leaping over sub-cubes of 16, 8, 4 and 2), and the displacement scenes' float pass:
//   build/bin/dmvr_bench_render [--benchmark_filter=fixed]
// Wall time per frame and samples per second (counter "samples_per_s"; per core = divided by
// the thread count given as the benchmark's argument).
#include <benchmark/benchmark.h>

#include <functional>
#include <string>

#include "dmvr/fixed_renderer.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "dmvr/surface_render.h"

namespace {

void report(benchmark::State& state, const std::function<dmvr::RenderResult(unsigned)>& frame) {
  uint64_t samples = 0;
  for (auto _ : state) {
    const dmvr::RenderResult r = frame(static_cast<unsigned>(state.range(0)));
    samples += r.stats.samples;
    benchmark::DoNotOptimize(r.image.rgb.data());
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

dmvr::Scene scene_named(const std::string& name) {
  return dmvr::load_scene(std::string(DMVR_ASSETS) + "/scenes/" + name);
}

void float_model(benchmark::State& state, const std::string& name) {
  const dmvr::Scene scene = scene_named(name);
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(volume, scene.volume.gradient);
  const dmvr::FloatRenderer renderer(scene, fv);
  report(state, [&](unsigned threads) { return renderer.render({}, threads); });
}

void fixed_frames(benchmark::State& state, const dmvr::Scene& scene) {
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  const dmvr::FixedVolume xv =
      dmvr::prepare_fixed_volume(volume, scene.volume.gradient, dmvr::kDefaultFormats);
  const dmvr::FixedRenderer renderer(scene, volume, xv, dmvr::kDefaultFormats);
  report(state, [&](unsigned threads) { return renderer.render({}, threads); });
}

void fixed_model(benchmark::State& state, const std::string& name) {
  fixed_frames(state, scene_named(name));
}

// With space leaping over sub-cubes of `size` (the same image, fewer samples composited).
void fixed_model_leaping(benchmark::State& state, const std::string& name, int size) {
  dmvr::Scene scene = scene_named(name);
  scene.hardware.space_leaping = true;
  scene.hardware.subcube_size = size;
  fixed_frames(state, scene);
}

#define DMVR_BENCH(model, label, file)                                                  \
  BENCHMARK_CAPTURE(model, label, std::string(file))                                    \
      ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
DMVR_BENCH(float_model, neghip_persp, "volume_neghip_persp.json")
DMVR_BENCH(float_model, headsq_mip, "volume_headsq_mip.json")
DMVR_BENCH(fixed_model, neghip_persp, "volume_neghip_persp.json")
#define DMVR_BENCH_LEAP(label, file, size)                                                 \
  BENCHMARK_CAPTURE(fixed_model_leaping, label, std::string(file), size)                   \
      ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
DMVR_BENCH_LEAP(neghip_persp_16, "volume_neghip_persp.json", 16)
DMVR_BENCH_LEAP(neghip_persp_8, "volume_neghip_persp.json", 8)
DMVR_BENCH_LEAP(neghip_persp_4, "volume_neghip_persp.json", 4)
DMVR_BENCH_LEAP(neghip_persp_2, "volume_neghip_persp.json", 2)
DMVR_BENCH(fixed_model, headsq_mip, "volume_headsq_mip.json")
DMVR_BENCH(float_model, default, "default.json")
DMVR_BENCH(fixed_model, default, "default.json")

// Scan displacement (the float or fixed unit) and the second pass, the map and base loaded
// once; the counter "triangles_per_s" counts the displaced mesh's triangles.
void displacement(benchmark::State& state, const std::string& name, dmvr::ScanModel model) {
  const dmvr::Scene scene = scene_named(name);
  const dmvr::SurfaceInputs inputs = dmvr::load_surface(scene);
  std::uint64_t triangles = 0;
  for (auto _ : state) {
    const dmvr::SurfaceResult r = dmvr::render_surface(scene, inputs, model);
    triangles += r.mesh.triangles.size();
    benchmark::DoNotOptimize(r.image.rgb.data());
  }
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(triangles), benchmark::Counter::kIsRate);
}
#define DMVR_BENCH_DISPLACE(label, file, model)                                         \
  BENCHMARK_CAPTURE(displacement, label, std::string(file), dmvr::ScanModel::model)     \
      ->Unit(benchmark::kMillisecond)->UseRealTime();
DMVR_BENCH_DISPLACE(sphere, "displace_sphere.json", floating)
DMVR_BENCH_DISPLACE(sphere_fixed, "displace_sphere.json", fixed)
DMVR_BENCH_DISPLACE(sphere_bump, "displace_sphere_bump.json", floating)
DMVR_BENCH_DISPLACE(helens, "displace_helens.json", floating)
DMVR_BENCH_DISPLACE(helens_fixed, "displace_helens.json", fixed)
DMVR_BENCH_DISPLACE(teapot, "displace_teapot.json", floating)
DMVR_BENCH_DISPLACE(teapot_fixed, "displace_teapot.json", fixed)

}  // namespace

BENCHMARK_MAIN();
