// Speed of the verilated dmvr_rpu (the rtl model) beside the fixed model, on headsq at 128x128
// and 256x256, one thread each:
//   build/bin/dmvr_bench_rtl [--benchmark_filter=rtl]
// The rtl model with Verilator threads is a build of its own (the fixed model stays on one):
//   cmake -S . -B build-mt -DDMVR_RTL_THREADS=2 && cmake --build build-mt --target dmvr_bench_rtl
// Counters: cycles_per_s (simulated clock cycles per wall second), samples_per_s, and for the
// rtl model samples_per_clock (the hardware's throughput, not the simulator's).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "dmvr/fixed_renderer.h"
#include "dmvr/formats.h"
#include "dmvr/rpu/rtl_renderer.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"

namespace {

dmvr::Scene scene_at(const std::string& name, int size) {
  dmvr::Scene scene = dmvr::load_scene(std::string(DMVR_ASSETS) + "/scenes/" + name);
  scene.camera.width = scene.camera.height = size;
  return scene;
}

void rtl_model(benchmark::State& state, const std::string& name) {
  const dmvr::Scene scene = scene_at(name, static_cast<int>(state.range(0)));
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  std::uint64_t cycles = 0, samples = 0;
  for (auto _ : state) {
    const dmvr::RenderResult r =
        dmvr::rpu::render_rtl(scene, volume, dmvr::kDefaultFormats, dmvr::rpu::RtlOptions{});
    cycles += r.stats.hardware->cycles;
    samples += r.stats.samples;
  }
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(cycles), benchmark::Counter::kIsRate);
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
  state.counters["samples_per_clock"] = static_cast<double>(samples) / static_cast<double>(cycles);
}

void fixed_model(benchmark::State& state, const std::string& name) {
  const dmvr::Scene scene = scene_at(name, static_cast<int>(state.range(0)));
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  const dmvr::FixedVolume xv =
      dmvr::prepare_fixed_volume(volume, scene.volume.gradient, dmvr::kDefaultFormats);
  const dmvr::FixedRenderer renderer(scene, volume, xv, dmvr::kDefaultFormats);
  std::uint64_t samples = 0;
  for (auto _ : state) samples += renderer.render({}, 1).stats.samples;
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

#define DMVR_BENCH(model, label, file)                                                  \
  BENCHMARK_CAPTURE(model, label, std::string(file))                                    \
      ->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
DMVR_BENCH(rtl_model, headsq_interval_persp, "volume_headsq_interval_persp.json")
DMVR_BENCH(fixed_model, headsq_interval_persp, "volume_headsq_interval_persp.json")
DMVR_BENCH(rtl_model, headsq_mip, "volume_headsq_mip.json")
DMVR_BENCH(fixed_model, headsq_mip, "volume_headsq_mip.json")

}  // namespace

BENCHMARK_MAIN();
