// The fixed-point shading units of docs/interfaces.md §8.4-§8.7 (voxel word, interpolation,
// classification, illumination and combiner, compositing and MIP) against the float model's
// corresponding steps, in every configuration of hdl/configs. Each comparison has an error bound
// derived from the widths, stated where it is checked; the worst measured error, the largest
// bound and the worst error/bound ratio are printed per configuration ("[dmvr] ..." lines).
// Random tests print their seed: a fixed default, or DMVR_SEED=<base> to vary or repeat it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "dmvr/fixed/classify.h"
#include "dmvr/fixed/composite.h"
#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/illuminate.h"
#include "dmvr/fixed/interpolate.h"
#include "dmvr/fixed/rsqrt.h"
#include "dmvr/fixed/voxel_word.h"
#include "dmvr/fixed_ops.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/gradient.h"
#include "dmvr/scene.h"
#include "dmvr/transfer_function.h"
#include "dmvr/volume.h"

namespace {

using dmvr::Formats;
using dmvr::FrameRegisters;
using dmvr::TfEntry;
using dmvr::VoxelFields;

// ---------------------------------------------------------------------------------------------
// Configurations, seeds, random numbers, error reports

// Seed of the running test: FNV-1a of its full name mixed with the base (fixed default, or
// $DMVR_SEED, decimal or 0x...), so one base repeats every test of a run.
uint64_t test_seed() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  uint64_t base = 20010917;
  if (const char* text = std::getenv("DMVR_SEED"); text != nullptr && *text != '\0')
    base = std::strtoull(text, nullptr, 0);
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ULL;
  uint64_t z = (base ^ h) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  std::printf("[dmvr] %s: seed %" PRIu64 " (base %" PRIu64 "; repeat with DMVR_SEED=%" PRIu64
              ")\n",
              name.c_str(), z, base, base);
  std::fflush(stdout);
  return z;
}

class Rand {
 public:
  explicit Rand(uint64_t seed) : g_(seed) {}
  int64_t range(int64_t lo, int64_t hi) {
    return std::uniform_int_distribution<int64_t>(lo, hi)(g_);
  }
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g_); }
  bool chance(double p) { return real(0.0, 1.0) < p; }
  glm::dvec3 unit() {
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
      const glm::dvec3 v{n(g_), n(g_), n(g_)};
      if (glm::length(v) > 1e-6) return glm::normalize(v);
    }
  }

 private:
  std::mt19937_64 g_;
};

// Worst error over a test, with the (possibly per-case) bound it was checked against.
struct Worst {
  double error = 0.0, bound = 0.0, ratio = 0.0;
  void add(double e, double b) {
    error = std::max(error, e);
    bound = std::max(bound, b);
    if (b > 0.0) ratio = std::max(ratio, e / b);
  }
  void print(const std::string& what, const std::string& config, const char* unit) const {
    std::printf("[dmvr] %s (%s): worst error %.4g %s, largest bound %.4g, worst error/bound %.3f\n",
                what.c_str(), config.c_str(), error, unit, bound, ratio);
    std::fflush(stdout);
  }
};

constexpr double kSlack = 1e-9;  // double rounding of the references, far below any LSB here

int64_t pow2(int n) { return int64_t{1} << n; }

class ConfigTest : public ::testing::TestWithParam<std::string> {
 protected:
  const std::string config = GetParam();
  Formats f = dmvr::load_formats(dmvr::config_file(GetParam()));  // a test may vary it
  int D() const { return f.density_bits; }
  int G() const { return f.gradient_bits; }
  int W() const { return f.weight_bits; }
  int C() const { return f.color_bits; }
  int A() const { return f.alpha_bits; }
  int Q() const { return f.accum_bits; }
  int NF() const { return f.normal_frac; }
  int P() const { return f.spec_index_bits; }
  int64_t density_max() const { return pow2(D()) - 1; }
  int64_t gradient_max() const { return pow2(G() - 1) - 1; }
  int64_t gradient_min() const { return -pow2(G() - 1); }

  VoxelFields random_fields(Rand& r) const {
    VoxelFields v;
    v.density = r.chance(0.1) ? (r.chance(0.5) ? 0 : density_max()) : r.range(0, density_max());
    for (int64_t& g : v.gradient)
      g = r.chance(0.1) ? (r.chance(0.5) ? gradient_min() : gradient_max())
                        : r.range(gradient_min(), gradient_max());
    return v;
  }
};

// ---------------------------------------------------------------------------------------------
// §8.4 voxel word

class VoxelWord : public ConfigTest {};

TEST_P(VoxelWord, RoundTripAndFieldPositions) {
  Rand r(test_seed());
  const int used = D() + 3 * G();
  for (int i = 0; i < 20000; ++i) {
    const VoxelFields v = random_fields(r);
    const uint32_t word = dmvr::pack_voxel(v, f);
    ASSERT_EQ(dmvr::unpack_voxel(word, f), v) << "word " << word;
    ASSERT_EQ(uint64_t{word} >> used, 0u) << "bits above D + 3G must be zero";
  }
  // Field positions: density at [D-1:0], g_a at [D+(a+1)G-1 : D+aG], two's complement.
  VoxelFields d;
  d.density = density_max();
  EXPECT_EQ(dmvr::pack_voxel(d, f), uint64_t(density_max()));
  const uint64_t gmask = uint64_t(pow2(G()) - 1);
  for (int a = 0; a < 3; ++a) {
    VoxelFields g;
    g.gradient[a] = -1;
    EXPECT_EQ(dmvr::pack_voxel(g, f), gmask << (D() + a * G())) << "axis " << a;
    EXPECT_EQ(dmvr::unpack_voxel(dmvr::pack_voxel(g, f), f), g);
    g.gradient[a] = gradient_min();
    EXPECT_EQ(dmvr::pack_voxel(g, f), uint64_t{1} << (D() + a * G() + G() - 1)) << "axis " << a;
    EXPECT_EQ(dmvr::unpack_voxel(dmvr::pack_voxel(g, f), f), g);
    g.gradient[a] = gradient_max();
    EXPECT_EQ(dmvr::unpack_voxel(dmvr::pack_voxel(g, f), f), g);
  }
  // Bits above the fields are ignored when unpacking.
  if (used < 32) {
    const uint32_t high = ~uint32_t((uint64_t{1} << used) - 1);
    for (int i = 0; i < 1000; ++i) {
      const VoxelFields v = random_fields(r);
      EXPECT_EQ(dmvr::unpack_voxel(dmvr::pack_voxel(v, f) | high, f), v);
    }
  }
}

TEST_P(VoxelWord, OutOfRangeFieldsSaturateWithoutTouchingTheirNeighbours) {
  VoxelFields v;
  v.density = density_max() + 1;
  v.gradient[0] = gradient_max() + 1;
  v.gradient[1] = gradient_min() - 1;
  v.gradient[2] = 0;
  VoxelFields want;
  want.density = density_max();
  want.gradient[0] = gradient_max();
  want.gradient[1] = gradient_min();
  EXPECT_EQ(dmvr::unpack_voxel(dmvr::pack_voxel(v, f), f), want);
  v = {};
  v.density = -7;
  v.gradient[2] = int64_t{1} << 40;
  want = {};
  want.gradient[2] = gradient_max();
  EXPECT_EQ(dmvr::unpack_voxel(dmvr::pack_voxel(v, f), f), want);
  v = {};
  v.gradient[0] = -(int64_t{1} << 40);
  v.gradient[1] = -1;
  want = {};
  want.gradient[0] = gradient_min();
  want.gradient[1] = -1;
  EXPECT_EQ(dmvr::unpack_voxel(dmvr::pack_voxel(v, f), f), want);
}

