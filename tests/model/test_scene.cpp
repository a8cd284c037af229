// Scene validation: every example scene parses; every kind of mistake names its key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "dmvr/error.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string error_of(const json& doc) {
  try {
    dmvr::parse_scene(doc, "t.json");
  } catch (const dmvr::Error& e) {
    return e.what();
  }
  return "";
}

const json kMinimal = {{"volume", {{"synthetic", "sphere"}}}};

json with(const json& patch) {
  json doc = kMinimal;
  doc.merge_patch(patch);
  return doc;
}

TEST(Scene, ExampleScenesParse) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(std::string(DMVR_ASSETS) + "/scenes")) {
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(dmvr::load_scene(e.path()));
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(Scene, DefaultsOfAMinimalScene) {
  const dmvr::Scene s = dmvr::parse_scene(kMinimal, "t.json");
  EXPECT_EQ(s.volume.synthetic, "sphere");
  EXPECT_EQ(s.camera.projection, dmvr::Projection::perspective);
  EXPECT_EQ(s.camera.width, 256);
  EXPECT_TRUE(s.transfer_function.empty());
  EXPECT_FALSE(s.shading.enabled);
  EXPECT_EQ(s.mode, dmvr::RenderMode::composite);
  EXPECT_EQ(s.early_ray_termination, 1.0);
}

TEST(Scene, ReadsEveryKey) {
  const json doc = json::parse(R"({
    "volume": {"synthetic": "marschner_lobb", "size": [41, 42, 43], "bits": 16, "gradient": "sobel"},
    "camera": {"projection": "parallel", "eye": [1, 2, 3], "target": [4, 5, 6], "up": [0, 0, 1],
               "fov_deg": 45, "width": 17, "height": 9},
    "transfer_function": {"points": [[0, 0,0,0,0], [10, 1,0.5,0.25,0.125]]},
    "shading": {"ambient": 0.1, "diffuse": 0.2, "specular": 0.3, "shininess": 8,
                "light_dir": [0, 1, 0], "gradient_threshold": 2},
    "sampling": {"step": 0.25}, "mode": "mip", "early_ray_termination": 0.5,
    "exact": {"per_ray_view": true, "analytic_specular": true, "transfer_function": true,
              "lighting": true},
    "hardware": {"reflectance_map": true, "space_leaping": false, "subcube_size": 32,
                 "occupancy": "zero_voxels"}})");
  const dmvr::Scene s = dmvr::parse_scene(doc, "t.json");
  EXPECT_EQ(s.volume.size, glm::ivec3(41, 42, 43));
  EXPECT_EQ(s.volume.bits, 16);
  EXPECT_EQ(s.volume.gradient, dmvr::GradientFilter::sobel);
  EXPECT_FALSE(s.camera.has_orbit);
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 0, 1));
  EXPECT_EQ(s.camera.width, 17);
  EXPECT_EQ(s.transfer_function.size(), 2u);
  EXPECT_EQ(s.transfer_function[1].rgba[3], 0.125);
  EXPECT_TRUE(s.shading.enabled);
  EXPECT_EQ(*s.shading.light_dir, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.shading.gradient_threshold, 2.0);
  EXPECT_EQ(s.step, 0.25);
  EXPECT_EQ(s.mode, dmvr::RenderMode::mip);
  EXPECT_TRUE(s.exact.per_ray_view && s.exact.analytic_specular && s.exact.transfer_function &&
              s.exact.lighting);
  EXPECT_TRUE(s.hardware.reflectance_map);
  EXPECT_FALSE(s.hardware.space_leaping);
  EXPECT_EQ(s.hardware.subcube_size, 32);
  EXPECT_TRUE(s.hardware.occupancy_zero);
  EXPECT_TRUE(s.intervals.empty());
  EXPECT_FALSE(s.gradient_modulation);
}

TEST(Scene, ReadsIntervalsAndGradientModulation) {
  const json doc = json::parse(R"({"volume": {"synthetic": "sphere"},
    "transfer_function": {"intervals": [[10, 10, 1, 0, 0, 0.5], [20, 40, 0, 1, 0, 1]],
                          "gradient_modulation": [2, 8]}})");
  const dmvr::Scene s = dmvr::parse_scene(doc, "t.json");
  ASSERT_EQ(s.intervals.size(), 2u);
  EXPECT_EQ(s.intervals[0].lo, 10.0);
  EXPECT_EQ(s.intervals[0].hi, 10.0);
  EXPECT_EQ(s.intervals[1].hi, 40.0);
  EXPECT_EQ(s.intervals[1].rgba[1], 1.0);
  EXPECT_TRUE(s.transfer_function.empty());
  ASSERT_TRUE(s.gradient_modulation);
  EXPECT_EQ(s.gradient_modulation->low, 2.0);
  EXPECT_EQ(s.gradient_modulation->high, 8.0);
}

