// Sub-cube space leaping in the fixed model (cpp_model/include/dmvr/fixed/space_leap.h,
// docs/interfaces.md §11), in every configuration:
//   - the skip calculator's walk gives each position's sub-cube and exit;
//   - a sub-cube's range holds every density its samples read;
//   - an empty sub-cube's samples are transparent for any table and intervals;
//   - leaping leaves every pixel and termination as they were, composited + leaped samples are
//     the samples without leaping, and the leaped ones are exactly those of the rule (counted
//     sample by sample), on the example scenes and at the extremes (axis-aligned rays on
//     sub-cube faces, rays along edges and through corners, a transfer function opaque at one
//     density only, sub-cubes of 2 and of the whole volume).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/interpolate.h"
#include "dmvr/fixed/pipeline.h"
#include "dmvr/fixed/ray_caster.h"
#include "dmvr/fixed/space_leap.h"
#include "dmvr/fixed/voxel_word.h"
#include "dmvr/fixed_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "dmvr/synthetic.h"

namespace {

namespace fs = std::filesystem;
using dmvr::Formats;
using dmvr::FrameRegisters;
using dmvr::OccupancyMap;
using dmvr::Vec3i;

std::mt19937_64 make_rng() {
  uint64_t seed = 20010701;
  if (const char* t = std::getenv("DMVR_SEED"); t != nullptr && *t != '\0')
    seed = std::strtoull(t, nullptr, 0);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::cout << info->test_suite_name() << "." << info->name() << ": seed " << seed
            << " (set DMVR_SEED to replay)\n";
  return std::mt19937_64(seed);
}

int64_t uniform(std::mt19937_64& rng, int64_t lo, int64_t hi) {
  return std::uniform_int_distribution<int64_t>(lo, hi)(rng);
}

class SpaceLeap : public ::testing::TestWithParam<std::string> {
 protected:
  const Formats f = dmvr::load_formats(dmvr::config_file(GetParam()));
  int64_t top() const { return (int64_t{1} << f.density_bits) - 1; }

