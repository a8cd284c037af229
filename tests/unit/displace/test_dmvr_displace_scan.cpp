// Unit test: hdl/displace/dmvr_displace_scan.sv against dmvr::scan_displace_unit()
// (cpp_model/include/dmvr/fixed/scan_displace.h), bit-exact: the same points (H, role,
// crossing) and the same triangles (point numbers, turned as the base) in the same order, and
// the same counts of scanned and degenerate triangles and rows; driven by
// dmvr/displace/scan_driver.h (as dmvr render --model rtl is) with and without random source
// idles, output stalls and texture latencies. Inputs: a displaced icosphere from random views
// (perspective and parallel, both texture interpolations, image sizes 5 to 90); the teapot,
// whose poles have joined vertices; random triangles with coincident vertices, vertices at the
// same place, on row and pixel centres, flat and sliver triangles and a vertex at the guard
// band; tiny triangles. Also: the single and dual pipelines' second pass (and
// dmvr_displace_raster) against the model's, and a row longer than the emitter's chains raises
// overflow_o. Each run prints its cycles per triangle and per point.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "Vdmvr_displace_raster.h"
#include "Vdmvr_displace_scan.h"
#include "Vdmvr_displace_scan_small.h"
#include "dmvr/displace/scan_driver.h"
#include "dmvr/fixed/scan_displace.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/trace.h"
#include "dmvr/mesh.h"
#include "dmvr/scan_displace.h"
#include "dmvr/surface_render.h"
#include "dmvr/view.h"
#include "scan_beats.h"
#include "unit_test.h"