struct Mistake {
  const char* patch;
  std::vector<std::string> words;
};

TEST(Scene, EveryMistakeNamesItsKey) {
  const std::vector<Mistake> mistakes = {
      {R"({"colour": 1})", {"t.json", "colour", "unknown key"}},
      {R"({"camera": {"orbit": {"azimut": 3}}})", {"camera.orbit.azimut", "unknown key"}},
      {R"({"camera": {"width": 2.5}})", {"camera.width", "integer"}},
      {R"({"camera": {"width": 0}})", {"camera.width", "out of range"}},
      {R"({"camera": {"fov_deg": 180}})", {"camera.fov_deg", "out of range"}},
      {R"({"camera": {"projection": "fisheye"}})", {"camera.projection", "fisheye", "perspective"}},
      {R"({"camera": {"orbit": {"elevation": 90}}})", {"camera.orbit.elevation"}},
      {R"({"camera": {"orbit": {"distance": 0}}})", {"camera.orbit.distance"}},
      {R"({"camera": {"eye": [0, 0, 1]}})", {"camera", "target"}},
      {R"({"camera": {"eye": [0, 0, 1], "target": [0, 0, 1]}})", {"camera.target", "eye"}},
      {R"({"camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 0, 2]}})", {"camera.up", "parallel"}},
      {R"({"camera": {"eye": [0, "x", 1], "target": [0, 0, 0]}})", {"camera.eye", "3 numbers"}},
      {R"({"camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "orbit": {}}})", {"camera", "orbit"}},
      {R"({"transfer_function": {}})", {"transfer_function", "points"}},
      {R"({"transfer_function": {"points": []}})", {"transfer_function.points", "non-empty"}},
      {R"({"transfer_function": {"points": [[0, 1, 1, 1, 1.5]]}})", {"transfer_function.points[0][4]", "out of range"}},
      {R"({"transfer_function": {"points": [[10, 1,1,1,1], [5, 1,1,1,1]]}})", {"transfer_function.points[1][0]", "decrease"}},
      {R"({"transfer_function": {"points": [[-1, 1,1,1,1]]}})", {"transfer_function.points[0][0]"}},
      {R"({"transfer_function": {"points": [[0, 1,1,1,1]], "intervals": [[0, 1, 1,1,1,1]]}})", {"transfer_function", "exactly one"}},
      {R"({"transfer_function": {"intervals": [[5, 4, 1,1,1,1]]}})", {"transfer_function.intervals[0][1]", "below lo"}},
      {R"({"transfer_function": {"intervals": [[5, 6, 1,1,1]]}})", {"transfer_function.intervals[0]", "[lo, hi, r, g, b, a]"}},
      {R"({"transfer_function": {"intervals": [[0,1,1,1,1,1],[0,1,1,1,1,1],[0,1,1,1,1,1],[0,1,1,1,1,1],[0,1,1,1,1,1],[0,1,1,1,1,1],[0,1,1,1,1,1],[0,1,1,1,1,1],[0,1,1,1,1,1]]}})", {"transfer_function.intervals", "at most 8"}},
      {R"({"transfer_function": {"points": [[0, 1,1,1,1]], "gradient_modulation": [5, 5]}})", {"transfer_function.gradient_modulation", "above low"}},
      {R"({"transfer_function": {"points": [[0, 1,1,1,1]], "gradient_modulation": [5]}})", {"transfer_function.gradient_modulation", "[low, high]"}},
      {R"({"transfer_function": {"points": [[0, 1,1,1,1]], "gradient_modulation": [0, 5]}, "mode": "mip"})", {"transfer_function.gradient_modulation", "mip"}},
      {R"({"exact": {"transfer_function": "yes"}})", {"exact.transfer_function", "true or false"}},
      {R"({"shading": {"ambient": "lots"}})", {"shading.ambient", "number"}},
      {R"({"shading": {"light_dir": [0, 0, 0]}})", {"shading.light_dir", "zero"}},
      {R"({"sampling": {"step": 0}})", {"sampling.step", "out of range"}},
      {R"({"mode": "xray"})", {"mode", "xray", "composite"}},
      {R"({"early_ray_termination": 0})", {"early_ray_termination", "out of range"}},
      {R"({"early_ray_termination": 1.5})", {"early_ray_termination", "out of range"}},
      {R"({"exact": {"per_ray_view": 1}})", {"exact.per_ray_view", "true or false"}},
      {R"({"hardware": {"pipelines": 4}})", {"hardware.pipelines", "unknown key"}},
      {R"({"hardware": {"reflectance_map": true}})", {"hardware.reflectance_map", "shading"}},
      {R"({"hardware": {"space_leaping": true, "subcube_size": 12}})", {"hardware.subcube_size", "power of 2"}},
      {R"({"hardware": {"subcube_size": 1}})", {"hardware.subcube_size", "out of range"}},
      {R"({"hardware": {"subcube_size": 8192}})", {"hardware.subcube_size", "out of range"}},
      {R"({"hardware": {"space_leaping": true}, "mode": "mip"})", {"hardware.space_leaping", "mip"}},
      {R"({"hardware": {"occupancy": "empty"}})", {"hardware.occupancy", "zero_voxels"}},
      {R"({"exact": {"lighting": 0}})", {"exact.lighting", "true or false"}},
      {R"({"volume": {"synthetic": "torus"}})", {"volume.synthetic", "torus"}},
      {R"({"volume": {"synthetic": "sphere", "size": 0}})", {"volume.size"}},
      {R"({"volume": {"synthetic": "sphere", "size": [4, 4]}})", {"volume.size"}},
      {R"({"volume": {"synthetic": "sphere", "bits": 12}})", {"volume.bits"}},
      {R"({"volume": {"synthetic": "sphere", "resample": 1}})", {"volume.resample", "[2, 1024]"}},
      {R"({"volume": {"synthetic": "sphere", "resample": [8, 8, 2000]}})", {"volume.resample"}},
      {R"({"volume": {"synthetic": "sphere", "gradient": "magic"}})", {"volume.gradient", "magic"}},
      {R"({"volume": {"synthetic": "sphere", "file": "a.nhdr"}})", {"volume", "exactly one"}},
  };
  for (const Mistake& m : mistakes) {
    SCOPED_TRACE(m.patch);
    const std::string e = error_of(with(json::parse(m.patch)));
    ASSERT_FALSE(e.empty()) << "accepted";
    for (const std::string& w : m.words) EXPECT_NE(e.find(w), std::string::npos) << e;
  }
  EXPECT_NE(error_of(json::array()).find("JSON object"), std::string::npos);
  EXPECT_NE(error_of(json::object()).find("volume"), std::string::npos);
}

