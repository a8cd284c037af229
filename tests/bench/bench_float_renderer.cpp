// Float model throughput on the default scene and on the real example scenes:
//   build/bin/dmvr_bench_float [--benchmark_filter=...]
// Reports wall time per frame and samples per second (counter "samples_per_s").
#include <benchmark/benchmark.h>

#include <string>

#include "dmvr/float_renderer.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"

namespace {

void render_scene(benchmark::State& state, const std::string& name) {
  const dmvr::Scene scene = dmvr::load_scene(std::string(DMVR_ASSETS) + "/scenes/" + name);
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  const dmvr::FloatVolume fv = dmvr::prepare_float_volume(volume, scene.volume.gradient);
  const dmvr::FloatRenderer renderer(scene, fv);
  uint64_t samples = 0;
  for (auto _ : state) {
    const dmvr::RenderResult r = renderer.render({}, static_cast<unsigned>(state.range(0)));
    samples += r.stats.samples;
    benchmark::DoNotOptimize(r.image.rgb.data());
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(render_scene, default, std::string("default.json"))
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(render_scene, neghip_persp, std::string("volume_neghip_persp.json"))
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(render_scene, ml_persp, std::string("volume_ml_persp.json"))
    ->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