int bit_length(uint64_t v) {
  int n = 0;
  for (; v != 0; v >>= 1) ++n;
  return n;
}

// The host mapping of §8.4 (host_setup) through pack_voxel: density field
// round(v·(2^D - 1)/R_v) half up with R_v = 2^bitlen(vmax) - 1, gradient field within half an
// LSB of g·2^e, e the largest exponent keeping every component within 2^(G-1) - 1.
TEST_P(VoxelWord, HostMappingOfAVolume) {
  Rand r(test_seed());
  for (int trial = 0; trial < 6; ++trial) {
    dmvr::Volume vol;
    vol.dims = {6, 5, 4};
    vol.bits = trial % 2 == 0 ? 16 : 8;
    const int top = trial % 2 == 0 ? static_cast<int>(r.range(1, 16)) : 8;
    vol.voxels.resize(vol.count());
    for (auto& v : vol.voxels) v = static_cast<uint16_t>(r.range(0, pow2(top) - 1));
    vol.voxels[3] = static_cast<uint16_t>(pow2(top) - 1);  // vmax: the last entry exactly
    const std::vector<glm::dvec3> grads =
        dmvr::voxel_gradients(vol, trial < 3 ? dmvr::GradientFilter::central
                                             : dmvr::GradientFilter::sobel);
    const dmvr::VoxelMapping m = dmvr::voxel_mapping(vol, grads, f);
    const uint16_t vmax = *std::max_element(vol.voxels.begin(), vol.voxels.end());
    const int64_t range = pow2(bit_length(vmax)) - 1;
    EXPECT_EQ(m.density_range, range);
    const std::vector<uint32_t> words = dmvr::make_voxel_words(vol, grads, m, f);
    ASSERT_EQ(words.size(), vol.count());
    double gmax = 0.0;
    int64_t field_max = 0;
    for (std::size_t i = 0; i < words.size(); ++i) {
      const VoxelFields v = dmvr::unpack_voxel(words[i], f);
      const double exact = double(vol.voxels[i]) * double(density_max()) / double(range);
      ASSERT_EQ(v.density, int64_t(std::floor(exact + 0.5))) << i;
      for (int a = 0; a < 3; ++a) {
        const double want = std::ldexp(grads[i][a], m.gradient_exponent);
        ASSERT_LE(std::abs(double(v.gradient[a]) - want), 0.5 + kSlack) << i << " axis " << a;
        gmax = std::max(gmax, std::abs(grads[i][a]));
        field_max = std::max(field_max, std::abs(v.gradient[a]));
      }
    }
    EXPECT_LE(field_max, gradient_max());
    if (gmax > 0.0) {
      EXPECT_GT(std::ldexp(gmax, m.gradient_exponent + 1), double(gradient_max()))
          << "e must be the largest exponent that fits";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// §8.4 interpolation

class Interpolate : public ConfigTest {
 protected:
  // The float model's trilinear interpolation (sample_density, sample_gradient) of the same
  // field values on a 2x2x2 volume at position w / 2^W: the exact real interpolation, up to
  // double rounding. Returned in the fixed result's units (field · 2^W).
  struct Exact {
    double density;
    double gradient[3];
  };
  Exact exact(const std::array<VoxelFields, 8>& v, const dmvr::Vec3i& w) const {
    dmvr::Volume vol;
    vol.dims = {2, 2, 2};
    vol.bits = 16;
    vol.voxels.resize(8);
    std::vector<glm::dvec3> grads(8);
    for (int i = 0; i < 8; ++i) {  // Volume::index(x, y, z) = x + 2y + 4z: the word order
      vol.voxels[i] = static_cast<uint16_t>(v[i].density);
      grads[i] = {double(v[i].gradient[0]), double(v[i].gradient[1]), double(v[i].gradient[2])};
    }
    const dmvr::FloatVolume fv{&vol, grads};
    const double one = double(pow2(W()));
    const glm::dvec3 p{w[0] / one, w[1] / one, w[2] / one};
    const glm::dvec3 g = dmvr::sample_gradient(fv, p);
    return {dmvr::sample_density(fv, p) * one, {g.x * one, g.y * one, g.z * one}};
  }
  std::array<uint32_t, 8> words(const std::array<VoxelFields, 8>& v) const {
    std::array<uint32_t, 8> out{};
    for (int i = 0; i < 8; ++i) out[i] = dmvr::pack_voxel(v[i], f);
    return out;
  }
};

// Bound: the x stage is exact; the y and z stages each round half up, an error in (-1/2, 1/2]
// LSB (LSB = 2^-W field units); the z stage's convex combination carries the y stage's errors
// unamplified, so |fixed - exact| <= 1 LSB for density and each gradient component.
TEST_P(Interpolate, RandomWordsAgainstExactTrilinear) {
  Rand r(test_seed());
  Worst wd, wg;
  for (int i = 0; i < 20000; ++i) {
    std::array<VoxelFields, 8> v;
    for (auto& x : v) x = random_fields(r);
    dmvr::Vec3i w;
    for (auto& x : w) x = r.chance(0.05) ? pow2(W()) : r.range(0, pow2(W()) - 1);
    const dmvr::InterpolatedSample s = dmvr::interpolate(words(v), w, f);
    ASSERT_EQ(dmvr::interpolate_density(words(v), w, f), s.density);
    const Exact e = exact(v, w);
    const double ed = std::abs(double(s.density) - e.density);
    wd.add(ed, 1.0);
    ASSERT_LE(ed, 1.0 + kSlack) << "density, trial " << i;
    for (int a = 0; a < 3; ++a) {
      const double eg = std::abs(double(s.gradient[a]) - e.gradient[a]);
      wg.add(eg, 1.0);
      ASSERT_LE(eg, 1.0 + kSlack) << "gradient " << a << ", trial " << i;
    }
    // Within the hull of the eight field values.
    int64_t lo = v[0].density, hi = v[0].density;
    for (const auto& x : v) lo = std::min(lo, x.density), hi = std::max(hi, x.density);
    ASSERT_GE(s.density, lo * pow2(W()));
    ASSERT_LE(s.density, hi * pow2(W()));
  }
  wd.print("interpolate density", config, "LSB(2^-W)");
  wg.print("interpolate gradient", config, "LSB(2^-W)");
}

TEST_P(Interpolate, ZeroAndFullWeightsAreExact) {
  Rand r(test_seed());
  for (int i = 0; i < 200; ++i) {
    std::array<VoxelFields, 8> v;
    for (auto& x : v) x = random_fields(r);
    for (int corner = 0; corner < 8; ++corner) {
      const dmvr::Vec3i w{(corner & 1) ? pow2(W()) : 0, (corner & 2) ? pow2(W()) : 0,
                          (corner & 4) ? pow2(W()) : 0};
      const dmvr::InterpolatedSample s = dmvr::interpolate(words(v), w, f);
      ASSERT_EQ(s.density, v[corner].density * pow2(W())) << "corner " << corner;
      for (int a = 0; a < 3; ++a)
        ASSERT_EQ(s.gradient[a], v[corner].gradient[a] * pow2(W())) << "corner " << corner;
    }
  }
}

TEST_P(Interpolate, ConstantMaximalAndZeroWordsAreExact) {
  Rand r(test_seed());
  auto constant = [&](int64_t d, int64_t g) {
    std::array<VoxelFields, 8> v;
    for (auto& x : v) x = {d, {g, g, g}};
    return v;
  };
  const std::array<VoxelFields, 8> cases[] = {
      constant(density_max(), gradient_max()), constant(density_max(), gradient_min()),
      constant(0, 0), constant(r.range(0, density_max()), r.range(gradient_min(), gradient_max()))};
  for (const auto& v : cases) {
    for (int i = 0; i < 2000; ++i) {
      dmvr::Vec3i w;
      for (auto& x : w) x = r.range(0, pow2(W()));
      const dmvr::InterpolatedSample s = dmvr::interpolate(words(v), w, f);
      ASSERT_EQ(s.density, v[0].density * pow2(W()));
      for (int a = 0; a < 3; ++a) ASSERT_EQ(s.gradient[a], v[0].gradient[a] * pow2(W()));
    }
  }
  // Zero gradients with arbitrary densities stay exactly zero.
  for (int i = 0; i < 2000; ++i) {
    std::array<VoxelFields, 8> v;
    for (auto& x : v) x = {r.range(0, density_max()), {0, 0, 0}};
    dmvr::Vec3i w;
    for (auto& x : w) x = r.range(0, pow2(W()) - 1);
    const dmvr::InterpolatedSample s = dmvr::interpolate(words(v), w, f);
    for (int a = 0; a < 3; ++a) ASSERT_EQ(s.gradient[a], 0);
  }
  // Alternating extremes: the widest products the stages see, still within 1 LSB.
  for (int i = 0; i < 2000; ++i) {
    std::array<VoxelFields, 8> v;
    for (auto& x : v) {
      const bool up = r.chance(0.5);
      x = {up ? density_max() : 0,
           {up ? gradient_max() : gradient_min(), up ? gradient_min() : gradient_max(),
            r.chance(0.5) ? gradient_min() : gradient_max()}};
    }
    dmvr::Vec3i w;
    for (auto& x : w) x = r.range(0, pow2(W()) - 1);
    const dmvr::InterpolatedSample s = dmvr::interpolate(words(v), w, f);
    const Exact e = exact(v, w);
    ASSERT_LE(std::abs(double(s.density) - e.density), 1.0 + kSlack);
    for (int a = 0; a < 3; ++a)
      ASSERT_LE(std::abs(double(s.gradient[a]) - e.gradient[a]), 1.0 + kSlack);
  }
}

// ---------------------------------------------------------------------------------------------
// §8.5 classification

// A transfer function, the stored value of the table's last entry (R_v) and the step.
struct TfCase {
  std::vector<dmvr::TransferPoint> points;  // empty: the float model's default ramp
  double max_stored = 255.0;
  int64_t range = 255;
  double step = 1.0;
  bool mip = false;
};

class Classify : public ConfigTest {
 protected:
  // Stored density of a (fractional) table position: x·R_v/(2^D - 1).
  double stored(const TfCase& c, double x) const {
    return x * double(c.range) / double(density_max());
  }
  TfCase random_case(Rand& r) const {
    TfCase c;
    const int len = static_cast<int>(r.range(std::max(1, D() - 2), std::min(16, D() + 4)));
    c.range = pow2(len) - 1;
    c.max_stored = len <= 8 ? 255.0 : 65535.0;
    const double top = double(c.range);
    const double steps[] = {0.25, 0.5, 1.0, 2.0};
    c.step = steps[r.range(0, 3)];
    c.mip = r.chance(0.25);
    if (r.chance(0.15)) return c;  // the default ramp
    const int n = static_cast<int>(r.range(2, 6));
    std::vector<double> d;
    for (int i = 0; i < n; ++i) d.push_back(r.real(-0.1 * top, 1.1 * top));
    std::sort(d.begin(), d.end());
    // Mostly smooth functions (segments of at least 8 table entries), some steep ones; no
    // vertical steps.
    const double gap = r.chance(0.7) ? stored(c, 8.0) : 1.0;
    for (int i = 1; i < n; ++i) d[i] = std::max(d[i], d[i - 1] + gap);
    for (int i = 0; i < n; ++i)
      c.points.push_back({d[i], {r.real(0, 1), r.real(0, 1), r.real(0, 1),
                                 r.chance(0.2) ? (r.chance(0.5) ? 0.0 : 1.0) : r.real(0, 1)}});
    return c;
  }
  // The table of §8.5, by hand: entry j at stored density j·2^s_d, round(c·2^C),
  // round(a_s·2^A) with the step correction unless MIP.
  std::vector<TfEntry> table(const TfCase& c) const {
    const dmvr::TransferFunction tf(c.points, c.max_stored);
    std::vector<TfEntry> t(std::size_t(pow2(D())));
    for (std::size_t j = 0; j < t.size(); ++j) {
      const dmvr::Rgba v = tf(stored(c, double(j)));
      const double a = c.mip ? v[3] : dmvr::correct_opacity(v[3], c.step);
      t[j] = {std::llround(std::ldexp(v[0], C())), std::llround(std::ldexp(v[1], C())),
              std::llround(std::ldexp(v[2], C())), std::llround(std::ldexp(a, A()))};
    }
    return t;
  }
  FrameRegisters regs(const TfCase& c) const {
    FrameRegisters r;
    r.formats = f;
    r.mip = c.mip;
    r.tf = table(c);
    return r;
  }
  // The float model's classification step: the same table in double precision, looked up at
  // the same density as the hardware does (nearest entry, or linear with tf_frac_bits > 0).
  dmvr::TransferTable float_table(const TfCase& c) const {
    return dmvr::TransferTable(dmvr::TransferFunction(c.points, c.max_stored), D(), c.range, c.step,
                               c.mip);
  }
  // Bound of a classified channel (bits = C or A) against the float lookup, in real units.
  // Nearest entry: the same entry, so only its rounding, 2^-(bits+1). Interpolated: the rounded
  // entries' convex combination (1/2 LSB), the lerp's rounding (1/2 LSB) and the fraction's
  // truncation to T bits (|TF[j+1] - TF[j]|·2^-T, the largest step between entries).
  double bound(const dmvr::TransferTable& t, int channel, int bits) const {
    if (f.tf_frac_bits == 0) return std::ldexp(1.0, -(bits + 1));
    double step = 0.0;
    for (std::size_t j = 1; j < t.entries().size(); ++j)
      step = std::max(step, std::abs(t.entries()[j][channel] - t.entries()[j - 1][channel]));
    return std::ldexp(1.0, -bits) + std::ldexp(step, -f.tf_frac_bits);
  }
  // Random interpolated densities u(D).W, with the ends and the half-way points.
  int64_t random_density(Rand& r) const {
    const int64_t top = density_max() * pow2(W());
    if (r.chance(0.05)) return r.chance(0.5) ? 0 : top;
    if (r.chance(0.1))
      return std::min(top, r.range(0, density_max()) * pow2(W()) + pow2(W() - 1) -
                               (r.chance(0.5) ? 1 : 0));
    return r.range(0, top);
  }

  void check_against_float(const TfCase& c, const FrameRegisters& rg, Rand& r, Worst& wc,
                           Worst& wa) const {
    const dmvr::TransferTable t = float_table(c);
    for (int i = 0; i < 400; ++i) {
      const int64_t d = random_density(r);
      const TfEntry e = dmvr::classify(d, d, rg);
      const dmvr::Rgba ref = t.lookup(std::ldexp(double(d), -W()), f.tf_frac_bits > 0);
      const int64_t got[4] = {e.r, e.g, e.b, e.a};
      for (int k = 0; k < 4; ++k) {
        const int bits = k < 3 ? C() : A();
        const double err = std::abs(std::ldexp(double(got[k]), -bits) - ref[k]);
        const double b = bound(t, k, bits);
        (k < 3 ? wc : wa).add(std::ldexp(err, bits), std::ldexp(b, bits));
        ASSERT_LE(err, b + kSlack) << "channel " << k << " at density " << d;
      }
    }
    // At a table point (density j·2^W) only the entry's rounding is left: 1/2 LSB.
    for (int i = 0; i < 100; ++i) {
      const int64_t j = i == 0 ? 0 : i == 1 ? density_max() : r.range(0, density_max());
      const TfEntry e = dmvr::classify(j * pow2(W()), j * pow2(W()), rg);
      const dmvr::Rgba ref = dmvr::TransferFunction(c.points, c.max_stored)(stored(c, double(j)));
      const double ref_a = c.mip ? ref[3] : dmvr::correct_opacity(ref[3], c.step);
      const int64_t got[4] = {e.r, e.g, e.b, e.a};
      for (int k = 0; k < 4; ++k) {
        const int bits = k < 3 ? C() : A();
        const double err =
            std::abs(std::ldexp(double(got[k]), -bits) - (k < 3 ? ref[k] : ref_a));
        (k < 3 ? wc_point : wa_point).add(std::ldexp(err, bits), 0.5);
        ASSERT_LE(std::ldexp(err, bits), 0.5 + kSlack) << "entry " << j << " channel " << k;
      }
    }
  }
  mutable Worst wc_point, wa_point;
};

TEST_P(Classify, IndexAndTableLookupFollowTheSpecification) {
  Rand r(test_seed());
  EXPECT_EQ(dmvr::classify_index(0, f), 0);
  EXPECT_EQ(dmvr::classify_index(density_max() * pow2(W()), f), density_max());
  for (int i = 0; i < 2000; ++i) {
    const int64_t j = r.range(0, density_max() - 1);
    EXPECT_EQ(dmvr::classify_index(j * pow2(W()), f), j);
    EXPECT_EQ(dmvr::classify_index(j * pow2(W()) + pow2(W() - 1) - 1, f), j);
    EXPECT_EQ(dmvr::classify_index(j * pow2(W()) + pow2(W() - 1), f), j + 1);  // half up
  }
  // The entry returned is the table's.
  FrameRegisters rg;
  rg.formats = f;
  rg.tf.resize(std::size_t(pow2(D())));
  for (std::size_t j = 0; j < rg.tf.size(); ++j)
    rg.tf[j] = {int64_t(j) & 1, int64_t(j) >> 1, int64_t(j) % 7, int64_t(j)};
  // Nearest: the entry at the index. Interpolated, by §8.5: between j = d >> W and j + 1 by
  // the top T bits of the fraction, rounding half up.
  const int T = f.tf_frac_bits;
  for (int i = 0; i < 2000; ++i) {
    const int64_t d = random_density(r);
    TfEntry want = rg.tf[std::size_t(dmvr::classify_index(d, f))];
    if (T > 0) {
      const std::size_t j = std::size_t(d >> W());
      const int64_t frac = (d % pow2(W())) >> (W() - T);
      const TfEntry& a = rg.tf[j];
      const TfEntry& b = rg.tf[std::min(j + 1, rg.tf.size() - 1)];
      auto lerp = [&](int64_t x, int64_t y) {
        return x + int64_t(std::floor(double((y - x) * frac) / double(pow2(T)) + 0.5));
      };
      want = {lerp(a.r, b.r), lerp(a.g, b.g), lerp(a.b, b.b), lerp(a.a, b.a)};
    }
    EXPECT_EQ(dmvr::classify(d, d, rg), want) << "density " << d;
  }
}

TEST_P(Classify, AgainstFloatTableLookup) {
  Rand r(test_seed());
  Worst wc, wa;
  for (int t = 0; t < 60; ++t) {
    const TfCase c = random_case(r);
    check_against_float(c, regs(c), r, wc, wa);
  }
  wc.print("classify colour", config, "LSB(2^-C)");
  wa.print("classify alpha", config, "LSB(2^-A)");
  wc_point.print("classify colour at table points", config, "LSB(2^-C)");
  wa_point.print("classify alpha at table points", config, "LSB(2^-A)");
}

// The table as make_frame_registers (host_setup) builds it equals §8.5 by hand, and classifies
// within the same bounds.
TEST_P(Classify, HostTableMatchesTheSpecification) {
  Rand r(test_seed());
  Worst wc, wa;
  for (int t = 0; t < 12; ++t) {
    TfCase c = random_case(r);
    dmvr::Volume vol;
    vol.dims = {2, 2, 2};
    vol.bits = c.max_stored > 255.0 ? 16 : 8;
    // The largest voxel R_v gives density range R_v.
    vol.voxels.resize(8);
    for (int i = 0; i < 8; ++i) vol.voxels[std::size_t(i)] = uint16_t(std::min<int64_t>(i, c.range));
    vol.voxels[7] = static_cast<uint16_t>(c.range);
    dmvr::Scene scene;
    scene.transfer_function = c.points;
    scene.step = c.step;
    scene.mode = c.mip ? dmvr::RenderMode::mip : dmvr::RenderMode::composite;
    const FrameRegisters rg = dmvr::make_frame_registers(scene, vol, f);
    ASSERT_EQ(rg.tf.size(), std::size_t(pow2(D())));
    ASSERT_EQ(dmvr::density_range(vol), c.range);
    const std::vector<TfEntry> want = table(c);
    for (std::size_t j = 0; j < want.size(); ++j) ASSERT_EQ(rg.tf[j], want[j]) << "entry " << j;
    check_against_float(c, rg, r, wc, wa);
  }
  wc.print("classify colour, host table", config, "LSB(2^-C)");
  wa.print("classify alpha, host table", config, "LSB(2^-A)");
}

// ---------------------------------------------------------------------------------------------
// §8.6 illumination and combiner

struct LightCase {
  double ka = 0.2, kd = 0.7, ks = 0.3, n = 24.0;
  glm::dvec3 light{0, 0, 1}, view{0, 0, 1};
};

class Illuminate : public ConfigTest {
 protected:
  LightCase random_light(Rand& r) const {
    LightCase c;
    c.ka = r.real(0, 1);
    c.kd = r.real(0, 1);
    c.ks = r.chance(0.1) ? 1.0 : r.real(0, 1);
    c.n = r.chance(0.1) ? 1.0 : r.real(1, 100);
    c.view = r.unit();
    do {
      c.light = r.chance(0.2) ? c.view : r.unit();  // sometimes the headlight
    } while (glm::length(c.light + c.view) < 1e-3);
    return c;
  }
  // Registers as §8.1 has the host compute them: LIGHT, HALF s1.NF rounded; KA, KD, KS u1.NF;
  // SPEC[2^P + 1] = round((i/2^P)^n · 2^NF); the rsqrt seed table; no threshold.
  FrameRegisters regs(const LightCase& c) const {
    FrameRegisters r;
    r.formats = f;
    r.shade = true;
    auto fx = [&](double v) { return std::llround(std::ldexp(v, NF())); };
    const glm::dvec3 h = glm::normalize(c.light + c.view);
    for (int a = 0; a < 3; ++a) {
      r.light[a] = fx(c.light[a]);
      r.half[a] = fx(h[a]);
    }
    r.ka = fx(c.ka);
    r.kd = fx(c.kd);
    r.ks = fx(c.ks);
    r.spec.resize(std::size_t(pow2(P())) + 1);
    for (std::size_t i = 0; i < r.spec.size(); ++i)
      r.spec[i] = fx(std::pow(std::ldexp(double(i), -P()), c.n));
    r.rsqrt_seed = dmvr::make_rsqrt_seed(f);
    r.grad_thresh2 = 0;
    return r;
  }
  // The float model's lighting with the hardware's table (2^P + 1 entries at i/2^P, unrounded,
  // linearly interpolated), no threshold.
  dmvr::Lighting lighting(const LightCase& c) const {
    dmvr::Lighting l;
    l.spec.enabled = true;
    l.spec.ambient = c.ka;
    l.spec.diffuse = c.kd;
    l.spec.specular = c.ks;
    l.spec.shininess = c.n;
    l.spec.gradient_threshold = 0.0;
    l.analytic_specular = false;
    l.specular_table.resize(std::size_t(pow2(P())) + 1);
    for (std::size_t i = 0; i < l.specular_table.size(); ++i)
      l.specular_table[i] = std::pow(std::ldexp(double(i), -P()), c.n);
    return l;
  }
  // Relative error bound of rsqrt (§8.2): the seed at the middle of a bin of width 2^(2-S) at
  // m >= 1 is within 2^-S·(1 + 2^-S), plus its rounding 2^-R relative (y >= 1/2); a Newton step
  // maps e to 1.5e² + 0.5|e|³ and its three truncations add less than 6·2^-R (y·y and m·(y·y)
  // truncated: < 5·2^-R on m·y², halved and times y <= 1; the final truncation < 2^(1-R));
  // truncating m to R fraction bits adds 2^-R.
  double rsqrt_bound() const {
    const double ulp = std::ldexp(1.0, -f.rsqrt_frac);
    const double s = std::ldexp(1.0, -f.rsqrt_seed_bits);
    double e = s * (1.0 + s) + ulp;
    for (int i = 0; i < f.newton_steps; ++i) e = 1.5 * e * e + 0.5 * e * e * e + 6.0 * ulp;
    return e + ulp;
  }
  // Bound of one channel's shaded colour against the float model, real units (1.0 = 2^C).
  // q = 2^-(NF+1), half an LSB of NF fraction bits.
  //   N: each component's rounding q plus the rsqrt error: |ΔN| <= e_r + √3·q.
  //   N·LIGHT, N·HALF: |ΔN|·1 + |N_fixed|·√3·q (LIGHT/HALF rounding) + q (product rounding).
  //   diffuse coefficient KA + KD·ndl: q (KA) + q·(1 + e_dot) (KD) + kd·e_dot + q (rounding).
  //   specular: the table's slope is at most n, so n·e_dot; entry rounding q; interpolation
  //   rounding q; times KS: ks·that + q·(1 + it) (KS rounding).
  //   c·diffuse rounded to C bits: c·e_diffuse + 2^-(C+1); KS·spec rounded to C bits: 2^-(C+1).
  //   min(1, ·) does not increase the error.
  double bound(const LightCase& c, double colour) const {
    const double q = std::ldexp(1.0, -(NF() + 1));
    const double qc = std::ldexp(1.0, -(C() + 1));
    const double en = rsqrt_bound() + std::sqrt(3.0) * q;
    const double e_dot = en + (1.0 + en) * std::sqrt(3.0) * q + q;
    const double e_diffuse = q + q * (1.0 + e_dot) + c.kd * e_dot + q;
    const double e_spec = c.n * e_dot + 2.0 * q;
    return colour * e_diffuse + qc + c.ks * e_spec + q * (1.0 + e_spec) +
           (2 * NF() >= C() ? qc : 0.0);
  }
  // A random interpolated gradient s(G).W: a random direction, log-uniform magnitude up to the
  // largest the format holds, sometimes an extreme corner of the range.
  dmvr::Vec3i random_gradient(Rand& r) const {
    const int64_t hi = gradient_max() * pow2(W()), lo = gradient_min() * pow2(W());
    dmvr::Vec3i g{};
    if (r.chance(0.05)) {
      for (auto& x : g) x = r.chance(0.5) ? hi : lo;
      return g;
    }
    do {
      const glm::dvec3 u = r.unit();
      const double m = std::exp(r.real(0.0, std::log(double(hi))));
      for (int a = 0; a < 3; ++a) g[a] = std::clamp<int64_t>(std::llround(m * u[a]), lo, hi);
    } while (g[0] == 0 && g[1] == 0 && g[2] == 0);
    return g;
  }
  TfEntry random_colour(Rand& r) const {
    auto ch = [&] { return r.chance(0.1) ? (r.chance(0.5) ? 0 : pow2(C())) : r.range(0, pow2(C())); };
    return {ch(), ch(), ch(), r.range(0, pow2(A()))};
  }
  int64_t ambient(int64_t c, const FrameRegisters& rg) const {
    return dmvr::asr_rnd(c * rg.ka, NF());
  }
};

TEST_P(Illuminate, AgainstFloatPhong) {
  Rand r(test_seed());
  Worst w, wr;
  const double er = rsqrt_bound();
  for (int frame = 0; frame < 60; ++frame) {
    const LightCase c = random_light(r);
    const FrameRegisters rg = regs(c);
    const dmvr::Lighting lt = lighting(c);
    for (int i = 0; i < 400; ++i) {
      const TfEntry tf = random_colour(r);
      const dmvr::Vec3i g = random_gradient(r);
      const int64_t gi[3] = {g[0], g[1], g[2]};
      const dmvr::Colour got = dmvr::illuminate(tf, dmvr::surface_normal(gi, rg), rg);
      // The rsqrt error the bound assumes.
      const uint64_t g2 = uint64_t(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      const dmvr::RsqrtResult rs = dmvr::rsqrt(g2, f, rg.rsqrt_seed);
      const double rel = std::abs(std::ldexp(double(rs.y), -(f.rsqrt_frac + rs.k)) *
                                      std::sqrt(double(g2)) - 1.0);
      wr.add(rel, er);
      ASSERT_LE(rel, er) << "rsqrt(" << g2 << ")";
      const glm::dvec3 colour{std::ldexp(double(tf.r), -C()), std::ldexp(double(tf.g), -C()),
                              std::ldexp(double(tf.b), -C())};
      const glm::dvec3 ref =
          lt.shade(colour, glm::dvec3(double(g[0]), double(g[1]), double(g[2])), c.light,
                   c.view);
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(got.c[k], 0);
        ASSERT_LE(got.c[k], pow2(C()));
        const double err = std::abs(std::ldexp(double(got.c[k]), -C()) - ref[k]);
        const double b = bound(c, colour[k]);
        w.add(std::ldexp(err, C()), std::ldexp(b, C()));
        ASSERT_LE(err, b + kSlack) << "frame " << frame << " sample " << i << " channel " << k
                                   << ": g (" << g[0] << ", " << g[1] << ", " << g[2] << ")";
      }
    }
  }
  w.print("illuminate", config, "LSB(2^-C)");
  wr.print("illuminate rsqrt(g2) relative", config, "");
}

// At the highlight's centre (N along HALF) the rounded N·HALF exceeds 2^NF by a few LSBs (|N| and
// |HALF| round to slightly above 1; with newton_steps = 0 the seed's error adds more), so §8.6's
// literal index i = ndh >> (NF - P) would be 2^P with f > 0 and read SPEC[2^P + 1], past the
// table. illuminate() clamps ndh to 2^NF (the float model clamps N·H to 1 alike); this checks
// the case occurs and stays in the table and within the bound, also with newton_steps = 0.
TEST_P(Illuminate, HighlightCentreStaysInTheSpecularTable) {
  Rand r(test_seed());
  for (const int steps : {f.newton_steps, 0}) {
    const Formats saved = f;
    f.newton_steps = steps;  // regs(), bound() and the seed table read f
    const Formats fs = f;
    Worst w;
    int beyond = 0;
    for (int frame = 0; frame < 40; ++frame) {
      LightCase c = random_light(r);
      c.n = r.real(1.0, 100.0);
      const FrameRegisters rg = regs(c);
      const dmvr::Lighting lt = lighting(c);
      const glm::dvec3 h = glm::normalize(c.light + c.view);
      const double top = std::ldexp(double(gradient_max()), W());
      for (int i = 0; i < 200; ++i) {
        const double m = std::exp(r.real(std::log(16.0), std::log(top)));
        const int64_t gi[3] = {-std::llround(m * h.x), -std::llround(m * h.y),
                               -std::llround(m * h.z)};
        // N·HALF before the clamp, as §8.6 computes it.
        const uint64_t g2 = uint64_t(gi[0] * gi[0] + gi[1] * gi[1] + gi[2] * gi[2]);
        const dmvr::RsqrtResult rs = dmvr::rsqrt(g2, fs, rg.rsqrt_seed);
        int64_t dot = 0;
        for (int a = 0; a < 3; ++a)
          dot += -dmvr::asr_rnd(gi[a] * rs.y, unsigned(fs.rsqrt_frac + rs.k - NF())) * rg.half[a];
        beyond += dmvr::asr_rnd(dot, NF()) > pow2(NF());
        const TfEntry tf = random_colour(r);
        const dmvr::Colour got = dmvr::illuminate(tf, dmvr::surface_normal(gi, rg), rg);
        const glm::dvec3 colour{std::ldexp(double(tf.r), -C()), std::ldexp(double(tf.g), -C()),
                                std::ldexp(double(tf.b), -C())};
        const glm::dvec3 ref = lt.shade(
            colour, glm::dvec3(double(gi[0]), double(gi[1]), double(gi[2])), c.light, c.view);
        for (int k = 0; k < 3; ++k) {
          ASSERT_LE(got.c[k], pow2(C()));
          const double err = std::abs(std::ldexp(double(got.c[k]), -C()) - ref[k]);
          const double b = bound(c, colour[k]);
          w.add(std::ldexp(err, C()), std::ldexp(b, C()));
          ASSERT_LE(err, b + kSlack) << "newton_steps " << steps;
        }
      }
    }
    f = saved;
    EXPECT_GT(beyond, 0) << "the case N·HALF > 2^NF was not exercised";
    std::printf("[dmvr] highlight centre (%s, newton_steps %d): N·HALF > 2^NF in %d of 8000\n",
                config.c_str(), steps, beyond);
    w.print("illuminate at the highlight centre, newton_steps " + std::to_string(steps), config,
            "LSB(2^-C)");
  }
}

// The same against the float model's exact specular power (analytic_specular = true): what the
// 2^P + 1 entry table costs. Linear interpolation of x^n with spacing 2^-P is within
// n(n-1)/8·2^-2P of it for n >= 2 (|f''| <= n(n-1) on [0, 1]), times ks; added to the bound.
TEST_P(Illuminate, AgainstFloatPhongWithAnalyticSpecular) {
  Rand r(test_seed());
  Worst w;
  for (int frame = 0; frame < 60; ++frame) {
    LightCase c = random_light(r);
    c.n = r.real(2.0, 100.0);
    const FrameRegisters rg = regs(c);
    dmvr::Lighting lt = lighting(c);
    lt.analytic_specular = true;
    const double table = c.ks * c.n * (c.n - 1.0) / 8.0 * std::ldexp(1.0, -2 * P());
    for (int i = 0; i < 400; ++i) {
      const TfEntry tf = random_colour(r);
      const dmvr::Vec3i g = random_gradient(r);
      const int64_t gi[3] = {g[0], g[1], g[2]};
      const dmvr::Colour got = dmvr::illuminate(tf, dmvr::surface_normal(gi, rg), rg);
      const glm::dvec3 colour{std::ldexp(double(tf.r), -C()), std::ldexp(double(tf.g), -C()),
                              std::ldexp(double(tf.b), -C())};
      const glm::dvec3 ref =
          lt.shade(colour, glm::dvec3(double(g[0]), double(g[1]), double(g[2])), c.light,
                   c.view);
      for (int k = 0; k < 3; ++k) {
        const double err = std::abs(std::ldexp(double(got.c[k]), -C()) - ref[k]);
        const double b = bound(c, colour[k]) + table;
        w.add(std::ldexp(err, C()), std::ldexp(b, C()));
        ASSERT_LE(err, b + kSlack) << "frame " << frame << " sample " << i << " channel " << k;
      }
    }
  }
  w.print("illuminate, analytic specular", config, "LSB(2^-C)");
}

// Zero gradient and gradients below the threshold: exactly the ambient term asr_rnd(c·KA, NF);
// at or above the threshold the lit path, exactly as without a threshold.
TEST_P(Illuminate, ZeroAndBelowThresholdGradientsGiveTheAmbientTermExactly) {
  Rand r(test_seed());
  Worst w;
  for (int frame = 0; frame < 30; ++frame) {
    const LightCase c = random_light(r);
    FrameRegisters lit = regs(c);
    const int64_t zero[3] = {0, 0, 0};
    for (int i = 0; i < 100; ++i) {
      const TfEntry tf = random_colour(r);
      const dmvr::Colour got = dmvr::illuminate(tf, dmvr::surface_normal(zero, lit), lit);
      EXPECT_EQ(got, (dmvr::Colour{{ambient(tf.r, lit), ambient(tf.g, lit), ambient(tf.b, lit)}}));
      // The float model: c·ka; bound c·q (KA rounding) + 2^-(C+1) (rounding to C bits).
      dmvr::Lighting lt = lighting(c);
      const glm::dvec3 colour{std::ldexp(double(tf.r), -C()), std::ldexp(double(tf.g), -C()),
                              std::ldexp(double(tf.b), -C())};
      const glm::dvec3 ref = lt.shade(colour, glm::dvec3(0.0), c.light, c.view);
      for (int k = 0; k < 3; ++k) {
        const double err = std::abs(std::ldexp(double(got.c[k]), -C()) - ref[k]);
        const double b = colour[k] * std::ldexp(1.0, -(NF() + 1)) + std::ldexp(1.0, -(C() + 1));
        w.add(std::ldexp(err, C()), std::ldexp(b, C()));
        EXPECT_LE(err, b + kSlack);
      }
    }
    FrameRegisters thr = lit;
    for (int i = 0; i < 300; ++i) {
      const TfEntry tf = random_colour(r);
      const dmvr::Vec3i g = random_gradient(r);
      const int64_t gi[3] = {g[0], g[1], g[2]};
      const int64_t g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
      const int64_t mode = r.range(0, 2);
      thr.grad_thresh2 = mode == 0 ? g2 : mode == 1 ? g2 + 1 : r.range(0, 2 * g2);
      const dmvr::Colour got = dmvr::illuminate(tf, dmvr::surface_normal(gi, thr), thr);
      if (g2 < thr.grad_thresh2)
        EXPECT_EQ(got,
                  (dmvr::Colour{{ambient(tf.r, thr), ambient(tf.g, thr), ambient(tf.b, thr)}}));
      else
        EXPECT_EQ(got, dmvr::illuminate(tf, dmvr::surface_normal(gi, lit), lit));
    }
  }
  w.print("illuminate ambient", config, "LSB(2^-C)");
}

// A surface facing away from the light (N·L < 0, N·H < 0) gets exactly the ambient term, for
// any light direction. A normal exactly along an axis-aligned headlight with KS = 1 and n = 1
// saturates to 2^C: |N - L| is below the rounding, so ndh = 2^NF or 2^NF - 1 and
// KS·spec >= 2^C - 2^(C-NF) rounds up to 2^C (C <= NF in every configuration here).
TEST_P(Illuminate, BackLightIsAmbientAndFullSpecularSaturates) {
  Rand r(test_seed());
  const double m = std::ldexp(double(gradient_max()), W());
  for (int i = 0; i < 500; ++i) {
    LightCase c = random_light(r);
    c.view = c.light;  // headlight: HALF = LIGHT
    const FrameRegisters rg = regs(c);
    const TfEntry tf = random_colour(r);
    // g along +L: N = -g/|g| = -L faces away.
    const int64_t away[3] = {std::llround(m * c.light.x), std::llround(m * c.light.y),
                             std::llround(m * c.light.z)};
    EXPECT_EQ(dmvr::illuminate(tf, dmvr::surface_normal(away, rg), rg),
              (dmvr::Colour{{ambient(tf.r, rg), ambient(tf.g, rg), ambient(tf.b, rg)}}));
  }
  ASSERT_LE(C(), NF());
  for (int axis = 0; axis < 6; ++axis) {
    LightCase c = random_light(r);
    c.light = glm::dvec3(0.0);
    c.light[axis % 3] = axis < 3 ? 1.0 : -1.0;
    c.view = c.light;
    c.ks = 1.0;
    c.n = 1.0;
    const FrameRegisters rg = regs(c);
    for (int i = 0; i < 100; ++i) {
      const TfEntry tf = random_colour(r);
      const double mag = std::exp(r.real(0.0, std::log(m)));
      const int64_t facing[3] = {-std::llround(mag * c.light.x), -std::llround(mag * c.light.y),
                                 -std::llround(mag * c.light.z)};
      EXPECT_EQ(dmvr::illuminate(tf, dmvr::surface_normal(facing, rg), rg),
                (dmvr::Colour{{pow2(C()), pow2(C()), pow2(C())}}))
          << "axis " << axis << ", |g| " << mag;
    }
  }
}

TEST_P(Illuminate, UnshadedIsTheTfColourAndTheCombinerPassesTfAlpha) {
  Rand r(test_seed());
  FrameRegisters rg = regs(LightCase{});
  rg.shade = false;
  for (int i = 0; i < 1000; ++i) {
    const TfEntry tf = random_colour(r);
    const dmvr::Vec3i g = random_gradient(r);
    const int64_t gi[3] = {g[0], g[1], g[2]};
    const dmvr::Colour got = dmvr::illuminate(tf, dmvr::surface_normal(gi, rg), rg);
    EXPECT_EQ(got, (dmvr::Colour{{tf.r, tf.g, tf.b}}));
    dmvr::Colour shaded{{r.range(0, pow2(C())), r.range(0, pow2(C())), r.range(0, pow2(C()))}};
    const dmvr::ShadedSample s = dmvr::combine(tf, shaded);
    EXPECT_EQ(s.colour, shaded);
    EXPECT_EQ(s.alpha, tf.a);
  }
}

// ---------------------------------------------------------------------------------------------
// §8.7 compositing and MIP

class Composite : public ConfigTest {
 protected:
  FrameRegisters regs(int64_t ert) const {
    FrameRegisters r;
    r.formats = f;
    r.ert = ert;
    return r;
  }
  dmvr::ShadedSample sample(int64_t c0, int64_t c1, int64_t c2, int64_t a) const {
    return {dmvr::Colour{{c0, c1, c2}}, a};
  }
};

// N identical samples (colour c, alpha α = a/2^A) against the closed form A_N = 1 - (1-α)^N,
// C_N = c·A_N (what the float model's front-to-back loop gives for them). Bounds, in LSBs of Q:
// the transmittance T = 2^Q - Acc follows T' = T - asr_rnd(T·a, A) = T(1-α) - r, |r| <= 1/2, so
// |Acc_N - 2^Q·A_N| <= Σ_{k<N} (1-α)^k / 2 = A_N/(2α) <= min(N, 1/α)/2; each sample of non-zero
// weight adds at most 1/2 LSB of colour rounding (none when c is 0 or 2^C), and Σ wgt = Acc, so
// |Col_N - c·2^Q·A_N| <= c·A_N/(2α) + (weighted samples)/2. The pixel is within
// 255·(that)/2^Q + 1 of the float pixel (two roundings to 8 bits).
TEST_P(Composite, RunOfIdenticalSamplesAgainstClosedForm) {
  Rand r(test_seed());
  Worst wa, wc, wp;
  const FrameRegisters rg = regs(pow2(Q()));
  const int runs[] = {1, 2, 3, 10, 50, 300, 3000};
  for (int t = 0; t < 40; ++t) {
    const int64_t a = t == 0 ? 1 : t == 1 ? pow2(A() - 1) : t == 2 ? pow2(A()) - 1
                               : r.range(1, pow2(A()) - 1);
    int64_t c[3];
    for (int64_t& x : c) x = r.chance(0.15) ? (r.chance(0.5) ? 0 : pow2(C())) : r.range(0, pow2(C()));
    const double alpha = std::ldexp(double(a), -A());
    for (const int n : runs) {
      dmvr::Accumulator acc;
      int weighted = 0;
      for (int k = 0; k < n; ++k) {
        const int64_t before = acc.opacity;
        const bool stop = dmvr::composite(acc, sample(c[0], c[1], c[2], a), rg);
        ASSERT_EQ(stop, acc.opacity >= rg.ert);
        weighted += acc.opacity != before;
      }
      const double an = 1.0 - std::pow(1.0 - alpha, n);
      const double ba = an / (2.0 * alpha);
      const double ea = std::abs(double(acc.opacity) - std::ldexp(an, Q()));
      wa.add(ea, ba);
      ASSERT_LE(ea, ba + kSlack) << "a " << a << " N " << n;
      const std::array<uint8_t, 3> px = dmvr::composite_pixel(acc, f);
      for (int i = 0; i < 3; ++i) {
        const double cr = std::ldexp(double(c[i]), -C());
        const bool exact_c = c[i] == 0 || c[i] == pow2(C());
        const double bc = cr * ba + (exact_c ? 0.0 : 0.5 * weighted);
        const double ec = std::abs(double(acc.colour[i]) - std::ldexp(cr * an, Q()));
        wc.add(ec, bc);
        ASSERT_LE(ec, bc + kSlack) << "a " << a << " c " << c[i] << " N " << n;
        const double bp = 255.0 * std::ldexp(bc, -Q()) + 1.0;
        const double ep = std::abs(double(px[i]) - double(dmvr::to_pixel(cr * an)));
        wp.add(ep, bp);
        ASSERT_LE(ep, bp) << "a " << a << " c " << c[i] << " N " << n;
      }
    }
  }
  wa.print("composite opacity", config, "LSB(2^-Q)");
  wc.print("composite colour", config, "LSB(2^-Q)");
  wp.print("composite pixel", config, "of 255");
}

TEST_P(Composite, OpaqueSampleTerminatesAtOnce) {
  Rand r(test_seed());
  for (int i = 0; i < 1000; ++i) {
    const FrameRegisters rg = regs(r.chance(0.3) ? pow2(Q()) : r.range(0, pow2(Q())));
    const int64_t c[3] = {r.range(0, pow2(C())), r.range(0, pow2(C())), r.range(0, pow2(C()))};
    dmvr::Accumulator acc;
    EXPECT_TRUE(dmvr::composite(acc, sample(c[0], c[1], c[2], pow2(A())), rg));
    EXPECT_EQ(acc.opacity, pow2(Q()));
    const std::array<uint8_t, 3> px = dmvr::composite_pixel(acc, f);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(acc.colour[k], c[k] * pow2(Q() - C()));
      EXPECT_EQ(px[k], dmvr::to_pixel(std::ldexp(double(c[k]), -C())));  // exact
    }
    // Anything after it adds nothing.
    const dmvr::Accumulator before = acc;
    EXPECT_TRUE(dmvr::composite(acc, sample(pow2(C()), pow2(C()), pow2(C()), pow2(A())), rg));
    EXPECT_EQ(acc, before);
  }
}

TEST_P(Composite, ZeroAlphaChangesNothing) {
  Rand r(test_seed());
  for (int i = 0; i < 2000; ++i) {
    const FrameRegisters rg = regs(r.range(0, pow2(Q())));
    dmvr::Accumulator acc;
    acc.opacity = r.range(0, pow2(Q()));
    for (int64_t& x : acc.colour) x = r.range(0, acc.opacity);
    const dmvr::Accumulator before = acc;
    const bool stop = dmvr::composite(
        acc, sample(r.range(0, pow2(C())), r.range(0, pow2(C())), r.range(0, pow2(C())), 0), rg);
    EXPECT_EQ(acc, before);
    EXPECT_EQ(stop, acc.opacity >= rg.ert);
  }
}

// Stops at the first sample that brings the opacity to ERT; opacity never decreases; colour
// never exceeds opacity (asr_rnd(wgt·c, C) <= wgt for c <= 2^C), opacity never exceeds 2^Q
// (wgt <= 2^Q - Acc for a <= 2^A), and the colour clamp holds 2^Q.
TEST_P(Composite, TerminationAndSaturation) {
  Rand r(test_seed());
  for (int ray = 0; ray < 2000; ++ray) {
    const FrameRegisters rg = regs(r.chance(0.2) ? pow2(Q()) : r.range(0, pow2(Q())));
    dmvr::Accumulator acc;
    for (int k = 0; k < 400; ++k) {
      const int64_t a = r.chance(0.05) ? pow2(A()) : r.chance(0.3) ? 0 : r.range(0, pow2(A()));
      auto ch = [&] { return r.chance(0.5) ? pow2(C()) : r.range(0, pow2(C())); };
      const int64_t before = acc.opacity;
      const bool stop = dmvr::composite(acc, sample(ch(), ch(), ch(), a), rg);
      ASSERT_GE(acc.opacity, before);
      ASSERT_LE(acc.opacity, pow2(Q()));
      for (const int64_t x : acc.colour) {
        ASSERT_GE(x, 0);
        ASSERT_LE(x, acc.opacity);
      }
      ASSERT_EQ(stop, acc.opacity >= rg.ert);
      if (stop) break;
    }
  }
  // The clamp itself: an accumulator already at 2^Q in colour stays there.
  dmvr::Accumulator acc;
  acc.opacity = pow2(Q()) - 1;
  for (int64_t& x : acc.colour) x = pow2(Q());
  dmvr::composite(acc, sample(pow2(C()), pow2(C()), pow2(C()), pow2(A())), regs(pow2(Q())));
  for (const int64_t x : acc.colour) EXPECT_EQ(x, pow2(Q()));
  EXPECT_EQ(acc.opacity, pow2(Q()));
}

// asr_rnd(Col·255, Q) equals the float model's round(255·Col/2^Q): both round half up for
// non-negative values; 0 at Col = 0 and 255 at Col = 2^Q.
TEST_P(Composite, PixelRoundingMatchesTheFloatModelToTheEnds) {
  dmvr::Accumulator acc;
  EXPECT_EQ(dmvr::composite_pixel(acc, f), (std::array<uint8_t, 3>{0, 0, 0}));
  for (int64_t& x : acc.colour) x = pow2(Q());
  EXPECT_EQ(dmvr::composite_pixel(acc, f), (std::array<uint8_t, 3>{255, 255, 255}));
  const int64_t stride = Q() > 20 ? (pow2(Q()) / (int64_t{1} << 20)) + 1 : 1;
  for (int64_t col = 0; col <= pow2(Q()); col += (col < 4096 || pow2(Q()) - col < 4096) ? 1 : stride) {
    acc.colour[0] = col;
    acc.colour[1] = pow2(Q()) - col;
    acc.colour[2] = col / 2;
    const std::array<uint8_t, 3> px = dmvr::composite_pixel(acc, f);
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(px[k], dmvr::to_pixel(std::ldexp(double(acc.colour[k]), -Q())))
          << "Col " << acc.colour[k];
  }
}

class Mip : public Classify {};

// MIP pixel against the float model: to_pixel(c·a) of the float table lookup at the largest
// density. Bound: with e_c, e_a the classification bounds (§8.5 above, alpha uncorrected),
// |c_fixed·a_fixed - c·a| <= e_c + e_a + e_c·e_a, and each side rounds to 8 bits once, so
// |pixel - float pixel| <= 255·(e_c + e_a + e_c·e_a) + 1. At a table point (density j·2^W) the
// pixel equals to_pixel of the table entry's c·a exactly.
TEST_P(Mip, PixelAgainstFloat) {
  Rand r(test_seed());
  Worst w;
  for (int t = 0; t < 60; ++t) {
    TfCase c = random_case(r);
    c.mip = true;
    const FrameRegisters rg = regs(c);
    const dmvr::TransferTable table = float_table(c);
    const double ea = bound(table, 3, A());
    EXPECT_EQ(dmvr::mip_pixel(-1, rg), (std::array<uint8_t, 3>{0, 0, 0}));
    for (int i = 0; i < 400; ++i) {
      const int64_t d = random_density(r);
      const std::array<uint8_t, 3> px = dmvr::mip_pixel(d, rg);
      const dmvr::Rgba ref = table.lookup(std::ldexp(double(d), -W()), f.tf_frac_bits > 0);
      for (int k = 0; k < 3; ++k) {
        const double ec = bound(table, k, C());
        const double bp = 255.0 * (ec + ea + ec * ea) + 1.0;
        const double ep = std::abs(double(px[k]) - double(dmvr::to_pixel(ref[k] * ref[3])));
        w.add(ep, bp);
        ASSERT_LE(ep, bp) << "density " << d << " channel " << k;
      }
      const int64_t j = r.range(0, density_max());
      const TfEntry e = rg.tf[std::size_t(j)];
      const std::array<uint8_t, 3> pj = dmvr::mip_pixel(j * pow2(W()), rg);
      const int64_t ec[3] = {e.r, e.g, e.b};
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(pj[k], dmvr::to_pixel(std::ldexp(double(ec[k]), -C()) *
                                        std::ldexp(double(e.a), -A())))
            << "entry " << j;
    }
  }
  w.print("mip pixel", config, "of 255");
}

auto config_name = [](const ::testing::TestParamInfo<std::string>& info) { return info.param; };

INSTANTIATE_TEST_SUITE_P(Configs, VoxelWord, ::testing::ValuesIn(dmvr::config_names()),
                         config_name);
INSTANTIATE_TEST_SUITE_P(Configs, Interpolate, ::testing::ValuesIn(dmvr::config_names()),
                         config_name);
INSTANTIATE_TEST_SUITE_P(Configs, Classify, ::testing::ValuesIn(dmvr::config_names()),
                         config_name);
INSTANTIATE_TEST_SUITE_P(Configs, Illuminate, ::testing::ValuesIn(dmvr::config_names()),
                         config_name);
INSTANTIATE_TEST_SUITE_P(Configs, Composite, ::testing::ValuesIn(dmvr::config_names()),
                         config_name);
INSTANTIATE_TEST_SUITE_P(Configs, Mip, ::testing::ValuesIn(dmvr::config_names()), config_name);

}  // namespace
