// Scene parsing: one small reader per JSON object that knows its key path, takes keys one by
// one with their type and range, and rejects whatever keys are left.
#include "dmvr/scene.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "dmvr/displacement_map.h"
#include "dmvr/error.h"

namespace dmvr {
namespace {

using nlohmann::json;

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

class ObjectReader {
 public:
  ObjectReader(const json& object, std::string key_path, std::string file)
      : object_(object), path_(std::move(key_path)), file_(std::move(file)) {
    if (!object_.is_object()) fail(path_.empty() ? "the scene must be a JSON object"
                                                 : "expected an object");
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(path_, what); }
  [[noreturn]] void fail_at(const std::string& key_path, const std::string& what) const {
    throw Error(file_ + ": " + (key_path.empty() ? "" : key_path + ": ") + what);
  }
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  bool has(const std::string& key) const { return object_.contains(key); }

  const json* take(const std::string& key) {
    used_.insert(key);
    auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  double number_value(const json& v, const std::string& at, double lo, double hi,
                      bool lo_open, bool hi_open) const {
    if (!v.is_number()) fail_at(at, "expected a number, got " + v.dump());
    double x = v.get<double>();
    bool below = lo_open ? !(x > lo) : !(x >= lo);
    bool above = hi_open ? !(x < hi) : !(x <= hi);
    if (below || above)
      fail_at(at, format_number(x) + " is out of range " + (lo_open ? "(" : "[") +
                      format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]"));
    return x;
  }

  void number(const std::string& key, double& out, double lo, double hi, bool lo_open = false,
              bool hi_open = false) {
    if (const json* v = take(key)) out = number_value(*v, key_path(key), lo, hi, lo_open, hi_open);
  }

  void integer(const std::string& key, int& out, int lo, int hi) {
    const json* v = take(key);
    if (!v) return;
    if (!v->is_number_integer()) fail_at(key_path(key), "expected an integer, got " + v->dump());
    long long x = v->get<long long>();
    if (x < lo || x > hi)
      fail_at(key_path(key), std::to_string(x) + " is out of range [" + std::to_string(lo) +
                                 ", " + std::to_string(hi) + "]");
    out = static_cast<int>(x);
  }

  void boolean(const std::string& key, bool& out) {
    const json* v = take(key);
    if (!v) return;
    if (!v->is_boolean()) fail_at(key_path(key), "expected true or false, got " + v->dump());
    out = v->get<bool>();
  }

  std::optional<std::string> string(const std::string& key) {
    const json* v = take(key);
    if (!v) return std::nullopt;
    if (!v->is_string()) fail_at(key_path(key), "expected a string, got " + v->dump());
    return v->get<std::string>();
  }

  template <typename Enum>
  void choice(const std::string& key, Enum& out,
              const std::vector<std::pair<std::string, Enum>>& names) {
    auto name = string(key);
    if (!name) return;
    std::string accepted;
    for (const auto& [n, e] : names) {
      if (n == *name) {
        out = e;
        return;
      }
      accepted += (accepted.empty() ? "" : ", ") + n;
    }
    fail_at(key_path(key), "'" + *name + "' is not one of " + accepted);
  }

  glm::dvec3 vec3(const json& v, const std::string& at) const {
    if (!v.is_array() || v.size() != 3) fail_at(at, "expected an array of 3 numbers");
    glm::dvec3 r;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number()) fail_at(at, "expected an array of 3 numbers");
      r[i] = v[i].get<double>();
      if (!std::isfinite(r[i])) fail_at(at, "values must be finite");
    }
    return r;
  }

  std::optional<glm::dvec3> vec3(const std::string& key) {
    const json* v = take(key);
    if (!v) return std::nullopt;
    return vec3(*v, key_path(key));
  }

  ObjectReader child(const std::string& key) {
    const json* v = take(key);
    static const json empty = json::object();
    return ObjectReader(v ? *v : empty, key_path(key), file_);
  }

  // Every key not taken is unknown.
  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it)
      if (!used_.count(it.key())) fail_at(key_path(it.key()), "unknown key");
  }

  const std::string& file() const { return file_; }

 private:
  const json& object_;
  std::string path_;
  std::string file_;
  std::set<std::string> used_;
};

