// The dmvr program as a user runs it: scenes render to images, statistics carry the DESIGN §6
// keys, and bad command lines, scenes and files give one clear error, exit non-zero and
// write nothing.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "dmvr/image.h"

#include "run_dmvr.h"

namespace {

namespace fs = std::filesystem;

using dmvr::test::CommandResult;
using dmvr::test::run;

class Cli : public dmvr::test::TempDirTest {
 protected:
  std::string write_scene(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  bool dir_is_empty_but(const std::string& keep) const {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != keep) return false;
    return true;
  }
};

const std::string kScenes = std::string(DMVR_ASSETS) + "/scenes/";

const char* kSmallScene = R"({
  "volume": {"synthetic": "sphere", "size": 24},
  "camera": {"projection": "parallel", "width": 32, "height": 24},
  "transfer_function": {"points": [[0, 0,0,0,0], [255, 1,1,1,1]]}
})";

TEST_F(Cli, RendersTheDefaultSceneWithStatistics) {
  const CommandResult r = run("render " + kScenes + "default.json -o " + path("out.png") + " --stats " +
                    path("stats.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const dmvr::Image im = dmvr::read_image(path("out.png"));
  EXPECT_EQ(im.width, 256);
  EXPECT_EQ(im.height, 256);
  const auto stats = nlohmann::json::parse(std::ifstream(path("stats.json")));
  for (const char* key : {"wall_seconds", "samples", "rays", "terminated_rays"})
    EXPECT_TRUE(stats.contains(key)) << key;
  EXPECT_EQ(stats["rays"], 256 * 256);
  EXPECT_GT(stats["samples"].get<long>(), 0);
  EXPECT_GT(stats["terminated_rays"].get<long>(), 0);
  int lit = 0;
  for (uint8_t v : im.rgb) lit += v > 0;
  EXPECT_GT(lit, 1000) << "the phantom should be visible";
}

TEST_F(Cli, RendersEveryExampleScene) {
  for (const auto& e : fs::directory_iterator(kScenes)) {
    const std::string name = e.path().stem().string();
    if (name.rfind("volume_", 0) != 0 && name.rfind("displace_", 0) != 0) continue;
    SCOPED_TRACE(name);
    const CommandResult r = run("render " + e.path().string() + " -o " + path(name + ".png"));
    ASSERT_EQ(r.status, 0) << r.output;
    const dmvr::Image im = dmvr::read_image(path(name + ".png"));
    int lit = 0;
    for (uint8_t v : im.rgb) lit += v > 8;
    EXPECT_GT(lit, im.width * im.height / 50) << "almost black";
  }
}

TEST_F(Cli, CompareWritesTheMetricsOfEveryPair) {
  const std::string scene = write_scene("s.json", kSmallScene);
  const CommandResult r = run("compare " + scene + " --models float,exact --json " + path("c.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto doc = nlohmann::json::parse(std::ifstream(path("c.json")));
  ASSERT_EQ(doc["pairs"].size(), 1u);
  for (const char* key : {"identical_fraction", "max_error", "psnr_db"})
    EXPECT_TRUE(doc["pairs"][0].contains(key)) << key;
  // Unshaded, the exact variants change nothing.
  EXPECT_EQ(doc["pairs"][0]["identical_fraction"], 1.0);
  EXPECT_TRUE(doc["pairs"][0]["psnr_db"].is_null());
}

TEST_F(Cli, FixedModelInAConfiguration) {
  const std::string scene = write_scene("s.json", kSmallScene);
  const CommandResult r = run("compare " + scene + " --models fixed,float --config narrow --json " +
                              path("c.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto doc = nlohmann::json::parse(std::ifstream(path("c.json")));
  EXPECT_EQ(doc["stats"]["fixed"]["config"], "narrow");
  EXPECT_GT(doc["pairs"][0]["psnr_db"].get<double>(), 30.0);
  ASSERT_EQ(run("render " + scene + " --model fixed -o " + path("f.png")).status, 0);
  EXPECT_EQ(dmvr::read_image(path("f.png")).width, 32);
}

TEST_F(Cli, CompareAgainstAReferenceImage) {
  const std::string scene = write_scene("s.json", kSmallScene);
  ASSERT_EQ(run("render " + scene + " -o " + path("ref.png")).status, 0);
  const CommandResult r = run("compare " + scene + " --models float --reference " + path("ref.png") +
                    " --json " + path("c.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto doc = nlohmann::json::parse(std::ifstream(path("c.json")));
  EXPECT_EQ(doc["pairs"][0]["a"], "reference");
  EXPECT_EQ(doc["pairs"][0]["max_error"], 0);
}

// Each bad input: exit status, the words the message must contain, and no output written.
struct BadCase {
  std::string name, scene_text, extra_args;
  std::vector<std::string> message_words;
};

TEST_F(Cli, BadInputGivesOneClearErrorAndNoOutput) {
  const std::vector<BadCase> cases = {
      {"unknown_key", R"({"volume": {"synthetic": "sphere"}, "camra": {}})", "", {"camra", "unknown key"}},
      {"wrong_type", R"({"volume": {"synthetic": "sphere"}, "camera": {"width": "wide"}})", "",
       {"camera.width", "integer"}},
      {"out_of_range", R"({"volume": {"synthetic": "sphere"}, "camera": {"fov_deg": 200}})", "",
       {"camera.fov_deg", "out of range"}},
      {"bad_tf", R"({"volume": {"synthetic": "sphere"}, "transfer_function": {"points": [[0,0,0,0]]}})",
       "", {"transfer_function.points[0]"}},
      {"missing_volume_file", R"({"volume": {"file": "no_such.nhdr"}})", "", {"volume.file", "no_such.nhdr"}},
      {"not_json", R"({"volume": )", "", {"s.json", "JSON"}},
      {"no_volume", R"({"camera": {}})", "", {"volume", "surface"}},
      {"surface_and_volume_key", R"({"surface": {}, "sampling": {"step": 1}})", "",
       {"sampling", "volume key"}},
      {"unknown_model", kSmallScene, "--model quantum", {"--model", "quantum"}},
      {"missing_dir", kSmallScene, "--stats /nonexistent/dir/s.json", {"/nonexistent/dir"}},
      {"unknown_config", kSmallScene, "--model fixed --config huge", {"'huge'", "narrow"}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string scene = write_scene("s.json", c.scene_text);
    const CommandResult r = run("render " + scene + " -o " + path("out.png") + " " + c.extra_args);
    EXPECT_EQ(r.status, c.name == "unknown_model" ? 105 : 1) << r.output;  // 105: CLI11 usage
    for (const std::string& w : c.message_words)
      EXPECT_NE(r.output.find(w), std::string::npos) << "message lacks '" << w << "': " << r.output;
    EXPECT_TRUE(dir_is_empty_but("s.json")) << "output written despite the error";
  }
}

// Space leaping: the same image, the map's figures in --stats, and samples + skipped_samples
// the samples without leaping, in the fixed model; the rtl model gives the fixed model's image
// and counts, and the map's build cycles; a grid finer than the RTL's map holds is one error
// naming the key, with no output.
TEST_F(Cli, SpaceLeapingKeepsTheImageAndReportsTheMap) {
  const auto sphere = [&](const std::string& name, int size, const std::string& hardware) {
    return write_scene(name, R"({
      "volume": {"synthetic": "sphere", "size": )" + std::to_string(size) + R"(},
      "camera": {"projection": "parallel", "width": 32, "height": 24},
      "transfer_function": {"points": [[0, 0,0,0,0], [100, 0,0,0,0], [255, 1,1,1,1]]})" +
                                 hardware + "}");
  };
  const std::string leap =
      sphere("leap.json", 24, R"(, "hardware": {"space_leaping": true, "subcube_size": 4})");
  const std::string same = sphere("same.json", 24, "");
  const auto render = [&](const std::string& scene, const std::string& name,
                          const std::string& model) {
    const CommandResult r = run("render " + scene + " --model " + model + " -o " +
                                path(name + ".png") + " --stats " + path(name + "_stats.json"));
    EXPECT_EQ(r.status, 0) << r.output;
    return nlohmann::json::parse(std::ifstream(path(name + "_stats.json")));
  };
  const auto with = render(leap, "leap", "fixed");
  const auto without = render(same, "same", "fixed");
  const auto rtl = render(leap, "rtl", "rtl");
  EXPECT_EQ(dmvr::read_image(path("leap.png")).rgb, dmvr::read_image(path("same.png")).rgb);
  EXPECT_EQ(dmvr::read_image(path("rtl.png")).rgb, dmvr::read_image(path("same.png")).rgb);
  EXPECT_EQ(with["subcube_size"], 4);
  EXPECT_EQ(with["subcubes"], 6 * 6 * 6);
  EXPECT_GT(with["empty_subcubes"].get<long>(), 0);
  EXPECT_LT(with["empty_subcubes"].get<long>(), 6 * 6 * 6);
  EXPECT_GT(with["skipped_samples"].get<long>(), 0);
  EXPECT_EQ(with["samples"].get<long>() + with["skipped_samples"].get<long>(),
            without["samples"].get<long>());
  EXPECT_FALSE(without.contains("skipped_samples"));
  for (const char* key : {"samples", "skipped_samples", "subcubes", "empty_subcubes"})
    EXPECT_EQ(rtl[key], with[key]) << key;
  EXPECT_GT(rtl["map_build_cycles"].get<long>(), 0);
  EXPECT_GT(rtl["ranges_load_cycles"].get<long>(), 24 * 24 * 24);

  const std::string fine =
      sphere("fine.json", 40, R"(, "hardware": {"space_leaping": true, "subcube_size": 2})");
  const CommandResult r = run("render " + fine + " --model rtl -o " + path("fine.png"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("hardware.subcube_size 2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("fine.png")));
}

TEST_F(Cli, ABadVolumeFileIsNamedAndNothingIsWritten) {
  // 4x4x4 bytes promised, 10 delivered.
  std::ofstream(path("bad.nhdr")) << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\n"
                                     "encoding: raw\ndata file: bad.raw\n";
  std::ofstream(path("bad.raw")) << "0123456789";
  const std::string scene = write_scene("s.json", R"({"volume": {"file": "bad.nhdr"}})");
  const CommandResult r = run("render " + scene + " -o " + path("out.png") + " --stats " +
                              path("stats.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("bad.nhdr"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("out.png")));
  EXPECT_FALSE(fs::exists(path("stats.json")));
}

// A displacement scene renders with the float, fixed and rtl models to an image, a PLY mesh of
// the displaced surface and statistics, rtl byte for byte as fixed; the models and options that
// do not apply to it are refused by name, with no output.
TEST_F(Cli, DisplacementSceneWritesImageMeshAndStatistics) {
  const std::string scene = write_scene("d.json", R"({
    "surface": {"base": "icosphere", "level": 2, "map": {"synthetic": "waves", "size": 64},
                "scale": 0.2},
    "camera": {"width": 48, "height": 40, "orbit": {"distance": 4}},
    "shading": {}})");
  const CommandResult r = run("render " + scene + " -o " + path("d.png") + " --mesh " +
                              path("d.ply") + " --stats " + path("d.json.stats"));
  ASSERT_EQ(r.status, 0) << r.output;
  const dmvr::Image im = dmvr::read_image(path("d.png"));
  EXPECT_EQ(im.width, 48);
  int lit = 0;
  for (uint8_t v : im.rgb) lit += v > 8;
  EXPECT_GT(lit, 48 * 40) << "the sphere should cover much of the image";
  const auto stats = nlohmann::json::parse(std::ifstream(path("d.json.stats")));
  EXPECT_EQ(stats["technique"], "scan");
  EXPECT_EQ(stats["base_triangles"], 320);
  EXPECT_GT(stats["emitted_triangles_per_base_triangle"].get<double>(), 2.0);
  // The PLY header announces what the file then holds: 48 bytes per vertex, 13 per face.
  std::ifstream ply(path("d.ply"), std::ios::binary);
  std::string line, header;
  long vertices = -1, faces = -1;
  while (std::getline(ply, line) && line != "end_header") {
    header += line + "\n";
    std::sscanf(line.c_str(), "element vertex %ld", &vertices);
    std::sscanf(line.c_str(), "element face %ld", &faces);
  }
  EXPECT_EQ(vertices, stats["vertices"].get<long>()) << header;
  EXPECT_EQ(faces, stats["triangles"].get<long>()) << header;
  const auto body =
      static_cast<long>(fs::file_size(path("d.ply"))) - static_cast<long>(ply.tellg());
  EXPECT_EQ(body, vertices * 48 + faces * 13);

  const CommandResult fixed = run("render " + scene + " --model fixed -o " + path("f.png") +
                                  " --mesh " + path("f.ply") + " --stats " + path("f.json"));
  ASSERT_EQ(fixed.status, 0) << fixed.output;
  const auto fixed_stats = nlohmann::json::parse(std::ifstream(path("f.json")));
  EXPECT_EQ(fixed_stats["model"], "fixed");
  EXPECT_EQ(fixed_stats["saturated_values"], 0);
  EXPECT_EQ(fixed_stats["base_triangles"], 320);

  // The RTL unit gives the fixed model's mesh and image, byte for byte, and its cycles.
  const CommandResult rtl = run("render " + scene + " --model rtl --memory-latency 5 -o " +
                                path("r.png") + " --mesh " + path("r.ply") + " --stats " +
                                path("r.json"));
  ASSERT_EQ(rtl.status, 0) << rtl.output;
  const auto bytes = [](const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(path("r.ply")), bytes(path("f.ply")));
  EXPECT_EQ(bytes(path("r.png")), bytes(path("f.png")));
  const auto rtl_stats = nlohmann::json::parse(std::ifstream(path("r.json")));
  EXPECT_EQ(rtl_stats["model"], "rtl");
  EXPECT_EQ(rtl_stats["rows"], fixed_stats["rows"]);
  EXPECT_EQ(rtl_stats["scanned_triangles"], fixed_stats["scanned_triangles"]);
  EXPECT_GT(rtl_stats["cycles"].get<double>(), rtl_stats["unit_points"].get<double>());
  EXPECT_EQ(rtl_stats["pipeline"], "unit");
  // With the second pass timed, the same mesh and image; the dual pipeline's cycles lie
  // between the unit's and the single pipeline's, and both have the same fragments.
  std::map<std::string, nlohmann::json> pipeline_stats;
  for (const std::string pipeline : {"single", "dual"}) {
    SCOPED_TRACE(pipeline);
    const CommandResult p = run("render " + scene + " --model rtl --memory-latency 5 --pipeline " +
                                pipeline + " -o " + path("p.png") + " --mesh " + path("p.ply") +
                                " --stats " + path("p.json"));
    ASSERT_EQ(p.status, 0) << p.output;
    EXPECT_EQ(bytes(path("p.ply")), bytes(path("f.ply")));
    EXPECT_EQ(bytes(path("p.png")), bytes(path("f.png")));
    pipeline_stats[pipeline] = nlohmann::json::parse(std::ifstream(path("p.json")));
    EXPECT_EQ(pipeline_stats[pipeline]["pipeline"], pipeline);
    EXPECT_GT(pipeline_stats[pipeline]["fragments"].get<long>(), 100);
  }
  const auto& single = pipeline_stats["single"];
  const auto& dual = pipeline_stats["dual"];
  EXPECT_EQ(single["first_pass_cycles"], rtl_stats["cycles"]);
  EXPECT_GT(single["cycles"].get<long>(), single["first_pass_cycles"].get<long>());
  EXPECT_LT(dual["cycles"].get<long>(), single["cycles"].get<long>());
  EXPECT_GT(dual["cycles"].get<long>(), rtl_stats["cycles"].get<long>());
  EXPECT_EQ(dual["fragments"], single["fragments"]);

  for (const auto& [args, words] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"--model exact", {"float, fixed and rtl models", "'exact'"}},
           {"--model fixed --config narrow", {"--config narrow", "one set"}},
           {"--memory-latency 4", {"need the rtl model"}},
           {"--model rtl --memory sdram", {"are for volume scenes"}},
           {"--model rtl --ray-slots 2", {"are for volume scenes"}},
           {"--model fixed --pipeline dual", {"--pipeline", "need the rtl model"}},
           {"--model rtl --pipeline double", {"--pipeline: double not in"}}}) {
    SCOPED_TRACE(args);
    const CommandResult bad = run("render " + scene + " -o " + path("x.png") + " --mesh " +
                                  path("x.ply") + " " + args);
    EXPECT_EQ(bad.status, args.find("double") != std::string::npos ? 105 : 1)  // 105: CLI11's
        << bad.output;
    for (const std::string& w : words)
      EXPECT_NE(bad.output.find(w), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(path("x.png")));
    EXPECT_FALSE(fs::exists(path("x.ply")));
  }
  const CommandResult volume_mesh =
      run("render " + write_scene("v.json", kSmallScene) + " -o " + path("x.png") + " --mesh " +
          path("x.ply"));
  EXPECT_EQ(volume_mesh.status, 1);
  EXPECT_NE(volume_mesh.output.find("--mesh is for displacement scenes"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("x.png")));
  const CommandResult volume_pipeline = run("render " + write_scene("v.json", kSmallScene) +
                                            " --model rtl --pipeline dual -o " + path("x.png"));
  EXPECT_EQ(volume_pipeline.status, 1);
  EXPECT_NE(volume_pipeline.output.find("--pipeline is for displacement scenes"),
            std::string::npos)
      << volume_pipeline.output;
  EXPECT_FALSE(fs::exists(path("x.png")));
  // compare: one model against a reference, or float against fixed by default; sweep refuses.
  EXPECT_EQ(run("compare " + scene + " --models fixed").status, 1);
  const CommandResult fixed_rtl =
      run("compare " + scene + " --models fixed,rtl --json " + path("fr.json"));
  ASSERT_EQ(fixed_rtl.status, 0) << fixed_rtl.output;
  EXPECT_EQ(
      nlohmann::json::parse(std::ifstream(path("fr.json")))["pairs"][0]["identical_fraction"],
      1.0);
  const CommandResult cmp = run("compare " + scene + " --models float --reference " +
                                path("d.png") + " --json " + path("c.json"));
  ASSERT_EQ(cmp.status, 0) << cmp.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(path("c.json")))["pairs"][0]["identical_fraction"],
            1.0);
  const CommandResult models = run("compare " + scene + " --json " + path("m.json"));
  ASSERT_EQ(models.status, 0) << models.output;
  const auto pair = nlohmann::json::parse(std::ifstream(path("m.json")))["pairs"][0];
  EXPECT_EQ(pair["a"], "float");
  EXPECT_EQ(pair["b"], "fixed");
  EXPECT_GT(pair["psnr_db"].get<double>(), 35.0);
  EXPECT_EQ(run("sweep " + scene + " --set surface.scale=0.1,0.2").status, 1);
}

// `dmvr synth` refuses a bad unit, family or configuration before it starts Yosys: one error
// naming the argument, status 1, no table written. (A run itself takes minutes: not in CI.)
TEST_F(Cli, SynthBadArgumentsAreOneErrorWithoutOutput) {
  const std::string json = " --json " + path("synth.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"synth gpu" + json, "unknown unit 'gpu'"},
      {"synth rpu --family ice40" + json, "--family must be xc7 or xcv, not 'ice40'"},
      {"synth rpu --config huge" + json, "'huge'"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const CommandResult r = run(args);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("synth.json")));
  }
}

TEST_F(Cli, BadCommandLinesAreUsageErrors) {
  EXPECT_NE(run("").status, 0);
  EXPECT_NE(run("render").status, 0);
  EXPECT_NE(run("render " + kScenes + "default.json").status, 0) << "no -o";
  EXPECT_NE(run("render " + kScenes + "default.json -o x.png --frobnicate").status, 0);
  EXPECT_NE(run("paint " + kScenes + "default.json").status, 0);
  const CommandResult missing = run("render " + path("absent.json") + " -o " + path("out.png"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("absent.json"), std::string::npos) << missing.output;
}

}  // namespace