// volume.resample: the same box on the new grid; a linear field stays linear.
TEST(Scene, ResampleKeepsTheBoxAndInterpolatesTrilinearly) {
  const dmvr::Scene s = dmvr::parse_scene(
      with(json::parse(R"({"volume": {"resample": [9, 5, 3]}})")), "t.json");
  ASSERT_TRUE(s.volume.resample);
  EXPECT_EQ(*s.volume.resample, glm::ivec3(9, 5, 3));
  EXPECT_EQ(*dmvr::parse_scene(with(json::parse(R"({"volume": {"resample": 7}})")), "t.json")
                 .volume.resample,
            glm::ivec3(7));

  dmvr::Volume v;
  v.dims = {5, 3, 2};
  v.spacing = {1.0, 2.0, 0.5};
  v.bits = 16;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 5; ++x) v.voxels.push_back(static_cast<uint16_t>(100 * x + 30 * y + 7 * z));
  const dmvr::Volume r = dmvr::resample_volume(v, {9, 5, 3});
  EXPECT_EQ(r.bits, 16);
  for (int a = 0; a < 3; ++a)
    EXPECT_DOUBLE_EQ(r.spacing[a] * (r.dims[a] - 1), v.spacing[a] * (v.dims[a] - 1)) << a;
  // Source voxel i sits at output 2i on x and y, 2i on z: the field there is the source's,
  // and in between the mean of its neighbours (linear), rounded.
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 9; ++x)
        EXPECT_EQ(r.at(x, y, z), std::lround(50.0 * x + 15.0 * y + 3.5 * z)) << x << y << z;
  // Onto its own grid, the identity.
  EXPECT_EQ(dmvr::resample_volume(v, v.dims).voxels, v.voxels);
}

