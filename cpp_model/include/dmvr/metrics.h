// Image metrics for `dmvr compare` (DESIGN §6): over all pixels and all three channels.
#pragma once

#include <limits>

#include "dmvr/image.h"

namespace dmvr {

struct ImageDifference {
  double identical_fraction = 1.0;  // pixels whose three channels all agree
  int max_error = 0;                // largest channel difference, 0..255
  double psnr_db = std::numeric_limits<double>::infinity();  // peak 255; infinite if identical
  double ssim = 1.0;  // mean SSIM of the luma over 8x8 windows (Wang et al. 2004 constants)
  // Pixels black (0, 0, 0: the background) in exactly one image: silhouettes that differ.
  double coverage_difference = 0.0;
};

// Images of different sizes are a dmvr::Error.
ImageDifference compare_images(const Image& a, const Image& b);

}  // namespace dmvr
