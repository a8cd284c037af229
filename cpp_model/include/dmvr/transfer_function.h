// dmvr::TransferFunction: density (stored units) to RGBA, piecewise linear between the scene's
// points and clamped outside them (DESIGN §6). Alpha is the opacity of one sample at step 1.
#pragma once

#include <array>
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

}  // namespace dmvr
