// Synthetic volumes: the Marschner-Lobb value and analytic gradient, quantisation of the sampled
// volumes, the sphere's radius and edge, the phantom's determinism and range, degenerate sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <random>
#include <string>

#include <glm/geometric.hpp>

#include "dmvr/error.h"
#include "dmvr/synthetic.h"
#include "dmvr/volume.h"

namespace {

// Seed from DMVR_TEST_SEED when set, so that a failure can be replayed; printed either way.
std::uint32_t test_seed() {
  std::uint32_t seed = 20010611;
  if (const char* text = std::getenv("DMVR_TEST_SEED")) seed = std::strtoul(text, nullptr, 10);
  std::cout << "seed " << seed << " (set DMVR_TEST_SEED to replay)\n";
  return seed;
}

glm::dvec3 random_unit_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  const double x = coordinate(rng), y = coordinate(rng), z = coordinate(rng);
  return {x, y, z};
}

TEST(SyntheticMarschnerLobb, KnownValues) {
  // On the z axis r = 0: rho_r = cos(2 pi f_M) = 1, so rho = (1 - sin(pi z/2) + 2 alpha) / 2.5.
  EXPECT_NEAR(dmvr::marschner_lobb({0, 0, 0}), (1.0 + 0.5) / 2.5, 1e-12);
  EXPECT_NEAR(dmvr::marschner_lobb({0, 0, 1}), 0.5 / 2.5, 1e-12);
  EXPECT_NEAR(dmvr::marschner_lobb({0, 0, -1}), 2.5 / 2.5, 1e-12);
  // r = 1: cos(pi/2) = 0, rho_r = cos(0) = 1 as well.
  EXPECT_NEAR(dmvr::marschner_lobb({1, 0, 0}), 1.5 / 2.5, 1e-12);
}

TEST(SyntheticMarschnerLobb, GradientMatchesCentralDifferences) {
  std::mt19937 rng(test_seed());
  constexpr double h = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 p = random_unit_point(rng);
    const glm::dvec3 gradient = dmvr::marschner_lobb_gradient(p);
    for (int axis = 0; axis < 3; ++axis) {
      glm::dvec3 step{0.0};
      step[axis] = h;
      const double difference =
          (dmvr::marschner_lobb(p + step) - dmvr::marschner_lobb(p - step)) / (2.0 * h);
      const double error = std::abs(difference - gradient[axis]);
      worst = std::max(worst, error);
      ASSERT_LT(error, 1e-6 * (1.0 + std::abs(difference)))
          << "point (" << p.x << "," << p.y << "," << p.z << ") axis " << axis;
    }
  }
  std::cout << "largest gradient error " << worst << "\n";
}

TEST(SyntheticMarschnerLobb, GradientIsFiniteOnTheZAxis) {
  for (double z : {-1.0, -0.3, 0.0, 0.7, 1.0}) {
    const glm::dvec3 g = dmvr::marschner_lobb_gradient({0.0, 0.0, z});
    EXPECT_TRUE(std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.z)) << z;
    EXPECT_NEAR(g.x, 0.0, 1e-9);
    EXPECT_NEAR(g.y, 0.0, 1e-9);
    // Approaching the axis gives the same gradient as on it.
    const glm::dvec3 near = dmvr::marschner_lobb_gradient({1e-7, 0.0, z});
    EXPECT_NEAR(near.z, g.z, 1e-9);
    EXPECT_NEAR(near.x, 0.0, 1e-5);
  }
}

TEST(SyntheticMarschnerLobb, ValuesStayInTheUnitRange) {
  std::mt19937 rng(test_seed());
  double lowest = 1.0, highest = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double value = dmvr::marschner_lobb(random_unit_point(rng));
    lowest = std::min(lowest, value);
    highest = std::max(highest, value);
  }
  EXPECT_GE(lowest, 0.0);
  EXPECT_LE(highest, 1.0);
  EXPECT_LT(lowest, 0.05);  // the function does use most of its range
  EXPECT_GT(highest, 0.95);
}