  // A volume of stored densities (one table entry per stored unit) as voxel words.
  std::vector<uint32_t> words(const std::vector<int64_t>& densities) const {
    std::vector<uint32_t> out;
    for (int64_t d : densities) out.push_back(dmvr::pack_voxel({d, {0, 0, 0}}, f));
    return out;
  }
};

// The walk against the positions themselves: along random rays (origins before, inside and
// after the grid, on sub-cube faces and one unit beside them; steps of 1/64 to 2 voxels per
// axis, some axes 0), seeking one sample at a time and leaping to the exit, the sub-cube is the
// position's and the exit is the first index whose position lies in another sub-cube.
TEST_P(SpaceLeap, FixedSubcubeWalkIsThePositionsSubcube) {
  std::mt19937_64 rng = make_rng();
  const int64_t one = int64_t{1} << f.pos_frac;
  int64_t longest = 0, leaps = 0;
  for (int i = 0; i < 3000; ++i) {
    const int L = static_cast<int>(uniform(rng, 1, std::min(f.dim_bits, 5)));
    const int64_t cube = one << L;
    const dmvr::SubcubeGrid grid = dmvr::subcube_grid({1 << f.dim_bits, 1 << f.dim_bits,
                                                       1 << f.dim_bits}, L);
    dmvr::FixedRay ray;
    for (int a = 0; a < 3; ++a) {
      if (uniform(rng, 0, 3) > 0)
        ray.step[a] = uniform(rng, one >> 6, 2 * one) * (uniform(rng, 0, 1) ? 1 : -1);
      // Start on a face, one unit inside it, or anywhere, within four sub-cubes of 0.
      const int64_t base = uniform(rng, 0, 3) * cube;
      switch (uniform(rng, 0, 3)) {
        case 0: ray.origin[a] = base; break;
        case 1: ray.origin[a] = base + cube - 1; break;
        case 2: ray.origin[a] = base + 1; break;
        default: ray.origin[a] = base + uniform(rng, 0, cube - 1);
      }
    }
    if (ray.step == Vec3i{}) ray.step[uniform(rng, 0, 2)] = one;
    // The samples from k_first while every position stays in the grid's first four sub-cubes
    // (and at or above 0).
    ray.k_first = uniform(rng, 0, 3);
    for (int a = 0; a < 3; ++a) ray.origin[a] -= ray.k_first * ray.step[a];
    int64_t end = ray.k_first;
    auto inside = [&](int64_t k) {
      const Vec3i p = dmvr::sample_position(ray, k);
      for (int a = 0; a < 3; ++a)
        if (p[a] < 0 || p[a] >= 4 * cube) return false;
      return true;
    };
    while (end - ray.k_first < 5000 && inside(end + 1)) ++end;
    ray.count = end - ray.k_first + 1;
    OccupancyMap map;
    map.grid = grid;
    auto subcube = [&](int64_t k) {
      return map.subcube_of(dmvr::sample_position(ray, k), f.pos_frac);
    };
    dmvr::SubcubeWalk walk(ray, grid, f);
    int64_t exit = ray.k_first;  // the first index past k's sub-cube (found by walking)
    for (int64_t k = ray.k_first; k <= end;) {
      walk.seek(k);
      ASSERT_EQ(walk.subcube(), subcube(k)) << "ray " << i << " at k " << k;
      if (k >= exit) {
        for (exit = k; exit <= end && subcube(exit) == subcube(k);) ++exit;
        longest = std::max(longest, exit - k);
      }
      if (exit <= end) ASSERT_EQ(walk.exit(), exit) << "ray " << i << " at k " << k;
      if (uniform(rng, 0, 1)) {
        k = std::min(walk.exit(), end + 1);
        ++leaps;
      } else {
        ++k;
      }
    }
  }
  EXPECT_GT(longest, 64) << "the steps should cross long sub-cubes too";
  EXPECT_GT(leaps, 1000);
}

// Ranges against the sub-cube's voxels read directly, and against every sample's neighbours.
TEST_P(SpaceLeap, FixedRangesHoldEveryDensityTheSubcubeReads) {
  std::mt19937_64 rng = make_rng();
  for (const Vec3i dims : {Vec3i{13, 7, 20}, Vec3i{16, 16, 16}, Vec3i{1, 9, 2}}) {
    std::vector<int64_t> d(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
    for (int64_t& x : d) x = uniform(rng, 0, top());
    const std::vector<uint32_t> w = words(d);
    for (int L = 1; L <= 5; ++L) {
      const dmvr::SubcubeGrid grid = dmvr::subcube_grid(dims, L);
      const std::vector<dmvr::DensityRange> ranges = dmvr::subcube_ranges(w, dims, grid, f);
      ASSERT_EQ(static_cast<int64_t>(ranges.size()), grid.size());
      const int64_t S = int64_t{1} << L;
      Vec3i c{};
      for (c[2] = 0; c[2] < grid.counts[2]; ++c[2])
        for (c[1] = 0; c[1] < grid.counts[1]; ++c[1])
          for (c[0] = 0; c[0] < grid.counts[0]; ++c[0]) {
            dmvr::DensityRange want{top(), 0};
            for (int64_t z = c[2] * S; z <= std::min((c[2] + 1) * S, dims[2] - 1); ++z)
              for (int64_t y = c[1] * S; y <= std::min((c[1] + 1) * S, dims[1] - 1); ++y)
                for (int64_t x = c[0] * S; x <= std::min((c[0] + 1) * S, dims[0] - 1); ++x) {
                  const int64_t v = d[static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x)];
                  want.lo = std::min(want.lo, v);
                  want.hi = std::max(want.hi, v);
                }
            ASSERT_EQ(ranges[static_cast<std::size_t>(grid.index(c))], want)
                << "sub-cube " << c[0] << " " << c[1] << " " << c[2] << " L " << L;
          }
      // Every sample reads only densities of its sub-cube's range.
      const dmvr::VoxelMemory memory{dims, &w};
      OccupancyMap map;
      map.grid = grid;
      for (int i = 0; i < 2000; ++i) {
        Vec3i p{};
        for (int a = 0; a < 3; ++a) p[a] = uniform(rng, 0, (dims[a] - 1) << f.pos_frac);
        const dmvr::SampleAddress s = dmvr::address_sample(p, f);
        const dmvr::DensityRange& r =
            ranges[static_cast<std::size_t>(grid.index(map.subcube_of(p, f.pos_frac)))];
        for (uint32_t word : memory.read_neighbours(dmvr::neighbour_box(s.base, dims))) {
          const int64_t v = dmvr::unpack_voxel(word, f).density;
          ASSERT_TRUE(v >= r.lo && v <= r.hi) << "a sample reads outside its sub-cube's range";
        }
      }
    }
  }
}

// For random sparse tables and random intervals, with and without OCCUPANCY_ZERO, the map is the
// definition of §11, it has both kinds of sub-cube, and two samples anywhere in an empty
// sub-cube classify transparent.
TEST_P(SpaceLeap, FixedEmptySubcubesHoldOnlyTransparentSamples) {
  std::mt19937_64 rng = make_rng();
  const Vec3i dims{24, 17, 20};
  std::vector<int64_t> d(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  // Smooth blobs of density over a zero background, so that ranges are narrow.
  for (int64_t z = 0, i = 0; z < dims[2]; ++z)
    for (int64_t y = 0; y < dims[1]; ++y)
      for (int64_t x = 0; x < dims[0]; ++x, ++i)
        d[static_cast<std::size_t>(i)] =
            std::max<int64_t>(0, top() - top() * ((x - 8) * (x - 8) + (y - 6) * (y - 6) +
                                                  (z - 12) * (z - 12)) / 60);
  const std::vector<uint32_t> w = words(d);
  const dmvr::VoxelMemory memory{dims, &w};
  const dmvr::Scene scene;
  FrameRegisters regs = dmvr::make_frame_registers(
      scene, dmvr::make_constant({2, 2, 2}, 8, 0), dmvr::VoxelMapping{top(), 0}, f);
  int64_t empty_seen = 0, occupied_seen = 0;
  for (int trial = 0; trial < 60; ++trial) {
    regs.intervals = trial % 3 == 2;
    regs.occupancy_zero = trial % 4 == 3;
    for (dmvr::TfEntry& e : regs.tf) e.a = uniform(rng, 0, 7) == 0 ? uniform(rng, 1, 5) : 0;
    if (trial % 6 == 0) std::fill(regs.tf.begin(), regs.tf.end(), dmvr::TfEntry{});
    regs.interval_count = static_cast<int>(uniform(rng, 1, 8));
    for (dmvr::IntervalRegister& iv : regs.interval) {
      iv.lo = uniform(rng, 0, top() << f.weight_bits);
      iv.hi = std::min(iv.lo + uniform(rng, 0, 3) * uniform(rng, 0, 1 << f.weight_bits),
                       top() << f.weight_bits);
      iv.rgba = {1, 1, 1, 1};
    }
    const int L = static_cast<int>(uniform(rng, 1, 4));
    const dmvr::SubcubeGrid grid = dmvr::subcube_grid(dims, L);
    const std::vector<dmvr::DensityRange> ranges = dmvr::subcube_ranges(w, dims, grid, f);
    const OccupancyMap map = dmvr::occupancy_map(ranges, grid, regs);
    int64_t empty = 0;
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      bool occupied = false;
      if (regs.intervals) {
        for (int n = 0; n < regs.interval_count; ++n)
          occupied |= (ranges[i].lo << f.weight_bits) <= regs.interval[n].hi &&
                      (ranges[i].hi << f.weight_bits) >= regs.interval[n].lo;
      } else {
        for (int64_t j = ranges[i].lo; j <= ranges[i].hi; ++j)
          occupied |= regs.tf[static_cast<std::size_t>(j)].a != 0;
      }
      occupied |= regs.occupancy_zero && ranges[i].hi != 0;
      ASSERT_EQ(map.occupied[i] != 0, occupied) << "sub-cube " << i;
      empty += !occupied;
    }
    ASSERT_EQ(map.empty_subcubes, empty);
    empty_seen += empty;
    occupied_seen += grid.size() - empty;
    auto density_at = [&](const Vec3i& p) {
      const dmvr::SampleAddress s = dmvr::address_sample(p, f);
      return dmvr::interpolate_density(memory.read_neighbours(dmvr::neighbour_box(s.base, dims)),
                                       s.weight, f);
    };
    for (int i = 0; i < 3000; ++i) {
      Vec3i p{}, q{};
      for (int a = 0; a < 3; ++a) p[a] = uniform(rng, 0, (dims[a] - 1) << f.pos_frac);
      const Vec3i c = map.subcube_of(p, f.pos_frac);
      if (!map.empty(c)) continue;
      // A second sample in the same sub-cube, for the interval segment.
      const unsigned sh = static_cast<unsigned>(f.pos_frac + L);
      for (int a = 0; a < 3; ++a)
        q[a] = std::min((c[a] << sh) + uniform(rng, 0, (int64_t{1} << sh) - 1),
                        (dims[a] - 1) << f.pos_frac);
      ASSERT_EQ(dmvr::classify(density_at(p), density_at(q), regs).a, 0)
          << "a sample in an empty sub-cube classifies opaque";
    }
  }
  EXPECT_GT(empty_seen, 0);
  EXPECT_GT(occupied_seen, 0);
}

// The samples of a ray the rule of space_leap.h leaps over, counted one by one up to `end`
// (the last sample the ray composites without leaping).
uint64_t rule_count(const FrameRegisters& regs, const OccupancyMap& map, const dmvr::FixedRay& ray,
                    int64_t end) {
  const int F = regs.formats.pos_frac;
  const int64_t last = ray.k_first + ray.count - 1;
  uint64_t n = 0;
  int64_t run = 0;  // leaped in a row
  for (int64_t k = ray.k_first; k <= end && k < last; ++k) {
    const Vec3i c = map.subcube_of(dmvr::sample_position(ray, k), F);
    const bool leaped =
        map.empty(c) && run < dmvr::kLeapRunMax &&
        !(regs.intervals &&
          (k == ray.k_first || map.subcube_of(dmvr::sample_position(ray, k - 1), F) != c));
    run = leaped ? run + 1 : 0;
    n += leaped;
  }
  return n;
}

// Per pixel: the same colour and termination, composited + leaped = composited before, and the
// leaped samples are those of the rule.
struct LeapTally {
  uint64_t skipped = 0, rays = 0;
};
void expect_same_pixels(const FrameRegisters& regs, const dmvr::VoxelMemory& memory,
                        const OccupancyMap& map, const std::string& label, LeapTally& tally) {
  for (int py = 0; py < regs.height; ++py)
    for (int px = 0; px < regs.width; ++px) {
      const dmvr::PixelResult plain = dmvr::render_ray_fixed(regs, memory, px, py);
      const dmvr::PixelResult leap = dmvr::render_ray_fixed(regs, memory, px, py, &map);
      ASSERT_EQ(leap.rgb, plain.rgb) << label << " pixel " << px << ", " << py;
      ASSERT_EQ(leap.terminated, plain.terminated) << label << " pixel " << px << ", " << py;
      ASSERT_EQ(leap.samples + leap.skipped, plain.samples)
          << label << " pixel " << px << ", " << py;
      const dmvr::FixedRay ray = dmvr::cast_ray(regs, px, py);
      ASSERT_EQ(leap.skipped,
                rule_count(regs, map, ray, ray.k_first + static_cast<int64_t>(plain.samples) - 1))
          << label << " pixel " << px << ", " << py << ": the samples leaped over";
      tally.skipped += leap.skipped;
      ++tally.rays;
    }
}

int whole_volume_log2(const Vec3i& dims) {
  int L = 1;
  while ((int64_t{1} << L) < std::max({dims[0], dims[1], dims[2]})) ++L;
  return L;
}

TEST_P(SpaceLeap, FixedImagesUnchangedOnExampleScenes) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(DMVR_ASSETS) / "scenes"))
    if (e.path().extension() == ".json" && !dmvr::load_scene(e.path()).surface)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  uint64_t skipped_at_16 = 0;
  for (const fs::path& file : files) {
    dmvr::Scene scene = dmvr::load_scene(file);
    if (scene.mode == dmvr::RenderMode::mip) continue;  // leaping needs composite mode
    scene.camera.width = scene.camera.height = 32;
    const dmvr::Volume volume = dmvr::load_scene_volume(scene);
    if (std::max({volume.dims.x, volume.dims.y, volume.dims.z}) > (1 << f.dim_bits)) continue;
    const dmvr::FixedVolume fv = dmvr::prepare_fixed_volume(volume, scene.volume.gradient, f);
    FrameRegisters regs = dmvr::make_frame_registers(scene, volume, fv.mapping, f);
    const dmvr::VoxelMemory memory{fv.dims, &fv.words};
    for (int L : {1, 4, whole_volume_log2(fv.dims)})
      for (bool zero : {false, true}) {
        if (zero && L != 4) continue;
        regs.occupancy_zero = zero;
        const dmvr::SubcubeGrid grid = dmvr::subcube_grid(fv.dims, L);
        const OccupancyMap map =
            dmvr::occupancy_map(dmvr::subcube_ranges(fv.words, fv.dims, grid, f), grid, regs);
        LeapTally tally;
        expect_same_pixels(regs, memory, map,
                           file.stem().string() + " L " + std::to_string(L) +
                               (zero ? " zero voxels" : ""),
                           tally);
        if (L == 4 && !zero) skipped_at_16 += tally.skipped;
      }
  }
  EXPECT_GT(skipped_at_16, 0u) << "the example scenes have empty space to leap over";
}

