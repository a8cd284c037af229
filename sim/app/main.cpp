// dmvr: one program that drives every model (DESIGN §6).
//   dmvr render SCENE -o OUT.png [--model NAME] [--config NAME] [--stats STATS.json] [RTL]
//               [--mesh OUT.ply]                    (displacement scenes: the displaced mesh)
//   dmvr compare SCENE [--models A,B,...] [--config NAME] [--reference IMAGE] [--json OUT.json]
//                [RTL]
//   RTL options (--model rtl only): --ray-slots N, --memory ideal|sdram, --memory-latency N,
//                --memory-jitter N, --memory-reorder (ideal),
//                --organisation cubic8|dimm4|cubic64|linear, --cas-latency 2|3,
//                --bank-map linear|xy, --address-fifo N, --back-door, --word-cache (sdram),
//                --seed N,
//                --trace FILE.fst [--trace-window FIRST:END | --trace-pixel X,Y]
//   dmvr sweep SCENE --set KEY=V1,V2,... [--set ...]... [--csv OUT.csv] [--plot OUT.svg]
//              [--markdown OUT.md]                                           (sweep.h)
//   dmvr synth rpu [--family xcv|xc7] [--config NAME] [--ray-slots R] [--json OUT.json]
//                                                                            (synth.h)
// Bad input of any kind is one "dmvr: error: ..." line and exit status 1, before any output
// file is written; usage errors exit with CLI11's status and message.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "dmvr/displace/rtl_scan.h"
#include "dmvr/error.h"
#include "dmvr/formats_io.h"
#include "dmvr/image.h"
#include "dmvr/metrics.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "dmvr/surface_render.h"
#include "models.h"
#include "sweep.h"
#include "synth.h"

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

// The SDRAM voxel memory's keys (docs/interfaces.md §10.5). Word reads are the words the
// samples asked of the memories (a word read again counts again), each served by a word cache
// or by an SDRAM column access: cache_hit_ratio is cache hits over word reads (null without the
// caches), page_hit_ratio row hits over column accesses.
json memory_json(const dmvr::MemoryStats& m) {
  std::uint64_t hits = 0, misses = 0, accesses = 0, cache_hits = 0;
  json memories = json::array();
  for (const dmvr::MemoryUnitStats& u : m.memories) {
    hits += u.row_hits;
    misses += u.row_misses;
    cache_hits += u.cache_hits;
    for (const std::uint64_t a : u.bank_accesses) accesses += a;
    memories.push_back({{"cache_hits", u.cache_hits},
                        {"row_hits", u.row_hits},
                        {"row_misses", u.row_misses},
                        {"refreshes", u.refreshes},
                        {"stall_cycles", u.stall_cycles},
                        {"refresh_cycles", u.refresh_cycles},
                        {"bank_activates", u.bank_activates},
                        {"bank_accesses", u.bank_accesses}});
  }
  const std::uint64_t reads = cache_hits + accesses;
  const auto ratio = [](std::uint64_t n, std::uint64_t d) {
    return d ? static_cast<double>(n) / static_cast<double>(d) : 0.0;
  };
  return {{"memory", "sdram"},
          {"organisation", m.organisation},
          {"address_fifo_limit", m.address_fifo_limit},
          {"word_cache", m.word_cache},
          {"volume_load", m.back_door ? "back_door" : "write_port"},
          {"load_cycles", m.load_cycles},
          {"word_reads", reads},
          {"cache_hits", cache_hits},
          {"memory_accesses", accesses},
          {"row_hits", hits},
          {"row_misses", misses},
          {"page_hit_ratio", ratio(hits, accesses)},
          {"cache_hit_ratio", m.word_cache ? json(ratio(cache_hits, reads)) : json(nullptr)},
          {"cache_or_open_row_ratio", ratio(cache_hits + hits, reads)},
          {"memories", memories}};
}

