// dmvr::TransferFunction: density (stored units) to RGBA, piecewise linear between the scene's
// points and clamped outside them (DESIGN §6). Alpha is the opacity of one sample at step 1.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dmvr/scene.h"

namespace dmvr {

using Rgba = std::array<double, 4>;

class TransferFunction {
 public:
  // Without points: a grey ramp from transparent black at 0 to opaque white at max_stored.
  TransferFunction(const std::vector<TransferPoint>& points, double max_stored);
  Rgba operator()(double density) const;

 private:
  std::vector<TransferPoint> points_;
};

// Opacity of one sample at the given step: 1 - (1 - alpha)^step.
double correct_opacity(double alpha, double step);

// The classification table the host loads (docs/interfaces.md §8.5), in double precision:
// 2^index_bits entries, entry j the function at stored density j·range/(2^index_bits - 1) with
// its opacity corrected for `step` (none for MIP). Both models read it: the fixed host rounds
// the entries, the float model looks them up as the hardware does.
class TransferTable {
 public:
  TransferTable(const TransferFunction& tf, int index_bits, int64_t range, double step, bool mip);
  // The table position (in entries) of a stored density.
  double position(double density) const { return density * entries_per_stored_; }
  // At a table position: the nearest entry, or (interpolate) linear between the two around it.
  Rgba lookup(double position, bool interpolate) const;
  const std::vector<Rgba>& entries() const { return entries_; }

 private:
  std::vector<Rgba> entries_;
  double entries_per_stored_;
};

// Interval classification (docs/interfaces.md §8.5): the first interval that the densities
// between the previous sample and this one ([lo, hi], stored units) touch, its opacity corrected
// for `step` (none for MIP); transparent black when none does.
Rgba classify_intervals(const std::vector<ClassInterval>& intervals, double lo, double hi,
                        double step, bool mip);

// Gradient-magnitude modulation factor in [0, 1]; 1 without modulation.
double modulation(const std::optional<GradientModulation>& m, double gradient_magnitude);

}  // namespace dmvr