// One opaque density in an otherwise empty volume: the voxel sits on a sub-cube corner, and rays
// run along the axes on sub-cube faces and one unit beside them, along edges and through
// corners, in both directions, with a table opaque at that density only and with an interval
// [v, v].
TEST_P(SpaceLeap, FixedImagesUnchangedAtTheExtremes) {
  const int64_t v = top() / 2 + 1;
  const int64_t one = int64_t{1} << f.pos_frac;
  for (int L : {1, 2, 3, 5}) {
    const int64_t S = int64_t{1} << L;
    const Vec3i dims{4 * S + 1, 2 * S + 1, 3 * S};
    const Vec3i corner{2 * S, S, S};
    std::vector<int64_t> d(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), 0);
    d[static_cast<std::size_t>((corner[2] * dims[1] + corner[1]) * dims[0] + corner[0])] = v;
    const std::vector<uint32_t> w = words(d);
    const dmvr::VoxelMemory memory{dims, &w};
    dmvr::Scene scene;
    scene.transfer_function = {{0, {0, 0, 0, 0}},
                               {static_cast<double>(v - 1), {0, 0, 0, 0}},
                               {static_cast<double>(v), {1, 1, 1, 1}},
                               {static_cast<double>(v + 1), {0, 0, 0, 0}},
                               {static_cast<double>(top()), {0, 0, 0, 0}}};
    scene.early_ray_termination = 0.5;
    dmvr::Volume shape = dmvr::make_constant({static_cast<int>(dims[0]), static_cast<int>(dims[1]),
                                              static_cast<int>(dims[2])},
                                             8, 0);
    FrameRegisters regs = dmvr::make_frame_registers(scene, shape, dmvr::VoxelMapping{top(), 0}, f);
    regs.width = regs.height = 1;
    regs.org_du = regs.org_dv = regs.dir_du = regs.dir_dv = Vec3i{};
    for (bool intervals : {false, true}) {
      regs.intervals = intervals;
      regs.interval_count = 1;
      const int64_t white = int64_t{1} << f.color_bits;
      regs.interval[0] = {v << f.weight_bits, v << f.weight_bits,
                          {white, white, white, int64_t{1} << f.alpha_bits}};
      for (int L_map : {L, whole_volume_log2(dims)}) {
        const dmvr::SubcubeGrid grid = dmvr::subcube_grid(dims, L_map);
        const OccupancyMap map =
            dmvr::occupancy_map(dmvr::subcube_ranges(w, dims, grid, f), grid, regs);
        LeapTally tally;
        uint64_t lit = 0;
        // Offsets from the corner's lines: on the face, one unit below and above it.
        for (int64_t du : {int64_t{0}, int64_t{-1}, int64_t{1}, one / 2})
          for (int64_t dv : {int64_t{0}, int64_t{-1}, int64_t{1}})
            for (int axis = 0; axis < 4; ++axis)  // x, y, z, and the diagonal
              for (int sign : {1, -1}) {
                Vec3i dir{}, org = corner;
                for (int a = 0; a < 3; ++a) org[a] *= one;
                if (axis < 3) {
                  dir[axis] = sign << f.dir_frac;
                  org[(axis + 1) % 3] += du;
                  org[(axis + 2) % 3] += dv;
                  org[axis] = sign > 0 ? -one : (dims[axis] + 1) * one;
                } else {
                  dir = {sign << f.dir_frac, sign << f.dir_frac, sign << f.dir_frac};
                  org[0] += du;
                  org[1] += dv;
                }
                regs.org_00 = org;
                regs.dir_00 = dir;
                const std::string label = "L " + std::to_string(L) + " map L " +
                                          std::to_string(L_map) + (intervals ? " intervals" : "") +
                                          " axis " + std::to_string(axis) + " sign " +
                                          std::to_string(sign) + " du " + std::to_string(du) +
                                          " dv " + std::to_string(dv);
                expect_same_pixels(regs, memory, map, label, tally);
                if (HasFatalFailure()) return;
                lit += dmvr::render_ray_fixed(regs, memory, 0, 0).rgb[0] > 0;
              }
        EXPECT_GT(lit, 0u) << "L " << L << ": some rays must meet the opaque voxel";
        if (L_map == L) EXPECT_GT(tally.skipped, 0u) << "L " << L << ": rays leap the empty space";
      }
    }
  }
}