json stats_json(const dmvr::RenderStats& s, const std::string& model, const std::string& config,
                const dmvr::Scene& scene) {
  json j = {{"model", model},
            {"config", config},
            {"scene", scene.path.string()},
            {"width", scene.camera.width},
            {"height", scene.camera.height},
            {"wall_seconds", s.wall_seconds},
            {"rays", s.rays},
            {"samples", s.samples},
            {"terminated_rays", s.terminated_rays}};
  if (s.leap) {
    j["subcube_size"] = s.leap->subcube_size;
    j["subcubes"] = s.leap->subcubes;
    j["empty_subcubes"] = s.leap->empty_subcubes;
    j["skipped_samples"] = s.skipped_samples;
  }
  if (s.hardware) {
    const dmvr::HardwareStats& h = *s.hardware;
    j["ray_slots"] = h.ray_slots;
    j["ray_gang"] = h.ray_gang;
    j["ray_burst"] = h.ray_burst;
    j["cycles"] = h.cycles;
    j["samples_per_clock"] = h.cycles ? static_cast<double>(s.samples) / h.cycles : 0.0;
    j["frames_per_second_at_100mhz"] = h.cycles ? 1e8 / static_cast<double>(h.cycles) : 0.0;
    j["discarded_samples"] = h.discarded_samples;
    if (s.leap) {
      j["map_build_cycles"] = h.map_build_cycles;
      j["ranges_load_cycles"] = h.ranges_load_cycles;
    }
    json stalls = json::object(), idles = json::object();
    for (const dmvr::StreamCycles& c : h.streams) {
      stalls[c.stream] = c.stall;
      idles[c.stream] = c.idle;
    }
    j["stall_cycles"] = stalls;
    j["idle_cycles"] = idles;
    if (h.memory) j.update(memory_json(*h.memory));
  }
  return j;
}

static_assert(dmvr::rpu::RtlOptions{}.rays.gang == dmvr::rpu::RtlOptions{}.rays.slots / 2);

// The options of the rtl model, shared by render and compare.
struct RtlArgs {
  std::string memory = "ideal", organisation = "cubic8", bank_map = "linear";
  std::string pipeline = "unit";
  unsigned memory_latency = 8, memory_jitter = 0, cas_latency = 2;
  unsigned ray_slots = dmvr::rpu::RtlOptions{}.rays.slots;
  unsigned ray_gang = 0;  // if given; else half of ray_slots, as RtlOptions's defaults
  unsigned ray_burst = dmvr::rpu::RtlOptions{}.rays.burst;
  unsigned address_fifo = dmvr::rpu::RtlOptions{}.address_fifo_limit;
  bool memory_reorder = false, back_door = false, word_cache = false;
  std::uint64_t seed = 1;
  std::string trace, trace_window, trace_pixel;
  CLI::Option* ray_slots_option = nullptr;
  CLI::Option* ray_gang_option = nullptr;
  CLI::Option* ray_burst_option = nullptr;
  CLI::Option* latency_option = nullptr;
  CLI::Option* jitter_option = nullptr;
  CLI::Option* cas_option = nullptr;
  CLI::Option* organisation_option = nullptr;
  CLI::Option* bank_map_option = nullptr;
  CLI::Option* address_fifo_option = nullptr;
  CLI::Option* back_door_option = nullptr;
  CLI::Option* word_cache_option = nullptr;
  CLI::Option* pipeline_option = nullptr;
};

