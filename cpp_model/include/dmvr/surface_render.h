// dmvr::render_surface: a displacement scene (DESIGN §5, §6) from its surface block to an image:
// the base surface and the map, the camera as a clip transform, then either bump mapping (the
// base rasterised with Blinn's normals) or scan displacement followed by the second pass (the
// displaced mesh, normals recomputed from it, rasterised), or the dense reference.
#pragma once

#include "dmvr/image.h"
#include "dmvr/mesh.h"
#include "dmvr/scan_displace.h"
#include "dmvr/scene.h"
#include "dmvr/view.h"

namespace dmvr {

TriangleMesh make_base_surface(const SurfaceSpec& surface, const DisplacementMap& map);
DisplacementMap load_surface_map(const SurfaceSpec& surface);

// The scene's camera around the surface's bounding sphere (its base's, widened by |scale|):
// perspective with near and far planes tangent to the sphere (the near plane no closer than
// 1/1000 of its radius), or parallel.
ClipCamera make_clip_camera(const View& view);
View make_surface_view(const Scene& scene, const TriangleMesh& base);

// The accuracy reference of a displaced surface: each base triangle split uniformly into n²
// with n twice its longest screen edge in pixels (1..2048), every vertex at P + d·scale·N of its
// own barycentric point (N interpolated, not renormalised: the surface scan displacement
// samples), normals from the tessellation. Triangles wholly nearer than the near plane are
// left out.
TriangleMesh reference_surface(const TriangleMesh& base, const DisplacementMap& map,
                               double scale, const ClipCamera& camera);

// What a frame reads, loaded once: the map, the base surface and the camera.
struct SurfaceInputs {
  DisplacementMap map;
  TriangleMesh base;
  View view;
  ClipCamera camera;
};
SurfaceInputs load_surface(const Scene& scene);

struct SurfaceResult {
  Image image;
  TriangleMesh mesh;  // world space: the displaced mesh, or the base for bump mapping
  ScanStats scan;     // zero unless scan
  double wall_seconds = 0.0;  // the frame: scan (or tessellation) and rasteriser, not loading
};

// The model of the scan unit; bump mapping, the reference and the second pass are float in
// all. rtl runs the fixed model's geometry stage and join around `rtl_unit`, the RTL's unit.
enum class ScanModel { floating, fixed, rtl };

SurfaceResult render_surface(const Scene& scene, const SurfaceInputs& inputs,
                             ScanModel model = ScanModel::floating,
                             const FixedScanUnit& rtl_unit = {});
SurfaceResult render_surface(const Scene& scene,
                             ScanModel model = ScanModel::floating);  // loads, then renders

}  // namespace dmvr
