// The models `dmvr` can run, by name. Each renders a scene's volume into an image and the
// architectural counts; later models (fixed, rtl) register here.
#pragma once

#include <string>
#include <vector>

#include "dmvr/float_renderer.h"
#include "dmvr/formats.h"
#include "dmvr/rpu/rtl_renderer.h"
#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr {

// float: the hardware's algorithm in double precision, with the tables of `formats`.
// exact: float with every exact switch on (per-ray view vector, analytic specular power,
//        continuous transfer function), so `compare --models float,exact` measures the
//        hardware's approximations alone.
// fixed: the bit-exact integer model of the hardware, in the widths of `formats`.
// rtl:   the verilated dmvr_rpu of configuration rtl.config (whose widths `formats` must be),
//        cycle by cycle behind an ideal memory (rpu/rtl_renderer.h).
const std::vector<std::string>& model_names();
// What `dmvr compare` runs without --models: rtl only when asked (it is slow).
const std::vector<std::string>& default_compare_models();
RenderResult run_model(const std::string& name, const Scene& scene, const Volume& volume,
                       const Formats& formats, const Progress& progress,
                       const rpu::RtlOptions& rtl = {});

}  // namespace dmvr