TEST(SyntheticMarschnerLobb, VoxelToUnitMapping) {
  const glm::ivec3 dims{41, 21, 1};
  EXPECT_EQ(dmvr::marschner_lobb_voxel_to_unit({0, 0, 0}, dims), glm::dvec3(-1, -1, 0));
  EXPECT_EQ(dmvr::marschner_lobb_voxel_to_unit({40, 20, 0}, dims), glm::dvec3(1, 1, 0));
  EXPECT_EQ(dmvr::marschner_lobb_voxel_to_unit({20, 5, 0}, dims), glm::dvec3(0, -0.5, 0));
  EXPECT_DOUBLE_EQ(dmvr::marschner_lobb_voxel_to_unit({30.5, 0, 0}, dims).x, 0.525);
}

TEST(SyntheticMarschnerLobb, GridMatchesTheAnalyticValueWithinHalfAStep) {
  for (int bits : {8, 16}) {
    const glm::ivec3 dims{41, 41, 41};
    const dmvr::Volume volume = dmvr::make_marschner_lobb(dims, bits);
    EXPECT_EQ(volume.dims, dims);
    EXPECT_EQ(volume.bits, bits);
    EXPECT_EQ(volume.spacing, glm::dvec3(1.0));
    const double max_stored = volume.max_stored();
    for (int z = 0; z < dims.z; ++z) {
      for (int y = 0; y < dims.y; ++y) {
        for (int x = 0; x < dims.x; ++x) {
          const double expected =
              dmvr::marschner_lobb(dmvr::marschner_lobb_voxel_to_unit(glm::dvec3(x, y, z), dims));
          ASSERT_LE(std::abs(volume.at(x, y, z) / max_stored - expected), 0.5 / max_stored + 1e-12)
              << bits << " bits, voxel " << x << "," << y << "," << z;
        }
      }
    }
  }
}

TEST(SyntheticSphere, InsideFullOutsideEmptyHalfAtTheRadius) {
  const glm::ivec3 dims{64, 48, 40};
  const dmvr::Volume volume = dmvr::make_sphere(dims, 8);
  const double radius = dmvr::sphere_radius(dims);
  const glm::dvec3 centre = dmvr::sphere_centre(dims);
  EXPECT_DOUBLE_EQ(radius, 0.4 * 39);
  EXPECT_EQ(centre, glm::dvec3(31.5, 23.5, 19.5));
  int partial = 0;
  for (int z = 0; z < dims.z; ++z) {
    for (int y = 0; y < dims.y; ++y) {
      for (int x = 0; x < dims.x; ++x) {
        const double distance = glm::length(glm::dvec3(x, y, z) - centre);
        const uint16_t value = volume.at(x, y, z);
        if (distance <= radius - dmvr::kSphereEdgeWidth / 2) {
          ASSERT_EQ(value, 255) << x << "," << y << "," << z;
        } else if (distance >= radius + dmvr::kSphereEdgeWidth / 2) {
          ASSERT_EQ(value, 0) << x << "," << y << "," << z;
        } else {
          ++partial;
          const double expected =
              (radius + dmvr::kSphereEdgeWidth / 2 - distance) / dmvr::kSphereEdgeWidth * 255.0;
          ASSERT_NEAR(value, expected, 0.5 + 1e-9);
        }
      }
    }
  }
  EXPECT_GT(partial, 0);  // the edge is a ramp, not a step
  const dmvr::Volume wide = dmvr::make_sphere(dims, 16);
  EXPECT_EQ(wide.at(31, 23, 19), 65535);
  EXPECT_EQ(wide.at(0, 0, 0), 0);
}