namespace {

using dmvr::FixedScanInput;
using dmvr::FixedScanVertex;
using dmvr::displace::ScanDriveOptions;
using dmvr::displace::ScanDriveResult;
using dmvr::sim::Rng;

struct Traffic {
  const char* name;
  ScanDriveOptions options;
};
const std::vector<Traffic> kTraffic = {
    {"fast", {.texture_latency = 1}},
    {"stalls", {.texture_latency = 2, .texture_jitter = 8, .idle_percent = 30,
                .stall_percent = 30, .request_stall_percent = 20}},
};

struct Totals {
  std::uint64_t triangles = 0, points = 0, cycles = 0;
};

// The unit's stream is the model's, point for point and triangle for triangle.
void expect_same_stream(const std::string& label, const dmvr::FixedScanStream& got,
                        const dmvr::FixedScanStream& model) {
  EXPECT_EQ(got.points.size(), model.points.size()) << label;
  EXPECT_EQ(got.triangles.size(), model.triangles.size()) << label;
  for (std::size_t k = 0; k < std::min(got.points.size(), model.points.size()); ++k) {
    const auto& a = got.points[k];
    const auto& b = model.points[k];
    if (a.point != b.point || a.role != b.role || a.crossing != b.crossing) {
      ADD_FAILURE() << label << ": point " << k << " is role " << static_cast<int>(a.role)
                    << " crossing " << a.crossing << " H (" << a.point[0] << ", " << a.point[1]
                    << ", " << a.point[2] << ", " << a.point[3] << "), the model's role "
                    << static_cast<int>(b.role) << " crossing " << b.crossing << " H ("
                    << b.point[0] << ", " << b.point[1] << ", " << b.point[2] << ", "
                    << b.point[3] << ")";
      break;
    }
  }
  for (std::size_t k = 0; k < std::min(got.triangles.size(), model.triangles.size());
       ++k) {
    if (got.triangles[k] != model.triangles[k]) {
      const auto& a = got.triangles[k];
      const auto& b = model.triangles[k];
      ADD_FAILURE() << label << ": triangle " << k << " is (" << a[0] << ", " << a[1] << ", "
                    << a[2] << "), the model's (" << b[0] << ", " << b[1] << ", " << b[2] << ")";
      break;
    }
  }
}

// Runs the input through the unit and expects the model's stream and counts.
ScanDriveResult expect_model(dmvr::sim::Clocked<Vdmvr_displace_scan>& sim,
                             const std::string& label, const FixedScanInput& in,
                             ScanDriveOptions options, Rng& rng, Totals& totals) {
  dmvr::FixedScanStream model;
  dmvr::ScanStats stats;
  dmvr::scan_displace_unit(in.triangles, in.settings, model, stats);
  options.seed = rng.next();
  const ScanDriveResult r = dmvr::displace::drive_scan_unit(sim, in, options);
  EXPECT_FALSE(r.error) << label;
  EXPECT_FALSE(r.overflow) << label;
  EXPECT_EQ(r.scanned, stats.scanned_triangles) << label;
  EXPECT_EQ(r.degenerate, stats.degenerate_triangles) << label;
  EXPECT_EQ(r.rows, stats.rows) << label;
  expect_same_stream(label, r.stream, model);
  totals.triangles += in.triangles.size();
  totals.points += r.stream.points.size();
  totals.cycles += r.cycles;
  return r;
}

void report(const std::string& what, const Totals& t) {
  std::printf("%s: %llu triangles, %llu points, %llu cycles: %.1f cycles per triangle, %.2f "
              "per point\n",
              what.c_str(), static_cast<unsigned long long>(t.triangles),
              static_cast<unsigned long long>(t.points),
              static_cast<unsigned long long>(t.cycles),
              static_cast<double>(t.cycles) / static_cast<double>(t.triangles),
              static_cast<double>(t.cycles) / static_cast<double>(t.points));
}

class DisplaceScan : public ::testing::TestWithParam<Traffic> {
 protected:
  std::string name_ = dmvr::unit::current_test_name();
  Rng rng_{dmvr::sim::test_seed(name_)};
  dmvr::sim::Clocked<Vdmvr_displace_scan> sim_{name_, rng_.next(),
                                               dmvr::sim::TraceRequest::from_env(name_)};
  Totals totals_;
};

TEST_P(DisplaceScan, SphereFromRandomViews) {
  const dmvr::TriangleMesh sphere = dmvr::make_icosphere(2);
  dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("waves", 32);
  map.wrap_u = true;
  const auto fraction = [&] { return rng_.below(1000) / 1000.0; };
  for (unsigned view = 0; view < 12; ++view) {
    dmvr::CameraSpec c;
    c.projection = rng_.percent(30) ? dmvr::Projection::parallel : dmvr::Projection::perspective;
    c.azimuth_deg = -180.0 + 360.0 * fraction();
    c.elevation_deg = -89.0 + 178.0 * fraction();
    c.distance = 1.5 + 3.0 * fraction();
    c.width = 5 + static_cast<int>(rng_.below(86));
    c.height = 5 + static_cast<int>(rng_.below(86));
    const double scale = 0.3 * fraction();
    const dmvr::ClipCamera cam =
        dmvr::make_clip_camera(dmvr::make_view(c, glm::dvec3(0.0), 1.0 + scale));
    const auto interpolation = rng_.percent(50) ? dmvr::TextureInterpolation::perspective
                                                : dmvr::TextureInterpolation::screen;
    expect_model(sim_, "view " + std::to_string(view),
                 dmvr::fixed_scan_input(sphere, map, scale, cam, nullptr, interpolation),
                 GetParam().options, rng_, totals_);
  }
  report(std::string("sphere, ") + GetParam().name, totals_);
}

TEST_P(DisplaceScan, TeapotWithJoinedVertices) {
  const dmvr::TriangleMesh teapot = dmvr::load_bezier_patches(
      std::string(DMVR_SHARED_DATA) + "/meshes/newell_teapot.txt", 3);
  const dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("bumps", 16);
  dmvr::CameraSpec c;
  c.azimuth_deg = 30.0;
  c.elevation_deg = 60.0;
  c.width = 48;
  c.height = 40;
  const dmvr::ClipCamera cam =
      dmvr::make_clip_camera(dmvr::make_view(c, glm::dvec3(0.0), 1.05));
  const FixedScanInput in = dmvr::fixed_scan_input(teapot, map, 0.05, cam);
  unsigned two_at_one_place = 0;  // the poles' triangles
  for (const auto& t : in.triangles)
    for (int k = 0; k < 3; ++k)
      two_at_one_place += t[k].sx == t[(k + 1) % 3].sx && t[k].sy == t[(k + 1) % 3].sy;
  ASSERT_GT(two_at_one_place, 10u);
  expect_model(sim_, "teapot", in, GetParam().options, rng_, totals_);
  report(std::string("teapot, ") + GetParam().name, totals_);
}

// Random triangles on a small image, with the unit's corner cases made common.
TEST_P(DisplaceScan, RandomTriangles) {
  std::vector<std::uint16_t> texels(7 * 5);
  for (std::uint16_t& t : texels) t = static_cast<std::uint16_t>(rng_.bits(16));
  FixedScanInput in;
  in.settings = {.width = 24, .height = 20, .perspective = true,
                 .map = {texels.data(), 7, 5, true}};
  const int64_t unit = dmvr::unit::kUnitOne;
  const auto pick = [&](int64_t lo, int64_t hi) { return dmvr::unit::pick(rng_, lo, hi); };
  const auto vertex = [&] {
    FixedScanVertex v{};
    v.sx = pick(-8 * 256, 32 * 256);
    v.sy = pick(-8 * 256, 28 * 256);
    if (rng_.percent(20)) v.sy = (v.sy & ~int64_t{255}) | 128;  // on a row centre
    if (rng_.percent(10)) v.sx = (v.sx & ~int64_t{255}) | 128;
    v.z = pick(-unit, unit);
    v.q = pick(1, unit);
    v.u = pick(0, unit);
    v.v = pick(0, unit);
    for (int64_t& m : v.maximal) m = pick(-(int64_t{1} << 34), int64_t{1} << 34);
    return v;
  };
  for (unsigned k = 0; k < 400; ++k) {
    std::array<FixedScanVertex, 3> t{vertex(), vertex(), vertex()};
    switch (rng_.below(6)) {
      case 0: t[1] = t[0]; break;                                  // coincident
      case 1: t[1].sx = t[0].sx, t[1].sy = t[0].sy; break;          // the same place
      case 2: t[2].sy = t[1].sy; break;                             // flat
      case 3:                                                       // a sliver
        t[2].sx = t[0].sx + (t[1].sx - t[0].sx) / 2;
        t[2].sy = t[0].sy + (t[1].sy - t[0].sy) / 2 + 1;
        break;
      case 4: t[0].sx = -(int64_t{1} << 24); break;                 // at the guard band
      default: break;
    }
    in.triangles.push_back(t);
  }
  expect_model(sim_, "random", in, GetParam().options, rng_, totals_);
  report(std::string("random, ") + GetParam().name, totals_);
}

// Triangles as small as the second pass's (0.8 by 0.35 pixels), 200 alike, crossing no pixel
// row and crossing one, undisplaced: the model's stream, and the cycles per triangle
// (docs/displacement.md, "Cycles").
TEST_P(DisplaceScan, TinyTriangles) {
  std::vector<std::uint16_t> texel(1, 0);
  for (const bool crossing : {false, true}) {
    FixedScanInput in;
    in.settings = {.width = 64, .height = 64, .perspective = false,
                   .map = {texel.data(), 1, 1, false}};
    for (int k = 0; k < 200; ++k) {
      FixedScanVertex a{}, b{}, c{};
      const int64_t x = (k % 50) * 256 + 30, y = (k / 50) * 1024 + (crossing ? 100 : 10);
      a.sx = x, a.sy = y, b.sx = x + 200, b.sy = y + 60, c.sx = x + 40, c.sy = y + 90;
      for (FixedScanVertex* v : {&a, &b, &c}) v->q = dmvr::unit::kUnitOne;
      in.triangles.push_back({a, c, b});
    }
    Totals totals;
    const ScanDriveResult r = expect_model(sim_, crossing ? "one row" : "no row", in,
                                           GetParam().options, rng_, totals);
    EXPECT_EQ(r.rows, crossing ? 200u : 0u);
    report(std::string("tiny triangles, ") + (crossing ? "one row, " : "no row, ") +
               GetParam().name, totals);
  }
}

// The variants of docs/interfaces.md §12.7 on displaced sphere views: the single pipeline's two
// passes send the model's two streams (the second over dmvr::fixed_second_pass of the first);
// the dual pipeline's displacement unit sends the first, its raster unit the second's span
// points as fragments; the dual pipeline takes fewer cycles than the single, and its first
// pass no fewer than the unit alone.
TEST_P(DisplaceScan, SingleAndDualPipelines) {
  const dmvr::TriangleMesh sphere = dmvr::make_icosphere(2);
  dmvr::DisplacementMap map = dmvr::synthetic_displacement_map("waves", 32);
  map.wrap_u = true;
  dmvr::sim::Clocked<Vdmvr_displace_raster> raster(name_ + "_raster", rng_.next());
  Totals single_totals, dual_totals;
  for (unsigned view = 0; view < 4; ++view) {
    dmvr::CameraSpec c;
    c.projection = view == 1 ? dmvr::Projection::parallel : dmvr::Projection::perspective;
    c.azimuth_deg = -180.0 + 360.0 * rng_.below(1000) / 1000.0;
    c.elevation_deg = -60.0 + 120.0 * rng_.below(1000) / 1000.0;
    c.distance = view == 3 ? 1.2 : 2.0 + rng_.below(1000) / 1000.0;  // view 3 partly off screen
    c.width = 16 + static_cast<int>(rng_.below(33));
    c.height = 16 + static_cast<int>(rng_.below(33));
    const dmvr::ClipCamera cam =
        dmvr::make_clip_camera(dmvr::make_view(c, glm::dvec3(0.0), 1.2));
    const FixedScanInput in = dmvr::fixed_scan_input(sphere, map, 0.2, cam);
    const std::string label = "view " + std::to_string(view);
    dmvr::FixedScanStream first, second;
    dmvr::ScanStats stats;
    dmvr::scan_displace_unit(in.triangles, in.settings, first, stats);
    const FixedScanInput pass =
        dmvr::fixed_second_pass(first, in.settings.width, in.settings.height, stats);
    dmvr::scan_displace_unit(pass.triangles, pass.settings, second, stats);
    std::vector<dmvr::displace::Fragment> fragments;
    const int xy = dmvr::kDisplaceFormats.homog_xy_frac;
    for (const auto& p : second.points)
      if (p.role == dmvr::ScanRole::span)
        fragments.push_back({static_cast<unsigned>(p.point[0] >> xy),
                             static_cast<unsigned>(p.point[1] >> xy), p.point[2]});
    ASSERT_GT(fragments.size(), 10u) << label;
    ASSERT_EQ(stats.second_pass_dropped, 0u) << label;

    ScanDriveOptions options = GetParam().options;
    options.seed = rng_.next();
    const ScanDriveResult alone = dmvr::displace::drive_scan_unit(sim_, in, options);
    const auto single = dmvr::displace::drive_single_pipeline(sim_, in, options);
    expect_same_stream(label + ", single, first pass", single.first.stream, first);
    expect_same_stream(label + ", single, second pass", single.second.stream, second);
    const auto dual = dmvr::displace::drive_dual_pipeline(sim_, raster, in, options);
    expect_same_stream(label + ", dual, first pass", dual.first.stream, first);
    EXPECT_EQ(dual.second.scanned, pass.triangles.size()) << label;
    EXPECT_TRUE(dual.fragments == fragments)
        << label << ": the raster unit sent " << dual.fragments.size()
        << " fragments, not the model's " << fragments.size() << " (or others)";
    for (const auto* r : {&single.first, &single.second, &dual.first, &dual.second}) {
      EXPECT_FALSE(r->error) << label;
      EXPECT_FALSE(r->overflow) << label;
    }
    EXPECT_LT(dual.cycles, single.cycles) << label;
    EXPECT_GE(dual.first.cycles, alone.cycles) << label;
    single_totals.triangles += in.triangles.size();
    single_totals.points += first.points.size();
    single_totals.cycles += single.cycles;
    dual_totals.triangles += in.triangles.size();
    dual_totals.points += first.points.size();
    dual_totals.cycles += dual.cycles;
  }
  report(std::string("single pipeline, ") + GetParam().name, single_totals);
  report(std::string("dual pipeline, ") + GetParam().name, dual_totals);
}

INSTANTIATE_TEST_SUITE_P(Traffic, DisplaceScan, ::testing::ValuesIn(kTraffic),
                         [](const auto& info) { return std::string(info.param.name); });

// A row longer than the emitter's chains: overflow_o, which makes the host refuse the mesh.
TEST(DisplaceScanLimits, RowLongerThanTheChainsOverflows) {
  const std::string name = dmvr::unit::current_test_name();
  dmvr::sim::Clocked<Vdmvr_displace_scan_small> sim(name, dmvr::sim::test_seed(name));
  std::vector<std::uint16_t> texels(4, 1000);
  FixedScanInput in;
  in.settings = {.width = 64, .height = 8, .perspective = false,
                 .map = {texels.data(), 2, 2, false}};
  FixedScanVertex a{}, b{}, c{};
  a.sx = 0, a.sy = 0, b.sx = 60 * 256, b.sy = 4 * 256, c.sx = 0, c.sy = 8 * 256;
  for (FixedScanVertex* v : {&a, &b, &c}) v->q = dmvr::unit::kUnitOne;
  in.triangles = {{a, c, b}};
  EXPECT_TRUE(dmvr::displace::drive_scan_unit(sim, in).overflow);
  FixedScanVertex near = b;
  near.sx = 8 * 256;
  in.triangles = {{a, c, near}};
  EXPECT_FALSE(dmvr::displace::drive_scan_unit(sim, in).overflow) << "a small one, after reset";
}

}  // namespace