void add_rtl_options(CLI::App* cmd, RtlArgs& args) {
  args.ray_slots_option =
      cmd->add_option("--ray-slots", args.ray_slots,
                      "rtl: rays in flight, their samples interleaved (RAY_SLOTS, 1 to " +
                          std::to_string(dmvr::rpu::RAY_SLOTS_MAX) + "; default " +
                          std::to_string(args.ray_slots) + ")")
          ->check(CLI::Range(1u, dmvr::rpu::RAY_SLOTS_MAX));
  args.ray_gang_option =
      cmd->add_option("--ray-gang", args.ray_gang,
                      "rtl: rays per gang, only the oldest gang in flight issuing (RAY_GANG, 0 "
                      "for none up to --ray-slots; default half of --ray-slots)")
          ->check(CLI::Range(0u, dmvr::rpu::RAY_SLOTS_MAX));
  args.ray_burst_option =
      cmd->add_option("--ray-burst", args.ray_burst,
                      "rtl: beats of one ray in a row while it can issue (RAY_BURST, 1 to 255; "
                      "default " +
                          std::to_string(args.ray_burst) + ")")
          ->check(CLI::Range(1u, 255u));
  cmd->add_option("--memory", args.memory,
                  "rtl: ideal (default) or sdram (dmvr_voxel_memory on simulated SDRAMs)")
      ->check(CLI::IsMember({"ideal", "sdram"}));
  args.cas_option = cmd->add_option("--cas-latency", args.cas_latency,
                                    "rtl --memory sdram: CAS latency, 2 (default) or 3")
                        ->check(CLI::IsMember({2u, 3u}));
  std::vector<std::string> organisations;
  for (const auto o : dmvr::rpu::rtl_organisations()) organisations.push_back(dmvr::to_string(o));
  args.organisation_option =
      cmd->add_option("--organisation", args.organisation,
                      "rtl --memory sdram: cubic8 (default; eight memories of 32 bits), dimm4 "
                      "(four of 64 bits), cubic64 (64 of 32 bits, a 4x4x4 interleave) or "
                      "linear (the baseline: eight, words in x order)")
          ->check(CLI::IsMember(organisations));
  args.bank_map_option =
      cmd->add_option("--bank-map", args.bank_map,
                      "rtl --memory sdram: blocks to banks, linear (default) or xy")
          ->check(CLI::IsMember({"linear", "xy"}));
  args.address_fifo_option =
      cmd->add_option("--address-fifo", args.address_fifo,
                      "rtl --memory sdram: words each memory's address FIFO may hold, 1..8 "
                      "(default 8; 1 runs the memories nearly in step)")
          ->check(CLI::Range(1u, args.address_fifo));
  args.back_door_option = cmd->add_flag(
      "--back-door", args.back_door,
      "rtl --memory sdram: load the volume straight into the SDRAMs' rows (for studies), not "
      "through the write port");
  args.word_cache_option = cmd->add_flag(
      "--word-cache", args.word_cache,
      "rtl --memory sdram: each memory's word cache (four words) serves repeated reads");
  args.latency_option = cmd->add_option("--memory-latency", args.memory_latency,
                                        "rtl: ideal memory latency in cycles (default 8; "
                                        "displacement scenes: the texture memory's, default 2)")
                            ->check(CLI::Range(1u, 100000u));
  args.jitter_option =
      cmd->add_option("--memory-jitter", args.memory_jitter,
                      "rtl: the ideal memory adds 0..N random cycles to each request's latency "
                      "(default 0)")
          ->check(CLI::Range(0u, 100000u));
  args.pipeline_option =
      cmd->add_option("--pipeline", args.pipeline,
                      "rtl, displacement scenes: what the cycles cover, the scan unit alone "
                      "(unit, default), or with the second pass after it on the same unit "
                      "(single) or at once on a raster unit (dual)")
          ->check(CLI::IsMember({"unit", "single", "dual"}));
  cmd->add_flag("--memory-reorder", args.memory_reorder,
                "rtl: the ideal memory answers in random order (of the requests that are due)");
  cmd->add_option("--seed", args.seed, "rtl: seed of the memory order and initial values");
  cmd->add_option("--trace", args.trace, "rtl: write an FST waveform");
  cmd->add_option("--trace-window", args.trace_window,
                  "rtl: trace the cycles FIRST:END (END excluded)");
  cmd->add_option("--trace-pixel", args.trace_pixel,
                  "rtl: trace the cycles of pixel X,Y's ray only");
}

// "A:B" or "X,Y" as two non-negative integers; `what` names the option in the error.
std::pair<std::uint64_t, std::uint64_t> parse_pair(const std::string& text, char sep,
                                                   const std::string& what) {
  const std::size_t at = text.find(sep);
  const auto number = [&](const std::string& part) {
    if (at == std::string::npos || part.empty() || part.size() > 18 ||
        part.find_first_not_of("0123456789") != std::string::npos)
      throw dmvr::Error(what + " '" + text + "': expected two non-negative integers separated by '" +
                        sep + "'");
    return std::stoull(part);
  };
  return {number(text.substr(0, at)), number(at == std::string::npos ? "" : text.substr(at + 1))};
}

