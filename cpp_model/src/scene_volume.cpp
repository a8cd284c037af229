#include "dmvr/scene_volume.h"

#include "dmvr/synthetic.h"
#include "dmvr/volume_io.h"

namespace dmvr {

Volume load_scene_volume(const Scene& scene) {
  if (!scene.volume.file.empty()) return load_volume(scene.volume.file);
  return make_synthetic(scene.volume.synthetic, scene.volume.size, scene.volume.bits);
}

}  // namespace dmvr
