#include "dmvr/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "dmvr/error.h"

namespace dmvr {
namespace {

std::vector<double> luma(const Image& im) {
  std::vector<double> y(static_cast<std::size_t>(im.width) * im.height);
  for (std::size_t p = 0; p < y.size(); ++p)
    y[p] = 0.299 * im.rgb[p * 3] + 0.587 * im.rgb[p * 3 + 1] + 0.114 * im.rgb[p * 3 + 2];
  return y;
}

// Mean SSIM over 8x8 windows stepped by 4 pixels (the whole image if it is smaller).
double mean_ssim(const Image& a, const Image& b) {
  const std::vector<double> ya = luma(a), yb = luma(b);
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
  const int win_x = std::min(8, a.width), win_y = std::min(8, a.height);
  double sum = 0.0;
  int windows = 0;
  for (int y0 = 0; y0 + win_y <= a.height; y0 += 4)
    for (int x0 = 0; x0 + win_x <= a.width; x0 += 4) {
      double ma = 0, mb = 0, vaa = 0, vbb = 0, vab = 0;
      const double n = static_cast<double>(win_x) * win_y;
      for (int y = y0; y < y0 + win_y; ++y)
        for (int x = x0; x < x0 + win_x; ++x) {
          ma += ya[static_cast<std::size_t>(y) * a.width + x];
          mb += yb[static_cast<std::size_t>(y) * a.width + x];
        }
      ma /= n;
      mb /= n;
      for (int y = y0; y < y0 + win_y; ++y)
        for (int x = x0; x < x0 + win_x; ++x) {
          const double da = ya[static_cast<std::size_t>(y) * a.width + x] - ma;
          const double db = yb[static_cast<std::size_t>(y) * a.width + x] - mb;
          vaa += da * da;
          vbb += db * db;
          vab += da * db;
        }
      vaa /= n;
      vbb /= n;
      vab /= n;
      sum += ((2 * ma * mb + c1) * (2 * vab + c2)) /
             ((ma * ma + mb * mb + c1) * (vaa + vbb + c2));
      ++windows;
    }
  return sum / windows;
}

}  // namespace

ImageDifference compare_images(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error("cannot compare a " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                " image with a " + std::to_string(b.width) + "x" + std::to_string(b.height) +
                " one");
  ImageDifference d;
  const std::size_t pixels = static_cast<std::size_t>(a.width) * a.height;
  std::size_t identical = 0, coverage = 0;
  double squared = 0.0;
  for (std::size_t p = 0; p < pixels; ++p) {
    const auto black = [p](const Image& im) {
      return im.rgb[p * 3] == 0 && im.rgb[p * 3 + 1] == 0 && im.rgb[p * 3 + 2] == 0;
    };
    coverage += black(a) != black(b);
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      const int e = std::abs(int(a.rgb[p * 3 + c]) - int(b.rgb[p * 3 + c]));
      same = same && e == 0;
      d.max_error = std::max(d.max_error, e);
      squared += double(e) * e;
    }
    identical += same;
  }
  d.identical_fraction = static_cast<double>(identical) / pixels;
  d.coverage_difference = static_cast<double>(coverage) / pixels;
  if (squared > 0) d.psnr_db = 10.0 * std::log10(255.0 * 255.0 / (squared / (pixels * 3.0)));
  d.ssim = mean_ssim(a, b);
  return d;
}

}  // namespace dmvr