// The rtl model's options; RTL options given without the rtl model are an error.
dmvr::rpu::RtlOptions rtl_options(const RtlArgs& args, const std::string& config,
                                  bool rtl_runs) {
  const bool given = !args.trace.empty() || !args.trace_window.empty() ||
                     !args.trace_pixel.empty() || args.memory_reorder ||
                     args.latency_option->count() > 0 || args.jitter_option->count() > 0 ||
                     args.ray_slots_option->count() > 0 || args.ray_gang_option->count() > 0 ||
                     args.ray_burst_option->count() > 0;
  if (args.pipeline_option->count() > 0)
    throw dmvr::Error("--pipeline is for displacement scenes");
  const bool sdram_given = args.cas_option->count() > 0 || args.bank_map_option->count() > 0 ||
                           args.organisation_option->count() > 0 ||
                           args.address_fifo_option->count() > 0 ||
                           args.back_door_option->count() > 0 ||
                           args.word_cache_option->count() > 0;
  if ((given || args.memory != "ideal" || sdram_given) && !rtl_runs)
    throw dmvr::Error(
        "--ray-slots, --ray-gang, --ray-burst, --memory*, --organisation, --cas-latency, "
        "--bank-map, --address-fifo, --back-door, --word-cache and --trace* need the rtl model");
  if (args.memory == "sdram" && (args.memory_reorder || args.latency_option->count() > 0 ||
                                 args.jitter_option->count() > 0))
    throw dmvr::Error("--memory-latency, --memory-jitter and --memory-reorder are for --memory "
                      "ideal");
  if (args.memory == "ideal" && sdram_given)
    throw dmvr::Error(
        "--organisation, --cas-latency, --bank-map, --address-fifo, --back-door and --word-cache "
        "are for --memory sdram");
  if ((!args.trace_window.empty() || !args.trace_pixel.empty()) && args.trace.empty())
    throw dmvr::Error("--trace-window and --trace-pixel need --trace FILE.fst");
  if (!args.trace_window.empty() && !args.trace_pixel.empty())
    throw dmvr::Error("give --trace-window or --trace-pixel, not both");
  dmvr::rpu::RtlOptions o;
  o.config = config;
  o.sdram = args.memory == "sdram";
  o.rays.slots = args.ray_slots;
  o.rays.gang = args.ray_gang_option->count() > 0 ? args.ray_gang : args.ray_slots / 2;
  o.rays.burst = args.ray_burst;
  if (o.rays.gang > o.rays.slots)
    throw dmvr::Error("--ray-gang " + std::to_string(o.rays.gang) + " is more than --ray-slots " +
                      std::to_string(o.rays.slots));
  o.memory_latency = args.memory_latency;
  o.memory_jitter = args.memory_jitter;
  o.memory_reorder = args.memory_reorder;
  o.cas_latency = args.cas_latency;
  for (const auto organisation : dmvr::rpu::rtl_organisations()) {
    if (dmvr::to_string(organisation) == args.organisation) o.organisation = organisation;
  }
  o.xy_bank_map = args.bank_map == "xy";
  o.address_fifo_limit = args.address_fifo;
  o.back_door = args.back_door;
  o.word_cache = args.word_cache;
  o.seed = args.seed;
  o.trace_file = args.trace;
  if (!args.trace.empty()) check_writable_location(args.trace, "trace");
  if (!args.trace_window.empty()) {
    const auto [first, end] = parse_pair(args.trace_window, ':', "--trace-window");
    if (end <= first) throw dmvr::Error("--trace-window '" + args.trace_window + "' is empty");
    o.trace_start = first;
    o.trace_end = end;
  }
  if (!args.trace_pixel.empty()) {
    const auto [x, y] = parse_pair(args.trace_pixel, ',', "--trace-pixel");
    if (x > 8191 || y > 8191)
      throw dmvr::Error("--trace-pixel '" + args.trace_pixel + "' is outside any image");
    o.trace_pixel_x = static_cast<int>(x);
    o.trace_pixel_y = static_cast<int>(y);
  }
  return o;
}

// PSNR is infinite for identical images; JSON has no infinity, so it is null there.
json difference_json(const std::string& a, const std::string& b, const dmvr::ImageDifference& d) {
  return {{"a", a},
          {"b", b},
          {"identical_fraction", d.identical_fraction},
          {"max_error", d.max_error},
          {"psnr_db", std::isinf(d.psnr_db) ? json(nullptr) : json(d.psnr_db)},
          {"ssim", d.ssim},
          {"coverage_difference", d.coverage_difference}};
}

