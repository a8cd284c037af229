// The volume a scene names: loaded from its file or made by the synthetic generator.
#pragma once

#include "dmvr/scene.h"
#include "dmvr/volume.h"

namespace dmvr {

Volume load_scene_volume(const Scene& scene);

}  // namespace dmvr
