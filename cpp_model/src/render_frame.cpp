#include "dmvr/render_frame.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace dmvr {

RenderResult render_frame(int width, int height, unsigned threads, const Progress& progress,
                          const std::function<PixelResult(int px, int py)>& pixel) {
  const auto start = std::chrono::steady_clock::now();
  RenderResult result{Image(width, height), {}};
  std::vector<uint64_t> row_samples(height, 0), row_skipped(height, 0), row_terminated(height, 0);
  std::atomic<int> next_row{0}, rows_done{0};

  auto worker = [&] {
    for (int y; (y = next_row.fetch_add(1)) < height;) {
      for (int x = 0; x < width; ++x) {
        const PixelResult p = pixel(x, y);
        std::copy(p.rgb.begin(), p.rgb.end(), result.image.pixel(x, y));
        row_samples[y] += p.samples;
        row_skipped[y] += p.skipped;
        row_terminated[y] += p.terminated;
      }
      rows_done.fetch_add(1);
    }
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned i = 0; i < threads; ++i) pool.emplace_back(worker);
  while (progress && rows_done.load() < height) {
    progress(rows_done.load(), height);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : pool) t.join();
  if (progress) progress(height, height);

  result.stats.rays = static_cast<uint64_t>(width) * height;
  for (int y = 0; y < height; ++y) {
    result.stats.samples += row_samples[y];
    result.stats.skipped_samples += row_skipped[y];
    result.stats.terminated_rays += row_terminated[y];
  }
  result.stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace dmvr