// The scan unit's models: float, fixed and rtl.
dmvr::ScanModel surface_model(const dmvr::Scene& scene, const std::string& model,
                              const std::string& config) {
  if (config != "default")
    throw dmvr::Error("--config " + config + " selects volume formats; the displacement unit of " +
                      scene.path.string() + " has one set (docs/interfaces.md §12.5)");
  if (model == "float") return dmvr::ScanModel::floating;
  if (model == "fixed") return dmvr::ScanModel::fixed;
  if (model == "rtl") return dmvr::ScanModel::rtl;
  throw dmvr::Error(scene.path.string() + ": a displacement scene has the float, fixed and rtl "
                    "models, not '" + model + "'");
}

// The rtl scan unit's options: the texture memory's latency and jitter, the seed, the trace;
// the volume RTL's options are refused by name, and all of them without the rtl model.
dmvr::FixedScanUnit surface_rtl_unit(const RtlArgs& args, const dmvr::Scene& scene,
                                     bool rtl_runs) {
  const bool volume_only =
      args.memory != "ideal" || args.memory_reorder || !args.trace_pixel.empty() ||
      args.ray_slots_option->count() > 0 || args.ray_gang_option->count() > 0 ||
      args.ray_burst_option->count() > 0 || args.cas_option->count() > 0 ||
      args.bank_map_option->count() > 0 || args.organisation_option->count() > 0 ||
      args.address_fifo_option->count() > 0 || args.back_door_option->count() > 0 ||
      args.word_cache_option->count() > 0;
  if (volume_only)
    throw dmvr::Error(scene.path.string() + ": --ray-*, --memory sdram and its options, "
                      "--memory-reorder and --trace-pixel are for volume scenes");
  const bool given = !args.trace.empty() || !args.trace_window.empty() ||
                     args.latency_option->count() > 0 || args.jitter_option->count() > 0 ||
                     args.pipeline_option->count() > 0;
  if (given && !rtl_runs)
    throw dmvr::Error(
        "--memory-latency, --memory-jitter, --pipeline and --trace* need the rtl model");
  if (!args.trace_window.empty() && args.trace.empty())
    throw dmvr::Error("--trace-window needs --trace FILE.fst");
  dmvr::displace::RtlScanOptions o;
  if (args.latency_option->count() > 0) o.texture_latency = args.memory_latency;
  o.texture_jitter = args.memory_jitter;
  o.pipeline = args.pipeline == "single" ? dmvr::displace::ScanPipeline::single
               : args.pipeline == "dual" ? dmvr::displace::ScanPipeline::dual
                                         : dmvr::displace::ScanPipeline::unit;
  o.seed = args.seed;
  o.trace_file = args.trace;
  if (!args.trace_window.empty())
    std::tie(o.trace_start, o.trace_end) = parse_pair(args.trace_window, ':', "--trace-window");
  return [o](const dmvr::FixedScanInput& in, dmvr::ScanStats& stats) {
    return dmvr::displace::scan_rtl(in, stats, o);
  };
}

// Clamped vertex values change the mesh where they occur: said on stderr, not only in --stats.
void warn_of_saturation(const dmvr::SurfaceResult& r, const dmvr::Scene& scene) {
  if (r.scan.saturated_values > 0)
    std::fprintf(stderr,
                 "dmvr: warning: %s: %llu vertex values clamped to the fixed unit's formats "
                 "(docs/interfaces.md §12.5)\n",
                 scene.path.string().c_str(),
                 static_cast<unsigned long long>(r.scan.saturated_values));
}

std::string technique_name(dmvr::DisplaceTechnique t) {
  switch (t) {
    case dmvr::DisplaceTechnique::scan: return "scan";
    case dmvr::DisplaceTechnique::bump: return "bump";
    case dmvr::DisplaceTechnique::reference: return "reference";
  }
  return "";
}