// An empty volume in one sub-cube: a ray along it leaps kLeapRunMax samples, composites one, and
// so on to its last (interval mode composites its first too).
TEST_P(SpaceLeap, FixedLeapRunsAreCapped) {
  const Vec3i dims{200, 3, 3};
  const std::vector<uint32_t> w(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), 0);
  const dmvr::VoxelMemory memory{dims, &w};
  dmvr::Scene scene;
  const double v = static_cast<double>(top());
  scene.transfer_function = {{0, {0, 0, 0, 0}}, {v - 1, {0, 0, 0, 0}}, {v, {1, 1, 1, 1}}};
  scene.step = 0.25;
  const dmvr::Volume shape = dmvr::make_constant({200, 3, 3}, 8, 0);
  FrameRegisters regs = dmvr::make_frame_registers(scene, shape, dmvr::VoxelMapping{top(), 0}, f);
  regs.width = regs.height = 1;
  regs.org_du = regs.org_dv = regs.dir_du = regs.dir_dv = Vec3i{};
  const int64_t one = int64_t{1} << f.pos_frac;
  regs.org_00 = {-one, one, one};
  regs.dir_00 = {int64_t{1} << f.dir_frac, 0, 0};
  for (bool intervals : {false, true}) {
    regs.intervals = intervals;
    regs.interval_count = 1;
    regs.interval[0] = {top() << f.weight_bits, top() << f.weight_bits, {0, 0, 0, 1}};
    const dmvr::SubcubeGrid grid = dmvr::subcube_grid(dims, whole_volume_log2(dims));
    const OccupancyMap map =
        dmvr::occupancy_map(dmvr::subcube_ranges(w, dims, grid, f), grid, regs);
    ASSERT_EQ(map.empty_subcubes, 1);
    const int64_t n = dmvr::cast_ray(regs, 0, 0).count;
    ASSERT_GT(n, 3 * dmvr::kLeapRunMax);
    const dmvr::PixelResult r = dmvr::render_ray_fixed(regs, memory, 0, 0, &map);
    const int64_t free = intervals ? 2 : 1;  // composited whatever the runs
    EXPECT_EQ(static_cast<int64_t>(r.samples), free + (n - free) / (dmvr::kLeapRunMax + 1))
        << (intervals ? "intervals" : "table");
    EXPECT_EQ(static_cast<int64_t>(r.samples + r.skipped), n);
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, SpaceLeap,
                         ::testing::ValuesIn(dmvr::config_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
