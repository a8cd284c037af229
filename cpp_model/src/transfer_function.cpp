#include "dmvr/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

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

TransferTable::TransferTable(const TransferFunction& tf, int index_bits, int64_t range,
                             double step, bool mip)
    : entries_(std::size_t{1} << index_bits),
      entries_per_stored_(double(entries_.size() - 1) / double(range)) {
  for (std::size_t j = 0; j < entries_.size(); ++j) {
    entries_[j] = tf(double(j) / entries_per_stored_);
    if (!mip) entries_[j][3] = correct_opacity(entries_[j][3], step);
  }
}

Rgba TransferTable::lookup(double position, bool interpolate) const {
  const double last = double(entries_.size() - 1);
  const double x = std::clamp(position, 0.0, last);
  if (!interpolate) return entries_[static_cast<std::size_t>(std::floor(x + 0.5))];
  const std::size_t j = static_cast<std::size_t>(x);
  if (j + 1 == entries_.size()) return entries_[j];
  const double w = x - double(j);
  Rgba out;
  for (int c = 0; c < 4; ++c) out[c] = entries_[j][c] + w * (entries_[j + 1][c] - entries_[j][c]);
  return out;
}

Rgba classify_intervals(const std::vector<ClassInterval>& intervals, double lo, double hi,
                        double step, bool mip) {
  for (const ClassInterval& i : intervals)
    if (lo <= i.hi && hi >= i.lo) {
      Rgba out = i.rgba;
      if (!mip) out[3] = correct_opacity(out[3], step);
      return out;
    }
  return {0, 0, 0, 0};
}

double modulation(const std::optional<GradientModulation>& m, double gradient_magnitude) {
  if (!m) return 1.0;
  return std::clamp((gradient_magnitude - m->low) / (m->high - m->low), 0.0, 1.0);
}

}  // namespace dmvr