json surface_stats_json(const dmvr::SurfaceResult& r, const dmvr::Scene& scene,
                        const std::string& model, const std::string& pipeline) {
  const dmvr::ScanStats& s = r.scan;
  json j = {{"model", model},
            {"scene", scene.path.string()},
            {"width", scene.camera.width},
            {"height", scene.camera.height},
            {"technique", technique_name(scene.surface->technique)},
            {"wall_seconds", r.wall_seconds},
            {"vertices", r.mesh.positions.size()},
            {"triangles", r.mesh.triangles.size()}};
  if (scene.surface->technique == dmvr::DisplaceTechnique::scan) {
    j["base_triangles"] = s.base_triangles;
    j["clipped_triangles"] = s.clipped_triangles;
    j["culled_triangles"] = s.culled_triangles;
    j["scanned_triangles"] = s.scanned_triangles;
    j["degenerate_triangles"] = s.degenerate_triangles;
    j["rows"] = s.rows;
    if (model != "float") j["saturated_values"] = s.saturated_values;
    if (model == "rtl") {
      // The frame's clock (the unit's, or the pipeline's: docs/interfaces.md §12.7), per
      // scanned triangle and per point the unit sent.
      j["pipeline"] = pipeline;
      j["cycles"] = s.cycles;
      if (pipeline != "unit") {
        j["first_pass_cycles"] = s.first_pass_cycles;
        j["fragments"] = s.fragments;
        j["second_pass_dropped"] = s.second_pass_dropped;
        j["second_pass_saturated_values"] = s.second_pass_saturated;
      }
      j["unit_points"] = s.unit_points;
      j["cycles_per_triangle"] =
          s.scanned_triangles ? static_cast<double>(s.cycles) / s.scanned_triangles : 0.0;
      j["cycles_per_point"] =
          s.unit_points ? static_cast<double>(s.cycles) / s.unit_points : 0.0;
      j["frames_per_second_at_100mhz"] = s.cycles ? 100e6 / static_cast<double>(s.cycles) : 0.0;
    }
    j["emitted_triangles_per_base_triangle"] =
        s.base_triangles ? static_cast<double>(s.emitted_triangles) / s.base_triangles : 0.0;
  }
  return j;
}

struct RenderArgs {
  std::string scene, output, model = "float", config = "default", stats, mesh;
  RtlArgs rtl;
};

int run_render(const RenderArgs& args) {
  const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(args.config));
  const dmvr::Scene scene = dmvr::load_scene(args.scene);
  check_writable_location(args.output, "image");
  if (!args.stats.empty()) check_writable_location(args.stats, "statistics");
  if (!args.mesh.empty() && !scene.surface)
    throw dmvr::Error("--mesh is for displacement scenes; " + args.scene + " is a volume scene");
  if (!args.mesh.empty()) check_writable_location(args.mesh, "mesh");
  if (scene.surface) {
    const dmvr::ScanModel model = surface_model(scene, args.model, args.config);
    const dmvr::FixedScanUnit rtl_unit =
        surface_rtl_unit(args.rtl, scene, model == dmvr::ScanModel::rtl);
    const dmvr::SurfaceResult r =
        dmvr::render_surface(scene, dmvr::load_surface(scene), model, rtl_unit);
    warn_of_saturation(r, scene);
    dmvr::write_png(r.image, args.output);
    if (!args.mesh.empty()) dmvr::write_ply(r.mesh, args.mesh);
    if (!args.stats.empty())
      write_json(surface_stats_json(r, scene, args.model, args.rtl.pipeline), args.stats);
    return 0;
  }
  const dmvr::rpu::RtlOptions rtl = rtl_options(args.rtl, args.config, args.model == "rtl");
  const dmvr::Volume volume = dmvr::load_scene_volume(scene);
  const dmvr::RenderResult r =
      dmvr::run_model(args.model, scene, volume, formats, terminal_progress(args.model), rtl);
  dmvr::write_png(r.image, args.output);
  if (!args.stats.empty())
    write_json(stats_json(r.stats, args.model, args.config, scene), args.stats);
  return 0;
}

struct CompareArgs {
  std::string scene, config = "default", reference, json_out;
  std::vector<std::string> models;
  RtlArgs rtl;
};