TEST(Scene, VolumePathsResolveBesideTheSceneThenInDmvrData) {
  const fs::path dir = fs::temp_directory_path() / "dmvr_scene_paths";
  fs::remove_all(dir);
  fs::create_directories(dir / "scenes");
  fs::create_directories(dir / "data" / "volumes");
  std::ofstream(dir / "scenes" / "here.nhdr") << "x";
  std::ofstream(dir / "data" / "volumes" / "there.nhdr") << "x";
  const json here = {{"volume", {{"file", "here.nhdr"}}}};
  const json there = {{"volume", {{"file", "volumes/there.nhdr"}}}};
  const fs::path scene = dir / "scenes" / "s.json";

  EXPECT_EQ(dmvr::parse_scene(here, scene).volume.file, dir / "scenes" / "here.nhdr");
  unsetenv("DMVR_DATA");
  EXPECT_THROW(dmvr::parse_scene(there, scene), dmvr::Error);
  setenv("DMVR_DATA", (dir / "data").c_str(), 1);
  EXPECT_EQ(dmvr::parse_scene(there, scene).volume.file, dir / "data" / "volumes" / "there.nhdr");
  try {
    dmvr::parse_scene({{"volume", {{"file", "absent.nhdr"}}}}, scene);
    FAIL() << "accepted a missing file";
  } catch (const dmvr::Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.nhdr"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("DMVR_DATA"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Scene, UnreadableFiles) {
  EXPECT_THROW(dmvr::load_scene("/nonexistent/s.json"), dmvr::Error);
  const fs::path bad = fs::temp_directory_path() / "dmvr_bad_scene.json";
  std::ofstream(bad) << "{\"volume\": ";
  try {
    dmvr::load_scene(bad);
    FAIL();
  } catch (const dmvr::Error& e) {
    EXPECT_NE(std::string(e.what()).find("dmvr_bad_scene.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("JSON"), std::string::npos);
  }
  fs::remove(bad);
}

}  // namespace

namespace {

TEST(Scene, SurfaceBlock) {
  const dmvr::Scene s = dmvr::parse_scene(
      json::parse(R"({"surface": {"base": "plane", "divisions": 4, "map": {"synthetic": "step",
                  "size": 8}, "scale": -0.5, "technique": "bump", "color": [1, 0, 0.5]},
                  "shading": {"ambient": 0.3}})"),
      "t.json");
  ASSERT_TRUE(s.surface);
  EXPECT_EQ(s.surface->base, dmvr::SurfaceBase::plane);
  EXPECT_EQ(s.surface->divisions, 4);
  EXPECT_EQ(s.surface->map_synthetic, "step");
  EXPECT_EQ(s.surface->map_size, 8);
  EXPECT_EQ(s.surface->scale, -0.5);
  EXPECT_EQ(s.surface->technique, dmvr::DisplaceTechnique::bump);
  EXPECT_EQ(s.surface->colour, glm::dvec3(1, 0, 0.5));
  EXPECT_TRUE(s.shading.enabled);
  EXPECT_THROW(dmvr::load_scene_volume(s), dmvr::Error);
  const dmvr::Scene d = dmvr::parse_scene(json::parse(R"({"surface": {}})"), "t.json");
  EXPECT_EQ(d.surface->base, dmvr::SurfaceBase::icosphere);
  EXPECT_EQ(d.surface->technique, dmvr::DisplaceTechnique::scan);
}

TEST(Scene, SurfaceMistakesNameTheirKey) {
  struct Mistake {
    const char* doc;
    std::vector<std::string> words;
  };
  const std::vector<Mistake> mistakes = {
      {R"({"surface": {}, "volume": {"synthetic": "sphere"}})", {"exactly one", "surface"}},
      {R"({"surface": {}, "transfer_function": {"points": [[0, 1, 1, 1, 1]]}})",
       {"transfer_function", "volume key"}},
      {R"({"surface": {}, "mode": "mip"})", {"mode", "volume key"}},
      {R"({"surface": {"base": "torus"}})", {"surface.base", "torus"}},
      {R"({"surface": {"level": 9}})", {"surface.level", "out of range"}},
      {R"({"surface": {"divisions": 4}})", {"surface.divisions", "plane"}},
      {R"({"surface": {"base": "plane", "level": 2}})", {"surface.level", "icosphere"}},
      {R"({"surface": {"map": {"synthetic": "noise"}}})", {"surface.map.synthetic", "noise"}},
      {R"({"surface": {"map": {"file": "no_such_map.png"}}})", {"surface.map.file", "no_such"}},
      {R"({"surface": {"map": {}}})", {"surface.map", "exactly one"}},
      {R"({"surface": {"map": {"synthetic": "waves", "size": 0}}})", {"surface.map.size"}},
      {R"({"surface": {"scale": 11}})", {"surface.scale", "out of range"}},
      {R"({"surface": {"technique": "tessellate"}})", {"surface.technique", "tessellate"}},
      {R"({"surface": {"texture_interpolation": "affine"}})",
       {"surface.texture_interpolation", "affine"}},
      {R"({"surface": {"color": [2, 0, 0]}})", {"surface.color", "[0, 1]"}},
      {R"({"surface": {"colour": [1, 0, 0]}})", {"surface.colour", "unknown key"}},
  };
  for (const Mistake& m : mistakes) {
    SCOPED_TRACE(m.doc);
    const std::string e = error_of(json::parse(m.doc));
    ASSERT_FALSE(e.empty()) << "accepted";
    for (const std::string& w : m.words) EXPECT_NE(e.find(w), std::string::npos) << e;
  }
}

}  // namespace
