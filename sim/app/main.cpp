// dmvr: one program that drives every model (DESIGN §6).
//   dmvr render SCENE -o OUT.png [--model NAME] [--config NAME] [--stats STATS.json]
//   dmvr compare SCENE [--models A,B,...] [--config NAME] [--reference IMAGE] [--json OUT.json]
//   dmvr sweep SCENE --set KEY=V1,V2,... [--set ...]... [--csv OUT.csv] [--plot OUT.svg]
//              [--markdown OUT.md]                                           (sweep.h)
// Bad input of any kind is one "dmvr: error: ..." line and exit status 1, before any output
// file is written; usage errors exit with CLI11's status and message.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "dmvr/error.h"
#include "dmvr/formats_io.h"
#include "dmvr/image.h"
#include "dmvr/metrics.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "models.h"
#include "sweep.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

dmvr::Progress terminal_progress(const std::string& label) {
  if (!isatty(STDERR_FILENO)) return {};
  return [label](int done, int rows) {
    std::fprintf(stderr, "\r%s: %d/%d rows%s", label.c_str(), done, rows,
                 done == rows ? "\n" : "");
    std::fflush(stderr);
  };
}

// An output file's directory must exist before the (possibly long) render starts.
void check_writable_location(const fs::path& file, const std::string& what) {
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (!fs::is_directory(dir))
    throw dmvr::Error(file.string() + ": cannot write the " + what + ": directory " +
                      dir.string() + " does not exist");
}

void write_json(const json& doc, const fs::path& file) {
  const fs::path partial = file.string() + ".partial";
  {
    std::ofstream out(partial);
    out << doc.dump(2) << "\n";
    if (!out) throw dmvr::Error(file.string() + ": cannot write");
  }
  fs::rename(partial, file);
}

json stats_json(const dmvr::RenderStats& s, const std::string& model, const std::string& config,
                const dmvr::Scene& scene) {
  return {{"model", model},
          {"config", config},
          {"scene", scene.path.string()},
          {"width", scene.camera.width},
          {"height", scene.camera.height},
          {"wall_seconds", s.wall_seconds},
          {"rays", s.rays},
          {"samples", s.samples},
          {"terminated_rays", s.terminated_rays}};
}

// PSNR is infinite for identical images; JSON has no infinity, so it is null there.
json difference_json(const std::string& a, const std::string& b, const dmvr::ImageDifference& d) {
  return {{"a", a},
          {"b", b},
          {"identical_fraction", d.identical_fraction},
          {"max_error", d.max_error},
          {"psnr_db", std::isinf(d.psnr_db) ? json(nullptr) : json(d.psnr_db)},
          {"ssim", d.ssim}};
}

struct RenderArgs {
  std::string scene, output, model = "float", config = "default", stats;
};

int run_render(const RenderArgs& args) {
  const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(args.config));
  const dmvr::Scene scene = dmvr::load_scene(args.scene);
  check_writable_location(args.output, "image");
  if (!args.stats.empty()) check_writable_location(args.stats, "statistics");
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  const dmvr::RenderResult r =
      dmvr::run_model(args.model, scene, volume, formats, terminal_progress(args.model));
  dmvr::write_png(r.image, args.output);
  if (!args.stats.empty())
    write_json(stats_json(r.stats, args.model, args.config, scene), args.stats);
  return 0;
}

struct CompareArgs {
  std::string scene, config = "default", reference, json_out;
  std::vector<std::string> models;
};

int run_compare(const CompareArgs& args) {
  const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(args.config));
  const dmvr::Scene scene = dmvr::load_scene(args.scene);
  if (!args.json_out.empty()) check_writable_location(args.json_out, "comparison");
  const std::vector<std::string> models = args.models.empty() ? dmvr::model_names() : args.models;
  std::vector<std::pair<std::string, dmvr::Image>> images;
  if (!args.reference.empty()) {
    dmvr::Image ref = dmvr::read_image(args.reference);
    if (ref.width != scene.camera.width || ref.height != scene.camera.height)
      throw dmvr::Error(args.reference + ": the reference is " + std::to_string(ref.width) +
                        "x" + std::to_string(ref.height) + ", the scene renders " +
                        std::to_string(scene.camera.width) + "x" +
                        std::to_string(scene.camera.height));
    images.emplace_back("reference", std::move(ref));
  }
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  json stats = json::object();
  for (const std::string& m : models) {
    dmvr::RenderResult r = dmvr::run_model(m, scene, volume, formats, terminal_progress(m));
    stats[m] = stats_json(r.stats, m, args.config, scene);
    images.emplace_back(m, std::move(r.image));
  }
  json pairs = json::array();
  std::printf("%-10s %-10s %10s %9s %9s %7s\n", "a", "b", "identical", "max_err", "psnr_db",
              "ssim");
  for (std::size_t i = 0; i < images.size(); ++i)
    for (std::size_t j = i + 1; j < images.size(); ++j) {
      const auto d = dmvr::compare_images(images[i].second, images[j].second);
      std::printf("%-10s %-10s %10.6f %9d %9.2f %7.4f\n", images[i].first.c_str(),
                  images[j].first.c_str(), d.identical_fraction, d.max_error, d.psnr_db, d.ssim);
      pairs.push_back(difference_json(images[i].first, images[j].first, d));
    }
  if (!args.json_out.empty()) write_json({{"pairs", pairs}, {"stats", stats}}, args.json_out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dmvr: displacement mapping and volume rendering hardware, simulated"};
  app.require_subcommand(1);

  RenderArgs render;
  CLI::App* render_cmd = app.add_subcommand("render", "render a scene to a PNG");
  render_cmd->add_option("scene", render.scene, "scene file (JSON)")->required();
  render_cmd->add_option("-o,--output", render.output, "output PNG")->required();
  render_cmd->add_option("--model", render.model, "model to run")
      ->check(CLI::IsMember(dmvr::model_names()));
  render_cmd->add_option("--config", render.config,
                         "fixed-point configuration (hdl/configs/NAME.json)");
  render_cmd->add_option("--stats", render.stats, "write frame statistics (JSON)");

  CompareArgs compare;
  CLI::App* compare_cmd =
      app.add_subcommand("compare", "render a scene with several models and compare the images");
  compare_cmd->add_option("scene", compare.scene, "scene file (JSON)")->required();
  compare_cmd->add_option("--models", compare.models, "comma-separated models (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(dmvr::model_names()));
  compare_cmd->add_option("--config", compare.config,
                          "fixed-point configuration (hdl/configs/NAME.json)");
  compare_cmd->add_option("--reference", compare.reference,
                          "an outside image to compare every model with");
  compare_cmd->add_option("--json", compare.json_out, "write the comparison (JSON)");

  dmvr::SweepArgs sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "render a scene over the cross product of settings and tabulate the errors");
  sweep_cmd->add_option("scene", sweep.scene, "scene file (JSON)")->required();
  sweep_cmd
      ->add_option("--set", sweep.sets,
                   "KEY=V1,V2,...: `config` or a dotted scene key path (repeat for more keys)")
      ->required()
      ->allow_extra_args(false);
  sweep_cmd->add_option("--csv", sweep.csv, "table, one row per point (resumable)");
  sweep_cmd->add_option("--plot", sweep.plot, "PSNR chart (SVG)");
  sweep_cmd->add_option("--markdown", sweep.markdown, "table (Markdown)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (render_cmd->parsed()) return run_render(render);
    if (sweep_cmd->parsed()) return dmvr::run_sweep(sweep);
    return run_compare(compare);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dmvr: error: %s\n", e.what());
    return 1;
  }
}