int run_compare(const CompareArgs& args) {
  const dmvr::Formats formats = dmvr::load_formats(dmvr::config_file(args.config));
  const dmvr::Scene scene = dmvr::load_scene(args.scene);
  if (!args.json_out.empty()) check_writable_location(args.json_out, "comparison");
  std::vector<std::string> models =
      args.models.empty() ? dmvr::default_compare_models() : args.models;
  std::vector<dmvr::ScanModel> scan_models;  // surface scenes: each model's, checked up front
  if (scene.surface) {
    if (args.models.empty()) models = {"float", "fixed"};
    for (const std::string& m : models) scan_models.push_back(surface_model(scene, m, args.config));
    if (models.size() < 2 && args.reference.empty())
      throw dmvr::Error(args.scene + ": with one model, compare needs --reference");
  }
  const bool rtl_runs = std::find(models.begin(), models.end(), "rtl") != models.end();
  dmvr::FixedScanUnit rtl_unit;
  dmvr::rpu::RtlOptions rtl;
  if (scene.surface) rtl_unit = surface_rtl_unit(args.rtl, scene, rtl_runs);
  else rtl = rtl_options(args.rtl, args.config, rtl_runs);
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
  json stats = json::object();
  if (scene.surface) {
    const dmvr::SurfaceInputs inputs = dmvr::load_surface(scene);
    for (std::size_t i = 0; i < models.size(); ++i) {
      dmvr::SurfaceResult r = dmvr::render_surface(scene, inputs, scan_models[i], rtl_unit);
      warn_of_saturation(r, scene);
      stats[models[i]] = surface_stats_json(r, scene, models[i], args.rtl.pipeline);
      images.emplace_back(models[i], std::move(r.image));
    }
  } else {
    const dmvr::Volume volume = dmvr::load_scene_volume(scene);
    for (const std::string& m : models) {
      dmvr::RenderResult r =
          dmvr::run_model(m, scene, volume, formats, terminal_progress(m), rtl);
      stats[m] = stats_json(r.stats, m, args.config, scene);
      images.emplace_back(m, std::move(r.image));
    }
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
  render_cmd->add_option("--mesh", render.mesh,
                         "displacement scenes: write the displaced mesh (PLY, world space)");
  add_rtl_options(render_cmd, render.rtl);

  CompareArgs compare;
  CLI::App* compare_cmd =
      app.add_subcommand("compare", "render a scene with several models and compare the images");
  compare_cmd->add_option("scene", compare.scene, "scene file (JSON)")->required();
  compare_cmd->add_option("--models", compare.models,
                          "comma-separated models (default: float,exact,fixed)")
      ->delimiter(',')
      ->check(CLI::IsMember(dmvr::model_names()));
  compare_cmd->add_option("--config", compare.config,
                          "fixed-point configuration (hdl/configs/NAME.json)");
  compare_cmd->add_option("--reference", compare.reference,
                          "an outside image to compare every model with");
  compare_cmd->add_option("--json", compare.json_out, "write the comparison (JSON)");
  add_rtl_options(compare_cmd, compare.rtl);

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

  dmvr::SynthArgs synth;
  CLI::App* synth_cmd = app.add_subcommand(
      "synth", "synthesise a unit with Yosys and tabulate its resources per sub-unit");
  synth_cmd->add_option("unit", synth.unit, "unit (rpu)")->required();
  synth_cmd->add_option("--family", synth.family, "Xilinx family: xcv (Virtex-E) or xc7");
  synth_cmd->add_option("--config", synth.config,
                        "fixed-point configuration (hdl/configs/NAME.json)");
  synth_cmd->add_option("--ray-slots", synth.ray_slots,
                        "dmvr_rpu's RaySlots, a power of 2 (default " +
                            std::to_string(dmvr::rpu::RAY_SLOTS_MAX) + ")")
      ->check(CLI::IsMember({1u, 2u, 4u, 8u, 16u, 32u}));
  synth_cmd->add_option("--json", synth.json_out, "write the table (JSON)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (render_cmd->parsed()) return run_render(render);
    if (sweep_cmd->parsed()) return dmvr::run_sweep(sweep);
    if (synth_cmd->parsed()) return dmvr::run_synth(synth);
    return run_compare(compare);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dmvr: error: %s\n", e.what());
    return 1;
  }
}
