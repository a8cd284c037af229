// dmvr::Scene: a scene file (DESIGN §6) parsed and validated. Every key is checked: an unknown
// key, a wrong type or an out-of-range value is a dmvr::Error naming the file and the key path
// ("scene.json: camera.fov_deg: 200 is out of range (0, 180)").
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace dmvr {

enum class Projection { perspective, parallel };
enum class RenderMode { composite, mip };
enum class GradientFilter { central, sobel };

struct VolumeSource {
  std::filesystem::path file;          // resolved path, empty for synthetic volumes
  std::string synthetic;               // "sphere", "phantom", "marschner_lobb" or empty
  glm::ivec3 size{64, 64, 64};         // synthetic only
  int bits = 8;                        // synthetic only
  std::optional<glm::ivec3> resample;  // trilinear onto this grid over the same box
  GradientFilter gradient = GradientFilter::central;
};

struct CameraSpec {
  Projection projection = Projection::perspective;
  // Either an orbit around the box centre or an explicit eye/target/up.
  bool has_orbit = true;
  double azimuth_deg = 30.0, elevation_deg = 20.0, distance = 2.5;
  glm::dvec3 eye{0.0}, target{0.0}, up{0.0, 1.0, 0.0};
  double fov_deg = 30.0;
  int width = 256, height = 256;
};

struct TransferPoint {
  double density;
  std::array<double, 4> rgba;
};

// Interval classification (docs/interfaces.md §8.5): densities in stored units, lo <= hi.
struct ClassInterval {
  double lo, hi;
  std::array<double, 4> rgba;
};
inline constexpr int kMaxClassIntervals = 8;

// Opacity times clamp((|g| - low) / (high - low), 0, 1), |g| in stored units per world unit.
struct GradientModulation {
  double low, high;
};

struct ShadingSpec {
  bool enabled = false;  // without a "shading" block, samples are unshaded
  double ambient = 0.2, diffuse = 0.7, specular = 0.3, shininess = 24.0;
  std::optional<glm::dvec3> light_dir;  // world space, towards the light; none = headlight
  double gradient_threshold = 1.0;      // |g| below this (stored units per world unit): ambient
};

// The float model's exact variants of what the hardware approximates (DESIGN §1).
struct ExactSwitches {
  bool per_ray_view = false;       // V from each ray instead of one per frame
  bool analytic_specular = false;  // pow() instead of the specular power table
  bool transfer_function = false;  // the piecewise-linear function instead of the table
  bool lighting = false;           // direct Phong instead of the reflectance map
  // Every switch on: the algorithm without the hardware's approximations.
  static constexpr ExactSwitches all() { return {true, true, true, true}; }
};

// Options of the hardware that change its algorithm (the `hardware` block).
struct HardwareOptions {
  bool reflectance_map = false;  // illumination from a cube map indexed by the normal
  bool space_leaping = false;    // leap over empty sub-cubes (the image is the same)
  int subcube_size = 16;         // voxels per axis of a sub-cube, a power of 2
  bool occupancy_zero = false;   // empty sub-cubes are those of zero voxels only
};

enum class SurfaceBase { icosphere, plane, teapot };
// How the scan unit interpolates texture coordinates: perspective-correct (a division per
// point) or linearly in screen space (the approximation that saves the division).
enum class TextureInterpolation { perspective, screen };
// reference: the accuracy reference of both, a dense uniform tessellation (surface_render.h).
enum class DisplaceTechnique { bump, scan, reference };

// A displacement scene's surface (the `surface` block, docs/interfaces.md §12.1).
struct SurfaceSpec {
  SurfaceBase base = SurfaceBase::icosphere;
  int level = 3;       // icosphere: times each triangle of the icosahedron is split into four
  int divisions = 16;  // plane: squares per side; teapot: per side of each patch
  std::filesystem::path patches;  // teapot: the Bézier patch file (resolved)
  // The displacement map: an image file (resolved) or a synthetic map of map_size texels.
  std::filesystem::path map_file;
  std::string map_synthetic = "waves";
  int map_size = 256;
  double scale = 0.1;  // world units of displacement at d = 1; the base's radius is about 1
  DisplaceTechnique technique = DisplaceTechnique::scan;
  TextureInterpolation texture_interpolation = TextureInterpolation::perspective;
  glm::dvec3 colour{0.85, 0.8, 0.75};
};

struct Scene {
  std::filesystem::path path;  // the scene file, for messages
  std::optional<SurfaceSpec> surface;  // a displacement scene; otherwise a volume scene
  VolumeSource volume;
  CameraSpec camera;
  std::vector<TransferPoint> transfer_function;  // empty: ramp over the stored range
  std::vector<ClassInterval> intervals;          // non-empty: interval classification instead
  std::optional<GradientModulation> gradient_modulation;
  ShadingSpec shading;
  double step = 0.5;  // in units of the smallest spacing
  RenderMode mode = RenderMode::composite;
  double early_ray_termination = 1.0;  // accumulated opacity at which a ray stops
  ExactSwitches exact;
  HardwareOptions hardware;
};

// Parses and validates; resolves the volume path against the scene file, then $DMVR_DATA.
Scene load_scene(const std::filesystem::path& file);
Scene parse_scene(const nlohmann::json& doc, const std::filesystem::path& file);

}  // namespace dmvr
