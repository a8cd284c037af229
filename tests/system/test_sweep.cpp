// `dmvr sweep` as a user runs it (docs/interfaces.md §9): the cross product of the --set lists
// becomes one CSV row per point, a second run resumes instead of recomputing, bad keys and
// values are one clear error before anything is written, the Markdown and SVG outputs are
// written, and the figures are those `dmvr compare` reports for the same point.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_dmvr.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using dmvr::test::CommandResult;
using dmvr::test::run;

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == sep)
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

std::vector<std::vector<std::string>> read_csv(const std::string& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(split(line, ','));
  return rows;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = 0; (i = text.find(what, i)) != std::string::npos; i += what.size()) ++n;
  return n;
}

// Every element closed in order (no comments or CDATA in what dmvr writes).
bool balanced_tags(const std::string& xml) {
  std::vector<std::string> open;
  for (std::size_t i = 0; (i = xml.find('<', i)) != std::string::npos;) {
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(i + 1, end - i - 1);
    const bool closing = tag[0] == '/', self_closing = tag.back() == '/';
    const std::string name = tag.substr(closing, tag.find_first_of(" /\n", 1) - closing);
    if (closing) {
      if (open.empty() || open.back() != name) return false;
      open.pop_back();
    } else if (!self_closing) {
      open.push_back(name);
    }
    i = end;
  }
  return open.empty();
}

class Sweep : public dmvr::test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    // The default (synthetic, shaded) scene, small enough for a test.
    json scene = json::parse(std::ifstream(std::string(DMVR_ASSETS) + "/scenes/default.json"));
    scene["volume"]["size"] = 32;
    scene["camera"]["width"] = scene["camera"]["height"] = 24;
    scene_ = write_scene("small.json", scene);
  }
  std::string write_scene(const std::string& name, const json& scene) const {
    std::ofstream(path(name)) << scene.dump(2);
    return path(name);
  }
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::string scene_;
};

const std::vector<std::string> kFigures = {
    "fixed_float_psnr_db", "fixed_float_ssim",     "fixed_float_max_error",
    "float_exact_psnr_db", "float_exact_ssim",     "float_exact_max_error",
    "fixed_exact_psnr_db", "fixed_exact_ssim",     "fixed_exact_max_error",
    "fixed_samples",       "fixed_rays",           "fixed_terminated_rays",
    "fixed_wall_seconds",  "float_samples",        "float_rays",
    "float_terminated_rays", "float_wall_seconds", "exact_samples",
    "exact_rays",          "exact_terminated_rays", "exact_wall_seconds"};