std::filesystem::path resolve_data_path(const std::string& name, const std::filesystem::path& scene,
                                        const std::string& at, const ObjectReader& r) {
  std::filesystem::path p(name);
  if (p.is_absolute()) {
    if (std::filesystem::exists(p)) return p;
    r.fail_at(at, "'" + name + "' does not exist");
  }
  std::filesystem::path beside = scene.parent_path() / p;
  if (std::filesystem::exists(beside)) return beside.lexically_normal();
  const char* data = std::getenv("DMVR_DATA");
  if (data && *data) {
    std::filesystem::path in_data = std::filesystem::path(data) / p;
    if (std::filesystem::exists(in_data)) return in_data.lexically_normal();
  }
  r.fail_at(at, "'" + name + "' found neither beside the scene (" + beside.string() +
                    ") nor in $DMVR_DATA" + (data && *data ? " (" + std::string(data) + ")"
                                                           : " (not set)"));
}

void read_volume(ObjectReader r, VolumeSource& v, const std::filesystem::path& scene) {
  auto file = r.string("file");
  auto synthetic = r.string("synthetic");
  if (file.has_value() == synthetic.has_value())
    r.fail("give exactly one of \"file\" and \"synthetic\"");
  // An integer least..1024, or [x, y, z] of them, at `key`.
  const auto read_dims = [&](const char* key, int least) -> std::optional<glm::ivec3> {
    const json* size = r.take(key);
    if (!size) return std::nullopt;
    const std::string at = r.key_path(key);
    const auto check = [&](const json& n) {
      if (!n.is_number_integer() || n.get<long long>() < least || n.get<long long>() > 1024)
        r.fail_at(at, "expected an integer in [" + std::to_string(least) +
                          ", 1024] or an array of 3 of them");
      return static_cast<int>(n.get<long long>());
    };
    if (!size->is_array()) return glm::ivec3(check(*size));
    if (size->size() != 3) r.fail_at(at, "expected an array of 3 integers");
    return glm::ivec3(check((*size)[0]), check((*size)[1]), check((*size)[2]));
  };
  v.resample = read_dims("resample", 2);
  if (file) {
    v.file = resolve_data_path(*file, scene, r.key_path("file"), r);
  } else {
    static const std::set<std::string> kinds = {"sphere", "phantom", "marschner_lobb"};
    if (!kinds.count(*synthetic))
      r.fail_at(r.key_path("synthetic"),
                "'" + *synthetic + "' is not one of sphere, phantom, marschner_lobb");
    v.synthetic = *synthetic;
    if (const auto size = read_dims("size", 1)) v.size = *size;
    r.integer("bits", v.bits, 8, 16);
    if (v.bits != 8 && v.bits != 16) r.fail_at(r.key_path("bits"), "must be 8 or 16");
  }
  r.choice("gradient", v.gradient, {{"central", GradientFilter::central},
                                    {"sobel", GradientFilter::sobel}});
  r.finish();
}

void read_camera(ObjectReader r, CameraSpec& c) {
  r.choice("projection", c.projection,
           {{"perspective", Projection::perspective}, {"parallel", Projection::parallel}});
  bool explicit_view = r.has("eye") || r.has("target") || r.has("up");
  if (r.has("orbit") && explicit_view) r.fail("give either \"orbit\" or \"eye\"/\"target\"/\"up\"");
  if (explicit_view) {
    c.has_orbit = false;
    auto eye = r.vec3("eye");
    auto target = r.vec3("target");
    if (!eye || !target) r.fail("\"eye\" and \"target\" go together");
    c.eye = *eye;
    c.target = *target;
    if (auto up = r.vec3("up")) c.up = *up;
    if (glm::dvec3 d = c.target - c.eye; d.x == 0 && d.y == 0 && d.z == 0)
      r.fail_at(r.key_path("target"), "equals the eye");
    glm::dvec3 f = c.target - c.eye;
    glm::dvec3 side{f.y * c.up.z - f.z * c.up.y, f.z * c.up.x - f.x * c.up.z,
                    f.x * c.up.y - f.y * c.up.x};
    if (side.x == 0 && side.y == 0 && side.z == 0)
      r.fail_at(r.key_path("up"), "is parallel to the view direction (or zero)");
  } else {
    ObjectReader o = r.child("orbit");
    o.number("azimuth", c.azimuth_deg, -360.0, 360.0);
    o.number("elevation", c.elevation_deg, -90.0, 90.0, true, true);
    o.number("distance", c.distance, 0.0, 1e6, true);
    o.finish();
  }
  r.number("fov_deg", c.fov_deg, 0.0, 180.0, true, true);
  r.integer("width", c.width, 1, 8192);
  r.integer("height", c.height, 1, 8192);
  r.finish();
}

