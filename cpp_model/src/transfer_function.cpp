#include "dmvr/transfer_function.h"

#include <algorithm>
#include <cmath>

namespace dmvr {

TransferFunction::TransferFunction(const std::vector<TransferPoint>& points, double max_stored)
    : points_(points) {
  if (points_.empty()) points_ = {{0.0, {0, 0, 0, 0}}, {max_stored, {1, 1, 1, 1}}};
}

Rgba TransferFunction::operator()(double density) const {
  if (density <= points_.front().density) return points_.front().rgba;
  if (density >= points_.back().density) return points_.back().rgba;
  // First point strictly above the density; its predecessor is at or below it.
  auto hi = std::upper_bound(points_.begin(), points_.end(), density,
                             [](double d, const TransferPoint& p) { return d < p.density; });
  auto lo = hi - 1;
  const double w = (density - lo->density) / (hi->density - lo->density);
  Rgba out;
  for (int c = 0; c < 4; ++c) out[c] = lo->rgba[c] + w * (hi->rgba[c] - lo->rgba[c]);
  return out;
}

double correct_opacity(double alpha, double step) {
  return 1.0 - std::pow(1.0 - alpha, step);
}

}  // namespace dmvr