TEST(SyntheticPhantom, DeterministicInRangeAndStructured) {
  const glm::ivec3 dims{48, 56, 40};
  for (int bits : {8, 16}) {
    const dmvr::Volume first = dmvr::make_phantom(dims, bits);
    const dmvr::Volume second = dmvr::make_phantom(dims, bits);
    EXPECT_EQ(first.voxels, second.voxels);
    EXPECT_EQ(first.dims, dims);
    EXPECT_EQ(first.bits, bits);
    const uint16_t highest = *std::max_element(first.voxels.begin(), first.voxels.end());
    EXPECT_LE(highest, first.max_stored());
    EXPECT_EQ(highest, first.max_stored());  // the skull is at full density
  }
  // Along the y axis: air, skull, brain, a ventricle-free centre, skull, air.
  EXPECT_EQ(dmvr::phantom_density({0, 0.99, 0}), 0.0);
  EXPECT_DOUBLE_EQ(dmvr::phantom_density({0, 0.90, 0}), 1.0);
  EXPECT_DOUBLE_EQ(dmvr::phantom_density({0, 0, 0}), 0.25);
  EXPECT_DOUBLE_EQ(dmvr::phantom_density({0.22, 0, 0}), 0.10);       // a ventricle
  EXPECT_DOUBLE_EQ(dmvr::phantom_density({0.06, -0.605, 0}), 0.80);  // a small bright feature
  std::mt19937 rng(test_seed());
  for (int i = 0; i < 10000; ++i) {
    const double d = dmvr::phantom_density(random_unit_point(rng));
    ASSERT_GE(d, 0.0);
    ASSERT_LE(d, 1.0);
  }
}

TEST(SyntheticConstant, EveryVoxelHoldsTheValue) {
  const dmvr::Volume volume = dmvr::make_constant({3, 4, 5}, 16, 1234);
  EXPECT_EQ(volume.count(), 60u);
  EXPECT_TRUE(std::all_of(volume.voxels.begin(), volume.voxels.end(),
                          [](uint16_t v) { return v == 1234; }));
  EXPECT_THROW(dmvr::make_constant({3, 4, 5}, 8, 256), dmvr::Error);
}

TEST(SyntheticByName, DegenerateSizesWork) {
  for (const char* kind : {"sphere", "phantom", "marschner_lobb"}) {
    for (glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(1, 9, 1), glm::ivec3(7, 1, 3)}) {
      const dmvr::Volume volume = dmvr::make_synthetic(kind, dims, 8);
      EXPECT_EQ(volume.dims, dims) << kind;
      EXPECT_EQ(volume.voxels.size(), volume.count()) << kind;
    }
  }
  // A 1xNx1 sphere is a line through the centre: full in the middle, empty at the ends.
  const dmvr::Volume line = dmvr::make_sphere({1, 21, 1}, 8);
  EXPECT_DOUBLE_EQ(dmvr::sphere_radius({1, 21, 1}), 8.0);
  EXPECT_EQ(line.at(0, 10, 0), 255);
  EXPECT_EQ(line.at(0, 0, 0), 0);
  EXPECT_EQ(line.at(0, 20, 0), 0);
  // 1x1x1 Marschner-Lobb samples the centre of the cube.
  EXPECT_EQ(dmvr::make_marschner_lobb({1, 1, 1}, 16).voxels[0],
            std::lround(dmvr::marschner_lobb({0, 0, 0}) * 65535));
}

void expect_error_containing(const std::function<void()>& make, const std::string& words) {
  try {
    make();
    FAIL() << "no error, expected one containing '" << words << "'";
  } catch (const dmvr::Error& error) {
    EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
  }
}

TEST(SyntheticByName, RejectsUnknownNamesSizesAndWidths) {
  expect_error_containing(
      [] {
        dmvr::make_synthetic("cube", {8, 8, 8}, 8);
      },
      "'cube'; the accepted names are sphere, phantom and marschner_lobb");
  expect_error_containing(
      [] {
        dmvr::make_synthetic("sphere", {8, 0, 8}, 8);
      },
      "make_sphere: dims 8x0x8 are invalid");
  expect_error_containing([] { dmvr::make_synthetic("phantom", {8, 8, -1}, 8); }, "at least 1");
  expect_error_containing(
      [] {
        dmvr::make_synthetic("marschner_lobb", {8, 8, 8}, 12);
      },
      "make_marschner_lobb: bits 12 is not supported");
  expect_error_containing([] { dmvr::make_constant({4096, 4096, 4096}, 8, 0); }, "too large");
}

}  // namespace