// [x0, x1, ...] of `size` numbers, each checked against its range.
std::vector<double> numbers(const ObjectReader& r, const json& v, const std::string& at,
                            const std::vector<std::pair<double, double>>& ranges,
                            const char* shape) {
  if (!v.is_array() || v.size() != ranges.size()) r.fail_at(at, std::string("expected ") + shape);
  std::vector<double> out;
  for (std::size_t i = 0; i < ranges.size(); ++i)
    out.push_back(r.number_value(v[i], at + "[" + std::to_string(i) + "]", ranges[i].first,
                                 ranges[i].second, false, false));
  return out;
}

void read_transfer_function(ObjectReader r, Scene& scene) {
  const bool has_points = r.has("points"), has_intervals = r.has("intervals");
  if (has_points == has_intervals) r.fail("give exactly one of \"points\" and \"intervals\"");
  const std::string list_key = has_points ? "points" : "intervals";
  const json* list = r.take(list_key);
  const std::string at = r.key_path(list_key);
  if (!list->is_array() || list->empty()) r.fail_at(at, "expected a non-empty array");
  if (has_intervals && list->size() > std::size_t{kMaxClassIntervals})
    r.fail_at(at, "at most " + std::to_string(kMaxClassIntervals) + " intervals");
  const std::pair<double, double> density{0.0, 65535.0}, unit{0.0, 1.0};
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string pat = at + "[" + std::to_string(i) + "]";
    if (has_points) {
      const std::vector<double> v = numbers(r, (*list)[i], pat, {density, unit, unit, unit, unit},
                                            "[density, r, g, b, a]");
      if (!scene.transfer_function.empty() && v[0] < scene.transfer_function.back().density)
        r.fail_at(pat + "[0]", "densities must not decrease");
      scene.transfer_function.push_back({v[0], {v[1], v[2], v[3], v[4]}});
    } else {
      const std::vector<double> v = numbers(
          r, (*list)[i], pat, {density, density, unit, unit, unit, unit}, "[lo, hi, r, g, b, a]");
      if (v[1] < v[0]) r.fail_at(pat + "[1]", "hi must not be below lo");
      scene.intervals.push_back({v[0], v[1], {v[2], v[3], v[4], v[5]}});
    }
  }
  if (const json* m = r.take("gradient_modulation")) {
    const std::string mat = r.key_path("gradient_modulation");
    const std::vector<double> v = numbers(r, *m, mat, {{0.0, 1e9}, {0.0, 1e9}}, "[low, high]");
    if (!(v[1] > v[0])) r.fail_at(mat, "high must be above low");
    scene.gradient_modulation = GradientModulation{v[0], v[1]};
  }
  r.finish();
}

void read_shading(ObjectReader r, ShadingSpec& s) {
  s.enabled = true;
  r.number("ambient", s.ambient, 0.0, 1.0);
  r.number("diffuse", s.diffuse, 0.0, 1.0);
  r.number("specular", s.specular, 0.0, 1.0);
  r.number("shininess", s.shininess, 1.0, 1024.0);
  r.number("gradient_threshold", s.gradient_threshold, 0.0, 1e9);
  if (auto l = r.vec3("light_dir")) {
    if (l->x == 0 && l->y == 0 && l->z == 0) r.fail_at(r.key_path("light_dir"), "is zero");
    s.light_dir = *l;
  }
  r.finish();
}