TEST_F(Sweep, TwoKeysGiveTheCrossProduct) {
  const CommandResult r = run("sweep " + scene_ +
                              " --set sampling.step=0.5,1 --set volume.gradient=central,sobel"
                              " --csv " + path("s.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = read_csv(path("s.csv"));
  ASSERT_EQ(rows.size(), 5u) << "a header and 2 x 2 points";
  std::vector<std::string> header = {"scene", "sampling.step", "volume.gradient"};
  header.insert(header.end(), kFigures.begin(), kFigures.end());
  EXPECT_EQ(rows[0], header);
  const std::vector<std::vector<std::string>> points = {
      {"0.5", "central"}, {"0.5", "sobel"}, {"1", "central"}, {"1", "sobel"}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_EQ(rows[i + 1].size(), header.size());
    EXPECT_EQ(rows[i + 1][0], "small");
    EXPECT_EQ(rows[i + 1][1], points[i][0]);
    EXPECT_EQ(rows[i + 1][2], points[i][1]);
    EXPECT_EQ(rows[i + 1][3 + 10], "576") << "fixed_rays: 24 x 24";
    EXPECT_GT(std::stod(rows[i + 1][3]), 20.0) << "fixed-float PSNR";
  }
  // A coarser step takes fewer samples.
  EXPECT_LT(std::stol(rows[3][3 + 9]), std::stol(rows[1][3 + 9]));
}

TEST_F(Sweep, ResumesAndExtends) {
  const std::string args = "sweep " + scene_ + " --set sampling.step=0.5,1 --csv " + path("s.csv");
  ASSERT_EQ(run(args).status, 0);
  const std::string first = read_text(path("s.csv"));
  ASSERT_EQ(count(first, "\n"), 3u);

  const CommandResult again = run(args);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(count(again.output, "skip "), 2u) << again.output;
  EXPECT_EQ(count(again.output, "PSNR"), 0u) << "nothing recomputed: " << again.output;
  EXPECT_EQ(read_text(path("s.csv")), first);

  const CommandResult more = run(args + " --set volume.gradient=central");
  EXPECT_EQ(more.status, 1) << "other columns: " << more.output;
  EXPECT_NE(more.output.find("s.csv"), std::string::npos) << more.output;
  EXPECT_EQ(read_text(path("s.csv")), first);

  const CommandResult extended =
      run("sweep " + scene_ + " --set sampling.step=0.5,1,2 --csv " + path("s.csv"));
  ASSERT_EQ(extended.status, 0) << extended.output;
  EXPECT_EQ(count(extended.output, "skip "), 2u) << extended.output;
  EXPECT_EQ(count(extended.output, "PSNR"), 1u) << extended.output;
  const std::string now = read_text(path("s.csv"));
  EXPECT_EQ(now.substr(0, first.size()), first) << "rows appended, not rewritten";
  const auto rows = read_csv(path("s.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[3][1], "2");
}

TEST_F(Sweep, BadSetsGiveOneErrorAndNoFiles) {
  struct Case {
    std::string set;
    std::vector<std::string> words;
  };
  const std::vector<Case> cases = {
      {"camera.widht=16", {"camera.widht", "unknown key"}},
      {"sampling.step=100", {"sampling.step", "out of range"}},
      {"volume.gradient=prewitt", {"volume.gradient", "prewitt"}},
      {"camera.width=wide", {"camera.width", "integer"}},
      {"sampling.step", {"sampling.step", "KEY=V1,V2"}},
      {"=1,2", {"=1,2", "KEY=V1,V2"}},
      {"sampling.step=0.5,,1", {"sampling.step", "empty value"}},
      {"sampling..step=1", {"sampling..step", "key path"}},
      {"mode.x=1", {"mode", "not an object"}},
      {"config=huge", {"config", "huge", "narrow"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    const CommandResult r = run("sweep " + scene_ + " --set early_ray_termination=0.9 --set '" + c.set +
                                "' --csv " + path("s.csv") + " --plot " + path("s.svg") +
                                " --markdown " + path("s.md"));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_EQ(count(r.output, "error"), 1u) << r.output;
    for (const std::string& w : c.words)
      EXPECT_NE(r.output.find(w), std::string::npos) << "message lacks '" << w << "': " << r.output;
    EXPECT_EQ(files(), std::vector<std::string>{"small.json"}) << "output written despite the error";
  }
  const CommandResult twice =
      run("sweep " + scene_ + " --set sampling.step=0.5 --set sampling.step=1");
  EXPECT_EQ(twice.status, 1);
  EXPECT_NE(twice.output.find("sampling.step"), std::string::npos) << twice.output;
}

TEST_F(Sweep, WritesMarkdownAndSvg) {
  const CommandResult r = run("sweep " + scene_ +
                              " --set config=default,narrow --set sampling.step=0.5,1 --csv " +
                              path("s.csv") + " --markdown " + path("s.md") + " --plot " +
                              path("s.svg"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string md = read_text(path("s.md"));
  // The scene is the same in every row: named above the table, not a column.
  EXPECT_EQ(md.rfind("In every row: scene=small.\n\n| config | sampling.step |", 0), 0u) << md;
  EXPECT_EQ(count(md, "\n"), 2u + 2u + 4u) << md;
  EXPECT_NE(md.find("| narrow | 1 |"), std::string::npos) << md;

  const std::string svg = read_text(path("s.svg"));
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(svg.substr(svg.find_last_not_of("\n") - 5, 6), "</svg>");
  EXPECT_TRUE(balanced_tags(svg)) << svg;
  // Two bars per point, legend entries besides.
  EXPECT_GE(count(svg, "<title>"), 8u);
  EXPECT_NE(svg.find("config=narrow"), std::string::npos);
  EXPECT_NE(svg.find("fixed vs float"), std::string::npos);

  // The Markdown covers resumed rows too.
  ASSERT_EQ(run("sweep " + scene_ + " --set config=default,narrow --set sampling.step=0.5,1,2 --csv " +
                path("s.csv") + " --markdown " + path("s.md"))
                .status,
            0);
  EXPECT_EQ(count(read_text(path("s.md")), "\n"), 2u + 2u + 6u);
}

TEST_F(Sweep, AgreesWithCompare) {
  const CommandResult r =
      run("sweep " + scene_ + " --set config=narrow --set sampling.step=1 --set volume.gradient=sobel"
          " --csv " + path("s.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = read_csv(path("s.csv"));
  ASSERT_EQ(rows.size(), 2u);
  const auto col = [&](const std::string& name) {
    return rows[1][std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin()];
  };

  json scene = json::parse(std::ifstream(scene_));
  scene["sampling"]["step"] = 1;
  scene["volume"]["gradient"] = "sobel";
  const std::string point = write_scene("point.json", scene);
  const CommandResult c = run("compare " + point + " --models fixed,float --config narrow --json " +
                              path("c.json"));
  ASSERT_EQ(c.status, 0) << c.output;
  const json pair = json::parse(std::ifstream(path("c.json")))["pairs"][0];
  ASSERT_FALSE(pair["psnr_db"].is_null());
  EXPECT_NEAR(std::stod(col("fixed_float_psnr_db")), pair["psnr_db"].get<double>(), 1e-4);
  EXPECT_NEAR(std::stod(col("fixed_float_ssim")), pair["ssim"].get<double>(), 1e-6);
  EXPECT_EQ(std::stoi(col("fixed_float_max_error")), pair["max_error"].get<int>());
}

}  // namespace
