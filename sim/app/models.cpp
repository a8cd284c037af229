#include "models.h"

#include "dmvr/error.h"
#include "dmvr/fixed_renderer.h"

namespace dmvr {

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> names = {"float", "exact", "fixed", "rtl"};
  return names;
}

const std::vector<std::string>& default_compare_models() {
  static const std::vector<std::string> names = {"float", "exact", "fixed"};
  return names;
}

RenderResult run_model(const std::string& name, const Scene& scene, const Volume& volume,
                       const Formats& formats, const Progress& progress,
                       const rpu::RtlOptions& rtl) {
  if (name == "float" || name == "exact") {
    Scene s = scene;
    if (name == "exact") s.exact = ExactSwitches::all();
    const FloatVolume fv = prepare_float_volume(volume, s.volume.gradient);
    return FloatRenderer(s, fv, formats).render(progress);
  }
  if (name == "fixed") {
    const FixedVolume fv = prepare_fixed_volume(volume, scene.volume.gradient, formats);
    return FixedRenderer(scene, volume, fv, formats).render(progress);
  }
  if (name == "rtl") return rpu::render_rtl(scene, volume, formats, rtl, progress);
  throw Error("unknown model '" + name + "'");
}

}  // namespace dmvr