void read_surface(ObjectReader r, SurfaceSpec& s, const std::filesystem::path& scene) {
  r.choice("base", s.base, {{"icosphere", SurfaceBase::icosphere}, {"plane", SurfaceBase::plane},
                            {"teapot", SurfaceBase::teapot}});
  r.integer("level", s.level, 0, 7);
  r.integer("divisions", s.divisions, 1, 1024);
  if (s.base == SurfaceBase::icosphere && r.has("divisions"))
    r.fail_at(r.key_path("divisions"), "is for the plane and the teapot (the icosphere takes "
                                       "\"level\")");
  if (s.base != SurfaceBase::icosphere && r.has("level"))
    r.fail_at(r.key_path("level"), "is for the icosphere (the others take \"divisions\")");
  if (s.base != SurfaceBase::teapot && r.has("patches"))
    r.fail_at(r.key_path("patches"), "is for the teapot");
  if (s.base == SurfaceBase::teapot) {
    const std::string patches = r.string("patches").value_or("meshes/newell_teapot.txt");
    s.patches = resolve_data_path(patches, scene, r.key_path("patches"), r);
  }
  if (r.has("map")) {
    ObjectReader m = r.child("map");
    auto file = m.string("file");
    auto synthetic = m.string("synthetic");
    if (file.has_value() == synthetic.has_value())
      m.fail("give exactly one of \"file\" and \"synthetic\"");
    if (file) {
      s.map_file = resolve_data_path(*file, scene, m.key_path("file"), m);
      s.map_synthetic.clear();
      if (m.has("size")) m.fail_at(m.key_path("size"), "is for synthetic maps");
    } else {
      const auto& names = synthetic_displacement_map_names();
      if (std::find(names.begin(), names.end(), *synthetic) == names.end())
        m.fail_at(m.key_path("synthetic"),
                  "'" + *synthetic + "' is not one of " + synthetic_displacement_map_choices());
      s.map_synthetic = *synthetic;
      m.integer("size", s.map_size, 1, 4096);
    }
    m.finish();
  }
  r.number("scale", s.scale, -10.0, 10.0);
  r.choice("technique", s.technique,
           {{"scan", DisplaceTechnique::scan}, {"bump", DisplaceTechnique::bump},
            {"reference", DisplaceTechnique::reference}});
  r.choice("texture_interpolation", s.texture_interpolation,
           {{"perspective", TextureInterpolation::perspective},
            {"screen", TextureInterpolation::screen}});
  if (auto c = r.vec3("color")) {
    for (int k = 0; k < 3; ++k)
      if ((*c)[k] < 0.0 || (*c)[k] > 1.0)
        r.fail_at(r.key_path("color"), "values must be in [0, 1]");
    s.colour = *c;
  }
  r.finish();
}

}  // namespace

Scene parse_scene(const nlohmann::json& doc, const std::filesystem::path& file) {
  Scene scene;
  scene.path = file;
  ObjectReader r(doc, "", file.string());
  if (r.has("surface") == r.has("volume"))
    r.fail("needs exactly one of a \"volume\" and a \"surface\" block");
  if (r.has("camera")) read_camera(r.child("camera"), scene.camera);
  if (r.has("shading")) read_shading(r.child("shading"), scene.shading);
  if (r.has("surface")) {
    for (const char* key : {"transfer_function", "sampling", "mode", "early_ray_termination",
                            "exact", "hardware"})
      if (r.has(key)) r.fail_at(key, "is a volume key; a surface scene does not take it");
    read_surface(r.child("surface"), scene.surface.emplace(), file);
    r.finish();
    return scene;
  }
  read_volume(r.child("volume"), scene.volume, file);
  if (r.has("transfer_function"))
    read_transfer_function(r.child("transfer_function"), scene);
  {
    ObjectReader s = r.child("sampling");
    s.number("step", scene.step, 1.0 / 64.0, 16.0);
    s.finish();
  }
  r.choice("mode", scene.mode, {{"composite", RenderMode::composite}, {"mip", RenderMode::mip}});
  r.number("early_ray_termination", scene.early_ray_termination, 0.0, 1.0, true);
  if (scene.mode == RenderMode::mip && scene.gradient_modulation)
    r.fail_at("transfer_function.gradient_modulation", "has no effect in mode mip");
  {
    ObjectReader e = r.child("exact");
    e.boolean("per_ray_view", scene.exact.per_ray_view);
    e.boolean("analytic_specular", scene.exact.analytic_specular);
    e.boolean("transfer_function", scene.exact.transfer_function);
    e.boolean("lighting", scene.exact.lighting);
    e.finish();
  }
  {
    ObjectReader h = r.child("hardware");
    h.boolean("reflectance_map", scene.hardware.reflectance_map);
    h.boolean("space_leaping", scene.hardware.space_leaping);
    h.integer("subcube_size", scene.hardware.subcube_size, 2, 4096);
    h.choice("occupancy", scene.hardware.occupancy_zero,
             {{"classification", false}, {"zero_voxels", true}});
    h.finish();
    if (!std::has_single_bit(static_cast<unsigned>(scene.hardware.subcube_size)))
      r.fail_at("hardware.subcube_size", std::to_string(scene.hardware.subcube_size) +
                                             " is not a power of 2");
  }
  if (scene.hardware.reflectance_map && !scene.shading.enabled)
    r.fail_at("hardware.reflectance_map", "needs a \"shading\" block");
  if (scene.hardware.space_leaping && scene.mode == RenderMode::mip)
    r.fail_at("hardware.space_leaping", "has no effect in mode mip (it takes every sample)");
  r.finish();
  return scene;
}

Scene load_scene(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open the scene file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    throw Error(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  return parse_scene(doc, file);
}

}  // namespace dmvr
