// The fixed model's ray caster and sample addressing (docs/interfaces.md §8.2, §8.3) against
// exact references and against the float model's lattice (§2): rsqrt accuracy, the clipping
// divider, per-pixel sample ranges on real and synthetic scenes, the position-error bound along a
// long diagonal, the geometric extremes, and base voxel / weights / neighbours.
// Every test prints its seed; DMVR_SEED (or DMVR_TEST_SEED) replays another one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <glm/geometric.hpp>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "dmvr/error.h"
#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/int_div.h"
#include "dmvr/fixed/ray_caster.h"
#include "dmvr/fixed/rsqrt.h"
#include "dmvr/fixed/sample_address.h"
#include "dmvr/float_renderer.h"
#include "dmvr/formats_io.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "dmvr/synthetic.h"
#include "dmvr/view.h"

namespace {

namespace fs = std::filesystem;
using dmvr::Formats;
using dmvr::FrameRegisters;
using dmvr::Vec3i;

// ---------------------------------------------------------------------------------------------
// Seeds and configurations

uint64_t test_seed() {
  uint64_t seed = 20010611;
  if (const char* t = std::getenv("DMVR_TEST_SEED")) seed = std::strtoull(t, nullptr, 10);
  if (const char* t = std::getenv("DMVR_SEED")) seed = std::strtoull(t, nullptr, 10);
  return seed;
}

std::mt19937_64 make_rng() {
  const uint64_t seed = test_seed();
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::cout << info->test_suite_name() << "." << info->name() << ": seed " << seed
            << " (set DMVR_SEED to replay)\n";
  return std::mt19937_64(seed);
}

struct NamedFormats {
  std::string name;
  Formats f;
};

// kDefaultFormats and every configuration in hdl/configs.
std::vector<NamedFormats> all_configs() {
  std::vector<NamedFormats> configs{{"kDefaultFormats", dmvr::kDefaultFormats}};
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dmvr::config_file("default").parent_path()))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  for (const std::string& n : names)
    configs.push_back({n, dmvr::load_formats(dmvr::config_file(n))});
  return configs;
}

int64_t one(int frac) { return int64_t{1} << frac; }

// ---------------------------------------------------------------------------------------------
// rsqrt

// Bound on |y·2^-(R+k)·sqrt(q) - 1| for the rsqrt of §8.2 (R = rsqrt_frac, S = rsqrt_seed_bits):
// - m = q·2^R/4^k is in [2^R, 2^(R+2)); the seed table splits [1, 4) into intervals of width
//   h = 2^(2-S) and holds 1/sqrt of each midpoint. The relative error of 1/sqrt(mid) against
//   1/sqrt(x) on [a, a+h] is largest at x = a = 1: sqrt(1 + h/2) - 1 = sqrt(1 + 2^(1-S)) - 1.
// - The seed is rounded to 1/2 unit; the exact value 2^R/sqrt(x) is above 2^(R-1), so one unit
//   is at most 2^(1-R) relative: the seed's error is e0 = (1 + e_mid)(1 + 2^-R) - 1.
// - A Newton step with exact arithmetic maps y = y*(1+e) to y*(1 - 1.5e^2 - 0.5e^3): |e'| <=
//   1.5e^2 + 0.5e^3. The three truncations: z = floor(y^2/2^R) loses < 1, w = floor(m·z/2^R)
//   loses < m/2^R + 1 < 5, so (3·2^R - w) is up to 5 too large, and y' = floor(y·t/2^(R+1)) is
//   between 1 below and 5y/2^(R+1) <= 2.5(1+e) above the exact step: at most 2.5(1+e) units,
//   i.e. 2.5(1+e)·2^(1-R) relative.
// - When m is truncated (2k > R), the iteration converges to 1/sqrt of a value up to 2^-R
//   relative smaller: a further factor 1 + 2^-(R+1).
double rsqrt_rel_bound(const Formats& f) {
  const double unit = std::ldexp(1.0, 1 - f.rsqrt_frac);
  double e = std::sqrt(1.0 + std::ldexp(1.0, 1 - f.rsqrt_seed_bits)) - 1.0;
  e = (1.0 + e) * (1.0 + unit / 2) - 1.0;
  for (int i = 0; i < f.newton_steps; ++i)
    e = 1.5 * e * e + 0.5 * e * e * e + 2.5 * (1.0 + e) * unit;
  return (1.0 + e) * (1.0 + std::ldexp(1.0, -(f.rsqrt_frac + 1))) - 1.0;
}

long double rsqrt_rel_error(uint64_t q, const Formats& f, const std::vector<int64_t>& seed) {
  const dmvr::RsqrtResult r = dmvr::rsqrt(q, f, seed);
  const long double approx = std::ldexp(static_cast<long double>(r.y), -(f.rsqrt_frac + r.k));
  return std::fabs(approx * std::sqrt(static_cast<long double>(q)) - 1.0L);
}

// q values where rsqrt changes behaviour: 1, powers of 4 and 2 and their neighbours (the seed
// interval and k boundaries), 3·4^j (top of the seed range), up to 2^60.
std::vector<uint64_t> extreme_q() {
  std::vector<uint64_t> qs{1,
                           2,
                           3,
                           5,
                           7,
                           (uint64_t{1} << 60) - 1,
                           uint64_t{1} << 60,
                           (uint64_t{1} << 60) + 1,
                           (uint64_t{1} << 62) - 1};
  for (int b = 1; b <= 61; ++b) {
    const uint64_t p = uint64_t{1} << b;
    for (uint64_t v : {p - 1, p, p + 1}) qs.push_back(v);
    if (b % 2 == 0 && b <= 60) {
      const uint64_t t = 3 * p;
      for (uint64_t v : {t - 1, t, t + 1}) qs.push_back(v);
    }
  }
  return qs;
}

TEST(FixedRsqrt, RelativeErrorWithinTheDerivedBound) {
  std::mt19937_64 rng = make_rng();
  std::vector<NamedFormats> configs = all_configs();
  // The extremes of the widths rsqrt uses, beyond the checked-in configurations.
  for (int R : {12, 20, 28})
    for (int S : {3, 8, 12})
      for (int n : {0, 1, 2, 4}) {
        Formats f = dmvr::kDefaultFormats;
        f.rsqrt_frac = R;
        f.rsqrt_seed_bits = S;
        f.newton_steps = n;
        configs.push_back(
            {"R" + std::to_string(R) + "_S" + std::to_string(S) + "_n" + std::to_string(n), f});
      }
  for (const NamedFormats& c : configs) {
    const std::vector<int64_t> seed = dmvr::make_rsqrt_seed(c.f);
    ASSERT_EQ(seed.size(), std::size_t{3} << (c.f.rsqrt_seed_bits - 2));
    const double bound = rsqrt_rel_bound(c.f);
    long double worst = 0;
    uint64_t worst_q = 0;
    auto check = [&](uint64_t q) {
      const long double e = rsqrt_rel_error(q, c.f, seed);
      if (e > worst) worst = e, worst_q = q;
      ASSERT_LE(e, bound) << c.name << " q = " << q;
    };
    for (uint64_t q : extreme_q()) check(q);
    // Log-uniform over [1, 2^60]: a random bit length, then a random value of that length.
    std::uniform_int_distribution<int> bits(1, 60);
    for (int i = 0; i < 100000; ++i) {
      const int b = bits(rng);
      const uint64_t lo = uint64_t{1} << (b - 1);
      check(lo + std::uniform_int_distribution<uint64_t>(0, lo - 1)(rng));
    }
    if (c.name.rfind("R", 0) != 0 || c.name == "R28_S8_n2")
      std::cout << "rsqrt " << c.name << ": max relative error " << static_cast<double>(worst)
                << " (" << static_cast<double>(worst) * std::ldexp(1.0, c.f.rsqrt_frac)
                << " x 2^-R, at q = " << worst_q << "), derived bound " << bound << " ("
                << bound * std::ldexp(1.0, c.f.rsqrt_frac) << " x 2^-R)\n";
  }
}

// §8.2 budgets |u_i - d_i/|d|| <= 2^(3-R) (8 units) for the unit direction. From the rsqrt bound:
// |u_i - exact| <= |exact_i|·e_rsqrt + 1/2 unit (the rounding of asr_rnd). Assert that; report
// the measured figure against the 8 units of §8.2.
TEST(FixedRayCaster, UnitDirectionAccuracy) {
  std::mt19937_64 rng = make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const std::vector<int64_t> seed = dmvr::make_rsqrt_seed(f);
    const double units = std::ldexp(1.0, f.rsqrt_frac);
    const double bound = rsqrt_rel_bound(f) * units + 0.5;
    const int64_t dmax = one(f.dir_frac);
    std::uniform_int_distribution<int64_t> comp(-dmax, dmax);
    double worst = 0;
    int64_t largest = 0;  // max |u_i|: s1.R holds at most 2^R - 1
    for (int i = 0; i < 200000; ++i) {
      Vec3i d{comp(rng), comp(rng), comp(rng)};
      if (i % 7 == 0) d[i % 3] = (i & 8) ? dmax : -dmax;  // the host's scaling: a component of 1
      if (i % 11 == 0) d[(i + 1) % 3] = 0;
      if (d == Vec3i{0, 0, 0}) continue;
      const Vec3i u = dmvr::unit_direction(d, f, seed);
      const long double len =
          std::sqrt(static_cast<long double>(d[0]) * d[0] + static_cast<long double>(d[1]) * d[1] +
                    static_cast<long double>(d[2]) * d[2]);
      for (int a = 0; a < 3; ++a) {
        largest = std::max(largest, std::abs(u[a]));
        const double err = static_cast<double>(std::fabs(u[a] - d[a] / len * units));
        worst = std::max(worst, err);
        ASSERT_LE(err, bound) << c.name << " d = " << d[0] << "," << d[1] << "," << d[2];
      }
    }
    // Exactly along an axis (|u| = 1 up to rsqrt's error), and d = 0.
    for (int a = 0; a < 3; ++a)
      for (int64_t v : {dmax, -dmax, int64_t{1}, int64_t{-1}, int64_t{3}}) {
        Vec3i d{0, 0, 0};
        d[a] = v;
        const Vec3i u = dmvr::unit_direction(d, f, seed);
        largest = std::max(largest, std::abs(u[a]));
        EXPECT_LE(std::fabs(std::abs(u[a]) - units), bound) << c.name << " axis " << a;
        EXPECT_EQ(u[(a + 1) % 3], 0);
        EXPECT_EQ(u[(a + 2) % 3], 0);
      }
    EXPECT_EQ(dmvr::unit_direction({0, 0, 0}, f, seed), (Vec3i{0, 0, 0}));
    // |u_i| <= 1 + e_rsqrt (+1/2 unit): u needs the sign bit and one integer bit.
    EXPECT_LE(double(largest), units * (1 + rsqrt_rel_bound(f)) + 0.5) << c.name;
    std::cout << "unit direction " << c.name << ": max error " << worst
              << " units of 2^-R (derived bound " << bound << ", §8.2 budgets 8); max |u_i| = 2^R "
              << (largest >= one(f.rsqrt_frac) ? "+ " : "- ")
              << std::abs(largest - one(f.rsqrt_frac)) << "\n";
  }
}

// ---------------------------------------------------------------------------------------------
// div_floor / div_ceil

int64_t ref_floor(int64_t n, int64_t d) {
  const int64_t q = n / d, r = n % d;
  return q - ((r != 0) && ((r < 0) != (d < 0)));
}
int64_t ref_ceil(int64_t n, int64_t d) {
  const int64_t q = n / d, r = n % d;
  return q + ((r != 0) && ((r < 0) == (d < 0)));
}

TEST(FixedIntDiv, FloorAndCeilAgainstReference) {
  std::mt19937_64 rng = make_rng();
  const int64_t max = (int64_t{1} << 62) - 1;
  std::vector<int64_t> special{
      0, 1, 2, 3, 7, 1000, one(20), one(20) - 1, one(20) + 1, one(31), one(40) - 1, one(61), max};
  std::vector<int64_t> ops;
  for (int64_t v : special) ops.push_back(v), ops.push_back(-v);
  auto check = [](int64_t n, int64_t d) {
    ASSERT_EQ(dmvr::div_floor(n, d), ref_floor(n, d)) << n << " / " << d;
    ASSERT_EQ(dmvr::div_ceil(n, d), ref_ceil(n, d)) << n << " / " << d;
  };
  for (int64_t n : ops)
    for (int64_t d : ops)
      if (d != 0) check(n, d);
  std::uniform_int_distribution<int> bits(1, 62);
  for (int i = 0; i < 200000; ++i) {
    auto operand = [&] {
      const int b = bits(rng);
      int64_t v = std::uniform_int_distribution<int64_t>(0, (int64_t{1} << b) - 1)(rng);
      return (rng() & 1) ? -v : v;
    };
    const int64_t n = operand();
    int64_t d = operand();
    if (d == 0) d = 1;
    check(n, d);
    // Exact multiples and their neighbours.
    const int64_t k = std::uniform_int_distribution<int64_t>(-1000, 1000)(rng);
    const int64_t dm = d % (int64_t{1} << 40);
    if (dm != 0) {
      const int64_t m = dm * k;
      for (int64_t e : {-1, 0, 1}) check(m + e, dm);
    }
  }
  // Zero numerator, unit and extreme divisors.
  for (int64_t d : {int64_t{1}, int64_t{-1}, max, -max}) {
    EXPECT_EQ(dmvr::div_floor(0, d), 0);
    EXPECT_EQ(dmvr::div_ceil(0, d), 0);
  }
  EXPECT_EQ(dmvr::div_floor(-1, max), -1);
  EXPECT_EQ(dmvr::div_ceil(1, max), 1);
  EXPECT_EQ(dmvr::div_ceil(-1, max), 0);
  EXPECT_EQ(dmvr::div_floor(max, -1), -max);
}

// ---------------------------------------------------------------------------------------------
// Hand-built registers and an exact clipping reference

FrameRegisters ray_registers(const Formats& f, Vec3i dims, Vec3i origin, Vec3i dir,
                             Vec3i step_scale) {
  FrameRegisters r;
  r.formats = f;
  r.width = r.height = 1;
  r.vol_dim = dims;
  r.org_00 = origin;
  r.dir_00 = dir;
  r.step_scale = step_scale;
  r.rsqrt_seed = dmvr::make_rsqrt_seed(f);
  return r;
}

Vec3i splat(int64_t v) { return {v, v, v}; }

// Every k in [0, kmax] tested one by one (kmax from the first non-zero step axis, so every
// in-box k is covered); also checks that the in-box set is contiguous.
dmvr::LatticeRange brute_force(const Vec3i& o, const Vec3i& s, const Vec3i& dims, int F) {
  int64_t kmax = -1;
  for (int a = 0; a < 3; ++a)
    if (s[a] != 0) {
      const int64_t lim = (dims[a] - 1) << F;
      const int64_t k = (std::abs(o[a]) + lim) / std::abs(s[a]) + 1;
      kmax = kmax < 0 ? k : std::min(kmax, k);
    }
  if (kmax < 0) return {};  // all steps zero: a miss by definition
  EXPECT_LE(kmax, 20000000) << "brute force too long";
  int64_t first = -1, last = -1, count = 0;
  for (int64_t k = 0; k <= kmax; ++k) {
    bool in = true;
    for (int a = 0; a < 3 && in; ++a) {
      const int64_t p = o[a] + k * s[a];
      in = p >= 0 && p <= ((dims[a] - 1) << F);
    }
    if (in) {
      if (first < 0) first = k;
      last = k;
      ++count;
    }
  }
  if (count == 0) return {};
  EXPECT_EQ(last - first + 1, count) << "in-box samples not contiguous";
  return {first, count};
}

// cast_ray's range equals the brute force; its origin and step are the stage functions'.
dmvr::FixedRay check_against_brute_force(const FrameRegisters& r, const std::string& what) {
  const dmvr::FixedRay ray = dmvr::cast_ray(r, 0, 0);
  const dmvr::LatticeRange ref = brute_force(ray.origin, ray.step, r.vol_dim, r.formats.pos_frac);
  EXPECT_EQ(ray.k_first, ref.k_first) << what;
  EXPECT_EQ(ray.count, ref.count) << what;
  EXPECT_EQ(dmvr::clip_lattice(ray.origin, ray.step, r.vol_dim, r.formats),
            (dmvr::LatticeRange{ray.k_first, ray.count}))
      << what;
  return ray;
}

// ---------------------------------------------------------------------------------------------
// Against the float model, pixel by pixel

// Position error model of one pixel's fixed ray against the float ray (voxel units, per axis):
//   sample k is within E_a(k) = e_org + k·e_step_a of the exact position, where
//   e_org    = 2^-(F+1)·(1 + px + py)  the ORG_* registers, each rounded to nearest
//   e_step_a = 2^-(F+1)                the step's rounding (§8.2)
//            + SS_a·(e_u + e_dir)      the unit vector's error times STEP_SCALE (§8.2, e_u from
//                                      the rsqrt bound instead of §8.2's 8 units), plus the
//                                      direction registers' rounding, 2^-(U+1)·(1 + px + py) per
//                                      component, which turns the unit vector by at most
//                                      2·|δd|/|d| (§8.2 omits it)
//            + 2^-(F+1)                STEP_SCALE rounded to nearest, times |u_a| <= 1 (§8.2
//                                      omits it)
// The §8.2 statement is E(k) = e_org + k·(2^-(F+1) + 2^(7-R)); both are evaluated.
struct ErrorModel {
  double e_org = 0;
  double e_step[3] = {0, 0, 0};
  double e_step_stated = 0;
  double full(int a, double k) const { return e_org + k * e_step[a]; }
  double stated(double k) const { return e_org + k * e_step_stated; }
};

ErrorModel error_model(const FrameRegisters& regs, int px, int py) {
  const Formats& f = regs.formats;
  const double lsb = std::ldexp(1.0, -f.pos_frac);
  const double taps = 1.0 + px + py;
  ErrorModel m;
  m.e_org = 0.5 * lsb * taps + 1e-9;
  const Vec3i d = dmvr::ray_direction(regs, px, py);
  const double dn = std::sqrt(double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2]) *
                    std::ldexp(1.0, -f.dir_frac);
  const double dd = std::sqrt(3.0) * std::ldexp(0.5, -f.dir_frac) * taps;
  const double e_dir = 2.0 * dd / (dn - dd);
  const double e_u = rsqrt_rel_bound(f) + std::ldexp(0.5, -f.rsqrt_frac);
  for (int a = 0; a < 3; ++a)
    m.e_step[a] = lsb + double(regs.step_scale[a]) * lsb * (e_u + e_dir) + 1e-12;
  m.e_step_stated = 0.5 * lsb + std::ldexp(1.0, 7 - f.rsqrt_frac) + 1e-12;
  return m;
}

struct FloatCompare {
  int64_t rays = 0, hits = 0, samples = 0;
  int64_t mismatches = 0;          // k_first or count differ
  int64_t unexplained = 0;         // ... although no float boundary is that close to an integer
  int64_t unexplained_stated = 0;  // ... with the §8.2 statement of the error as tolerance
  double worst_ratio = 0;          // max |p_fixed - p_float| / E_a(k)
  double worst_ratio_stated = 0;   // max |p_fixed - p_float| / E_stated(k)
  double worst_error = 0;          // max |p_fixed - p_float|, voxels
};

// Compares every pixel of the scene's image with the float lattice. The fixed and the float
// range may differ only in samples whose float position lies within the position error E_a(k)
// of a face plane on some axis a, i.e. where t_near/Δ or t_far/Δ of that axis is within
// E_a(k)/|Δv_a| of the integer k (for an axis the ray is parallel to: the origin within E of
// the face). Also checks every fixed sample's position against the float one, that it lies in
// the box and that its address is in range.
FloatCompare compare_with_float(const dmvr::Scene& scene, const dmvr::Volume& vol, const Formats& f,
                                const std::string& label) {
  const FrameRegisters regs = dmvr::make_frame_registers(scene, vol, dmvr::VoxelMapping{}, f);
  const dmvr::View view = dmvr::make_view(scene.camera, vol);
  const double min_s = std::min({vol.spacing.x, vol.spacing.y, vol.spacing.z});
  const double delta = scene.step * min_s;
  const double lsb = std::ldexp(1.0, -f.pos_frac);
  FloatCompare out;
  int failures = 0;
  auto fail = [&](const std::string& msg) {
    if (++failures <= 10) ADD_FAILURE() << label << ": " << msg;
  };
  for (int py = 0; py < regs.height; ++py)
    for (int px = 0; px < regs.width; ++px) {
      ++out.rays;
      const std::string where = "pixel " + std::to_string(px) + "," + std::to_string(py);
      const dmvr::FixedRay ray = dmvr::cast_ray(regs, px, py);
      const dmvr::Ray fr = view.pixel_ray(px, py);
      const dmvr::SampleRange range = dmvr::clip_ray(fr, vol, delta);
      const ErrorModel em = error_model(regs, px, py);
      auto float_pos = [&](int64_t k) {
        return (fr.origin + (double(k) * delta) * fr.direction) / vol.spacing;
      };
      // Sample k's float position within the error of a face plane.
      auto near_face = [&](int64_t k, bool stated) {
        const glm::dvec3 q = float_pos(k);
        for (int a = 0; a < 3; ++a) {
          const double e = stated ? em.stated(double(k)) : em.full(a, double(k));
          if (std::fabs(q[a]) <= e || std::fabs(q[a] - (vol.dims[a] - 1)) <= e) return true;
        }
        return false;
      };

      const int64_t fk = ray.k_first, fn = ray.count;
      const int64_t gk = range.first, gn = range.count();
      if (fn == 0 && ray.k_first != 0) fail(where + ": a miss with k_first != 0");
      if (fn > 0) ++out.hits;
      if (fn != gn || (fn > 0 && fk != gk)) {
        ++out.mismatches;
        // The samples in one range and not in the other.
        std::vector<int64_t> differ;
        const int64_t lo = std::min(fn > 0 ? fk : gk, gn > 0 ? gk : fk);
        const int64_t hi = std::max(fn > 0 ? fk + fn : gk + gn, gn > 0 ? gk + gn : fk + fn);
        for (int64_t k = lo; k < hi; ++k) {
          const bool in_fixed = fn > 0 && k >= fk && k < fk + fn;
          const bool in_float = gn > 0 && k >= gk && k < gk + gn;
          if (in_fixed != in_float) differ.push_back(k);
        }
        auto explained = [&](bool stated) {
          for (int64_t k : differ)
            if (!near_face(k, stated)) return false;
          return true;
        };
        if (!explained(false)) {
          ++out.unexplained;
          fail(where + ": fixed k_first " + std::to_string(fk) + " count " + std::to_string(fn) +
               ", float " + std::to_string(gk) + " count " + std::to_string(gn) + " (" +
               std::to_string(differ.size()) + " samples differ)");
        }
        if (!explained(true)) ++out.unexplained_stated;
      }

      // Every fixed sample: in the box, addressable, near the float position.
      Vec3i p = dmvr::sample_position(ray, fk);
      for (int64_t k = fk; k < fk + fn; ++k) {
        ++out.samples;
        const glm::dvec3 q = float_pos(k);
        const dmvr::SampleAddress sa = dmvr::address_sample(p, f);
        for (int a = 0; a < 3; ++a) {
          const int64_t lim = (regs.vol_dim[a] - 1) << f.pos_frac;
          if (p[a] < 0 || p[a] > lim)
            fail(where + ": sample " + std::to_string(k) + " outside the box");
          if (sa.base[a] < 0 || sa.base[a] > regs.vol_dim[a] - 1)
            fail(where + ": base voxel out of range");
          const double err = std::fabs(double(p[a]) * lsb - q[a]);
          out.worst_error = std::max(out.worst_error, err);
          out.worst_ratio = std::max(out.worst_ratio, err / em.full(a, double(k)));
          out.worst_ratio_stated = std::max(out.worst_ratio_stated, err / em.stated(double(k)));
          if (err > em.full(a, double(k)))
            fail(where + ": sample " + std::to_string(k) + " axis " + std::to_string(a) +
                 " position error " + std::to_string(err) + " above the bound " +
                 std::to_string(em.full(a, double(k))));
        }
        for (int a = 0; a < 3; ++a) p[a] += ray.step[a];
      }
    }
  std::cout << label << ": " << out.rays << " rays, " << out.hits << " hit, " << out.samples
            << " samples; " << out.mismatches << " differ from float (" << out.unexplained
            << " unexplained; " << out.unexplained_stated
            << " unexplained by the §8.2 bound alone); worst position error " << out.worst_error
            << " voxel = " << out.worst_ratio << " x full bound, " << out.worst_ratio_stated
            << " x §8.2 bound\n";
  EXPECT_EQ(out.unexplained, 0) << label;
  return out;
}

std::vector<fs::path> scene_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(DMVR_ASSETS) / "scenes"))
    if (e.path().extension() == ".json" && !dmvr::load_scene(e.path()).surface)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

bool fits(const dmvr::Volume& v, const Formats& f) {
  return v.dims.x <= (1 << f.dim_bits) && v.dims.y <= (1 << f.dim_bits) &&
         v.dims.z <= (1 << f.dim_bits);
}

TEST(FixedRayCaster, MatchesFloatLatticeOnAssetScenes) {
  make_rng();  // no randomness; printed for uniformity
  const std::vector<NamedFormats> configs = all_configs();
  const std::vector<fs::path> files = scene_files();
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    dmvr::Scene scene = dmvr::load_scene(file);
    scene.camera.width = scene.camera.height = 48;
    const dmvr::Volume vol = dmvr::load_scene_volume(scene);
    for (const NamedFormats& c : configs) {
      if (!fits(vol, c.f)) continue;
      compare_with_float(scene, vol, c.f, file.stem().string() + " [" + c.name + "]");
    }
  }
}

dmvr::Scene orbit_scene(dmvr::Projection proj, double az, double el, double dist, double step,
                        int w, int h) {
  dmvr::Scene s;
  s.camera.projection = proj;
  s.camera.azimuth_deg = az;
  s.camera.elevation_deg = el;
  s.camera.distance = dist;
  s.camera.width = w;
  s.camera.height = h;
  s.step = step;
  return s;
}

TEST(FixedRayCaster, MatchesFloatLatticeOnSyntheticScenes) {
  make_rng();
  const std::vector<NamedFormats> configs = all_configs();
  struct Case {
    glm::ivec3 dims;
    glm::dvec3 spacing;
  };
  const std::vector<Case> volumes{{{20, 16, 12}, {1, 1, 1}},
                                  {{33, 17, 9}, {1.0, 2.0, 0.5}},
                                  {{2, 2, 2}, {1, 1, 1}},
                                  {{1, 7, 1}, {1, 1, 1}}};
  const std::vector<std::pair<double, double>> orbits{
      {0, 0}, {90, 0}, {180, 0}, {-90, 0}, {37, 21}, {-120, -50}, {45, 35.264389682754654}};
  for (const Case& vc : volumes) {
    dmvr::Volume vol = dmvr::make_constant(vc.dims, 8, 7);
    vol.spacing = vc.spacing;
    for (const NamedFormats& c : configs)
      for (dmvr::Projection proj : {dmvr::Projection::perspective, dmvr::Projection::parallel})
        for (auto [az, el] : orbits)
          for (double step : {1.0 / 64, 0.5, 1.7, 16.0}) {
            const dmvr::Scene s = orbit_scene(proj, az, el, 2.5, step, 17, 13);
            compare_with_float(s, vol, c.f,
                               "constant " + std::to_string(vc.dims.x) + "x" +
                                   std::to_string(vc.dims.y) + "x" + std::to_string(vc.dims.z) +
                                   (proj == dmvr::Projection::parallel ? " parallel" : " persp") +
                                   " az " + std::to_string(az) + " el " + std::to_string(el) +
                                   " step " + std::to_string(step) + " [" + c.name + "]");
          }
  }
}

// ---------------------------------------------------------------------------------------------
// The position-error bound of §8.2 along a long diagonal

struct DiagonalResult {
  double worst_error = 0, worst_ratio = 0;
  int64_t samples = 0;
};

// One ray from exact real origin o_r (voxels) along the exact direction dreg/|dreg| (the
// direction registers taken as exact) with STEP_SCALE ss (exact by construction): every sample
// against origin + k·SS·dir, in long double. bound(k) is checked for every k.
template <typename Bound>
DiagonalResult diagonal_errors(const Formats& f, int64_t n, const glm::dvec3& o_r,
                               const Vec3i& dreg, const Vec3i& ss, Bound bound,
                               const std::string& what) {
  const int F = f.pos_frac;
  const long double lsb = std::ldexp(1.0L, -F);
  Vec3i org{};
  for (int a = 0; a < 3; ++a) org[a] = std::llround(std::ldexp(o_r[a], F));
  const FrameRegisters r = ray_registers(f, splat(n), org, dreg, ss);
  const dmvr::FixedRay ray = check_against_brute_force(r, what);
  const long double len = std::sqrt(static_cast<long double>(dreg[0]) * dreg[0] +
                                    static_cast<long double>(dreg[1]) * dreg[1] +
                                    static_cast<long double>(dreg[2]) * dreg[2]);
  DiagonalResult res;
  Vec3i p = dmvr::sample_position(ray, ray.k_first);
  int failures = 0;
  for (int64_t k = ray.k_first; k < ray.k_first + ray.count; ++k) {
    if (k % 997 == 0) {
      EXPECT_EQ(p, dmvr::sample_position(ray, k)) << what;
    }
    for (int a = 0; a < 3; ++a) {
      const long double exact =
          static_cast<long double>(o_r[a]) + k * (ss[a] * lsb) * (dreg[a] / len);
      const double err = static_cast<double>(std::fabs(p[a] * lsb - exact));
      const double b = bound(k);
      res.worst_error = std::max(res.worst_error, err);
      res.worst_ratio = std::max(res.worst_ratio, err / b);
      if (err > b && ++failures <= 5)
        ADD_FAILURE() << what << ": sample " << k << " axis " << a << " error " << err
                      << " above the bound " << b;
    }
    ++res.samples;
    for (int a = 0; a < 3; ++a) p[a] += ray.step[a];
  }
  return res;
}

TEST(FixedRayCaster, PositionErrorAlongLongDiagonal) {
  std::mt19937_64 rng = make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac, R = f.rsqrt_frac;
    const double lsb = std::ldexp(1.0, -F);
    // §8.2: k·(2^-(F+1) + 2^(7-R)) plus the origin's rounding (2^-(F+1)).
    auto stated = [&](int64_t k) {
      return 0.5 * lsb + double(k) * (0.5 * lsb + std::ldexp(1.0, 7 - R));
    };
    // A 257^3 box (256 voxels per axis; 256 in `narrow`, whose dim_bits is 8), step 1/16 voxel.
    const int64_t n = std::min<int64_t>(257, one(f.dim_bits));
    const Vec3i ss = splat(one(F) / 16);
    const Vec3i diag = splat(one(f.dir_frac));
    DiagonalResult worst;
    auto merge = [&](const DiagonalResult& r) {
      worst.worst_error = std::max(worst.worst_error, r.worst_error);
      worst.worst_ratio = std::max(worst.worst_ratio, r.worst_ratio);
      worst.samples += r.samples;
    };
    const DiagonalResult main =
        diagonal_errors(f, n, {-0.3712, -0.2291, -0.4487}, diag, ss, stated, c.name + " diagonal");
    EXPECT_GE(main.samples, (n - 2) * 27);  // ~(n-1)·sqrt(3)·16 samples
    merge(main);
    // Other directions through the box, the direction registers as exact.
    std::uniform_int_distribution<int64_t> comp(one(f.dir_frac) / 4, one(f.dir_frac));
    for (int i = 0; i < 12; ++i) {
      Vec3i d{comp(rng), comp(rng), comp(rng)};
      d[i % 3] = one(f.dir_frac);
      for (int a = 0; a < 3; ++a)
        if ((i >> a) & 1 && i > 3) d[a] = -d[a];
      glm::dvec3 o;
      for (int a = 0; a < 3; ++a) o[a] = d[a] > 0 ? -0.4 : double(n - 1) + 0.4;
      merge(diagonal_errors(f, n, o, d, ss, stated, c.name + " direction " + std::to_string(i)));
    }
    std::cout << "position error " << c.name << " (step 1/16, " << worst.samples
              << " samples): worst " << worst.worst_error << " voxel, " << worst.worst_ratio
              << " x the §8.2 bound\n";

    // Large steps: STEP_SCALE up to 16 (scene step 16). The §8.2 figure budgets 8 units of 2^-R
    // for the unit vector; the derived bound uses the rsqrt bound instead. Assert the derived
    // bound along the rays; measure the per-step error against §8.2's per-step term.
    const double e_u = rsqrt_rel_bound(f) + std::ldexp(0.5, -R);
    const double stated_step = 0.5 * lsb + std::ldexp(1.0, 7 - R);
    const std::vector<int64_t> seed = dmvr::make_rsqrt_seed(f);
    double worst_derived = 0, worst_step_ratio = 0;
    for (int64_t s16 : {int64_t{1}, int64_t{64}, int64_t{256}}) {  // 1/16, 4, 16 voxels
      const Vec3i ssl = splat(one(F) / 16 * s16);
      const double ssr = double(s16) / 16;
      auto derived = [&](int64_t k) { return 0.5 * lsb + double(k) * (0.5 * lsb + ssr * e_u); };
      for (int i = 0; i < 12; ++i) {
        // Along an axis, a face diagonal and the space diagonal (q = 4^U, 2·4^U, 3·4^U: the
        // ends of the seed table, where rsqrt errs most), then random directions.
        const int64_t U1 = one(f.dir_frac);
        Vec3i d = i == 0   ? Vec3i{U1, 0, 0}
                  : i == 1 ? Vec3i{U1, U1, 0}
                  : i == 2 ? splat(U1)
                           : Vec3i{comp(rng), comp(rng), comp(rng)};
        d[i % 3] = U1;
        const DiagonalResult r =
            diagonal_errors(f, n, {-0.3, -0.1, -0.2}, d, ssl, derived, c.name + " large step");
        worst_derived = std::max(worst_derived, r.worst_ratio);
        const long double len = std::sqrt(static_cast<long double>(d[0]) * d[0] +
                                          static_cast<long double>(d[1]) * d[1] +
                                          static_cast<long double>(d[2]) * d[2]);
        const Vec3i st = dmvr::ray_step(dmvr::unit_direction(d, f, seed), ssl, f);
        for (int a = 0; a < 3; ++a) {
          const double per_step =
              static_cast<double>(std::fabs(st[a] * std::ldexp(1.0L, -F) - ssr * (d[a] / len)));
          worst_step_ratio = std::max(worst_step_ratio, per_step / stated_step);
        }
      }
    }
    std::cout << "position error " << c.name << " (steps 1/16..16 voxels): worst " << worst_derived
              << " x the derived bound; per-step error up to " << worst_step_ratio
              << " x the §8.2 per-step term 2^-(F+1) + 2^(7-R)\n";
  }
}

// ---------------------------------------------------------------------------------------------
// Extremes

TEST(FixedRayCaster, RaysAlongEachAxis) {
  make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac;
    const Vec3i dims{9, 13, 17};
    for (int a = 0; a < 3; ++a)
      for (int sign : {1, -1}) {
        Vec3i d{0, 0, 0};
        d[a] = sign * one(f.dir_frac);
        for (int64_t ss : {one(F) / 2, one(F), one(F) / 64 * 3, one(F) * 16}) {
          // Start 0.25 voxel outside the face the ray enters through; the other coordinates
          // inside, on the lower face, on the upper face, and one LSB outside either.
          for (int variant = 0; variant < 5; ++variant) {
            Vec3i o{};
            for (int b = 0; b < 3; ++b) {
              const int64_t lim = (dims[b] - 1) << F;
              if (b == a) {
                o[b] = sign > 0 ? -one(F) / 4 : lim + one(F) / 4;
              } else {
                o[b] = variant == 0   ? lim / 3
                       : variant == 1 ? 0
                       : variant == 2 ? lim
                       : variant == 3 ? -1
                                      : lim + 1;
              }
            }
            const FrameRegisters r = ray_registers(f, dims, o, d, splat(ss));
            const std::string what = c.name + " axis " + std::to_string(a) + " sign " +
                                     std::to_string(sign) + " variant " + std::to_string(variant);
            const dmvr::FixedRay ray = check_against_brute_force(r, what);
            for (int b = 0; b < 3; ++b)
              if (b != a) {
                EXPECT_EQ(ray.step[b], 0) << what;
              }
            EXPECT_NE(ray.step[a], 0) << what;
            if (variant >= 3) {
              EXPECT_EQ(ray.count, 0) << what;
              EXPECT_EQ(ray.k_first, 0) << what;
              continue;
            }
            // The float lattice count: the step is SS up to rsqrt's error.
            const double sv = std::fabs(double(ray.step[a]));
            const double lim = double((dims[a] - 1) << F), o0 = double(one(F) / 4);
            const int64_t first = int64_t(std::ceil(o0 / sv));
            const int64_t last = int64_t(std::floor((lim + o0) / sv));
            EXPECT_EQ(ray.count, std::max<int64_t>(0, last - first + 1)) << what;
            if (last >= first) {
              EXPECT_EQ(ray.k_first, first) << what;
            }
          }
        }
      }
  }
}

TEST(FixedRayCaster, RayInAFacePlaneAndGrazingEdgesAndCorners) {
  make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac;
    const int64_t U1 = one(f.dir_frac);
    const Vec3i dims{11, 6, 8};
    auto lim = [&](int a) { return (dims[a] - 1) << F; };
    const Vec3i ss = splat(one(F) / 2);
    // In the face planes y = 0 and y = n_y - 1, moving in x and z: kept; one LSB off: a miss.
    for (int64_t y : {int64_t{0}, lim(1), int64_t{-1}, lim(1) + 1}) {
      const FrameRegisters r =
          ray_registers(f, dims, {-one(F) * 2, y, -one(F) / 3}, {U1, 0, U1 / 2}, ss);
      const dmvr::FixedRay ray =
          check_against_brute_force(r, c.name + " face y " + std::to_string(y));
      EXPECT_EQ(ray.step[1], 0);
      EXPECT_EQ(ray.count > 0, y == 0 || y == lim(1)) << c.name << " y " << y;
    }
    // Along the edge y = 0, z = n_z - 1, moving in -x: kept; one LSB outside in z: a miss.
    for (int64_t z : {lim(2), lim(2) + 1}) {
      const FrameRegisters r = ray_registers(f, dims, {lim(0) + 7, 0, z}, {-U1, 0, 0}, ss);
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " edge");
      EXPECT_EQ(ray.count > 0, z == lim(2)) << c.name;
    }
    // Diagonal in the plane z = 2 touching the edge x = 0, y = 0 in exactly one sample K: before
    // K it is at x < 0, after K at y < 0. One LSB further out: no sample at all.
    const Vec3i dxy{U1, -U1, 0};
    const Vec3i st = dmvr::ray_step(dmvr::unit_direction(dxy, f, dmvr::make_rsqrt_seed(f)), ss, f);
    ASSERT_GT(st[0], 0);
    ASSERT_LT(st[1], 0);
    EXPECT_EQ(st[2], 0);
    const int64_t K = 37;
    for (int64_t shift : {int64_t{0}, int64_t{-1}, int64_t{1}}) {
      const Vec3i o{-K * st[0] + shift, -K * st[1], 2 * one(F)};
      const FrameRegisters r = ray_registers(f, dims, o, dxy, ss);
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " corner graze");
      if (shift == -1) {
        EXPECT_EQ(ray.count, 0) << c.name;
      } else {
        EXPECT_EQ(ray.count, 1) << c.name << " shift " << shift;
        EXPECT_EQ(ray.k_first, K) << c.name << " shift " << shift;
      }
    }
    // A 3D diagonal leaving exactly through the corner (n-1, n-1, n-1) at sample K; one LSB past
    // the corner in x, the last sample is K - 1.
    const Vec3i d3{U1, U1 * 3 / 4, U1 / 2};
    const Vec3i s3 = dmvr::ray_step(dmvr::unit_direction(d3, f, dmvr::make_rsqrt_seed(f)), ss, f);
    for (int64_t shift : {int64_t{0}, int64_t{1}}) {
      const int64_t K3 = 9;
      const Vec3i o{lim(0) - K3 * s3[0] + shift, lim(1) - K3 * s3[1], lim(2) - K3 * s3[2]};
      const FrameRegisters r = ray_registers(f, dims, o, d3, ss);
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " 3d corner");
      ASSERT_GT(ray.count, 0);
      EXPECT_EQ(ray.k_first + ray.count - 1, shift == 0 ? K3 : K3 - 1) << c.name;
      EXPECT_EQ(ray.k_first, 0) << c.name;  // the origin is inside the box
    }
  }
}

TEST(FixedRayCaster, EyeInsideTheVolume) {
  std::mt19937_64 rng = make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac;
    const Vec3i dims{21, 5, 14};
    std::uniform_int_distribution<int64_t> comp(-one(f.dir_frac), one(f.dir_frac));
    for (int i = 0; i < 500; ++i) {
      Vec3i o{}, d{comp(rng), comp(rng), comp(rng)};
      d[i % 3] = one(f.dir_frac);
      for (int a = 0; a < 3; ++a)
        o[a] = std::uniform_int_distribution<int64_t>(0, (dims[a] - 1) << F)(rng);
      if (i % 5 == 0) o[i % 3] = 0;  // on a face, moving in or out
      const FrameRegisters r = ray_registers(f, dims, o, d, splat(one(F) * 3 / 4));
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " inside");
      EXPECT_EQ(ray.k_first, 0) << c.name;
      EXPECT_GE(ray.count, 1) << c.name;
    }
    // A perspective scene with the eye at the box centre: every pixel starts inside.
    dmvr::Volume vol = dmvr::make_constant({21, 5, 14}, 8, 1);
    dmvr::Scene s;
    s.camera.has_orbit = false;
    s.camera.eye = {10.1, 2.05, 6.3};
    s.camera.target = {11.0, 2.4, 5.0};
    s.camera.fov_deg = 120;
    s.camera.width = 19;
    s.camera.height = 15;
    const FrameRegisters regs = dmvr::make_frame_registers(s, vol, dmvr::VoxelMapping{}, f);
    for (int py = 0; py < regs.height; ++py)
      for (int px = 0; px < regs.width; ++px) {
        const dmvr::FixedRay ray = dmvr::cast_ray(regs, px, py);
        EXPECT_EQ(ray.k_first, 0) << c.name << " pixel " << px << "," << py;
        EXPECT_GE(ray.count, 1) << c.name << " pixel " << px << "," << py;
      }
    compare_with_float(s, vol, f, "eye inside [" + c.name + "]");
  }
}

TEST(FixedRayCaster, TinyVolumes) {
  make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac;
    const int64_t U1 = one(f.dir_frac);
    const Vec3i ss = splat(one(F) / 2);
    // 1x1x1: the box is the point (0,0,0). Along x through it: exactly one sample.
    const std::vector<int64_t> seed = dmvr::make_rsqrt_seed(f);
    const Vec3i sx = dmvr::ray_step(dmvr::unit_direction({U1, 0, 0}, f, seed), ss, f);
    for (int64_t dy : {int64_t{0}, int64_t{1}}) {
      const FrameRegisters r = ray_registers(f, {1, 1, 1}, {-5 * sx[0], dy, 0}, {U1, 0, 0}, ss);
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " 1x1x1 axis");
      if (dy == 0) {
        EXPECT_EQ(ray.count, 1) << c.name;
        EXPECT_EQ(ray.k_first, 5) << c.name;
        EXPECT_EQ(dmvr::sample_position(ray, 5), (Vec3i{0, 0, 0})) << c.name;
      } else {
        EXPECT_EQ(ray.count, 0) << c.name;
      }
    }
    // Diagonally through the point: its step reaches (0,0,0) at sample 3 exactly.
    {
      const Vec3i d{U1, -U1 / 2, U1 / 4};
      const Vec3i st = dmvr::ray_step(dmvr::unit_direction(d, f, seed), ss, f);
      const FrameRegisters r =
          ray_registers(f, {1, 1, 1}, {-3 * st[0], -3 * st[1], -3 * st[2]}, d, ss);
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " 1x1x1 diagonal");
      EXPECT_EQ(ray.count, 1) << c.name;
      EXPECT_EQ(ray.k_first, 3) << c.name;
    }
    // 1xNx1: along y on the line x = z = 0, from one step before the first voxel: samples at
    // k = 1 .. 1 + floor((N-1)/step); across the line, at most one sample.
    const Vec3i sy = dmvr::ray_step(dmvr::unit_direction({0, U1, 0}, f, seed), ss, f);
    for (int64_t n : {int64_t{1}, int64_t{2}, int64_t{7}}) {
      const FrameRegisters r = ray_registers(f, {1, n, 1}, {0, -sy[1], 0}, {0, U1, 0}, ss);
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " 1xNx1 along");
      EXPECT_EQ(ray.k_first, 1) << c.name << " n " << n;
      EXPECT_EQ(ray.count, ((n - 1) << F) / sy[1] + 1) << c.name << " n " << n;
      const FrameRegisters r2 =
          ray_registers(f, {1, n, 1}, {-one(F), one(F) / 3, 0}, {U1, U1 / 3, 0}, ss);
      const dmvr::FixedRay across = check_against_brute_force(r2, c.name + " 1xNx1 across");
      EXPECT_LE(across.count, 1) << c.name;
    }
    // Scenes of tiny volumes against the float lattice.
    for (glm::ivec3 dims : {glm::ivec3{1, 1, 1}, glm::ivec3{1, 9, 1}, glm::ivec3{1, 1, 2}}) {
      const dmvr::Volume vol = dmvr::make_constant(dims, 8, 1);
      for (auto [az, el] : {std::pair{0.0, 0.0}, {90.0, 0.0}, {30.0, 20.0}})
        for (dmvr::Projection proj : {dmvr::Projection::parallel, dmvr::Projection::perspective})
          compare_with_float(orbit_scene(proj, az, el, 2.5, 0.5, 9, 9), vol, f,
                             "tiny " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                                 std::to_string(dims.z) + " az " + std::to_string(az) + " [" +
                                 c.name + "]");
    }
  }
}

TEST(FixedRayCaster, LargestAddressableVolume) {
  make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac;
    const int64_t n = one(f.dim_bits);
    const int64_t lim = (n - 1) << F;
    // Corner to corner at one voxel per sample, and back, from just outside the box.
    for (int sign : {1, -1}) {
      const Vec3i o = sign > 0 ? splat(-one(F) / 3) : splat(lim + one(F) / 3);
      const FrameRegisters r =
          ray_registers(f, splat(n), o, splat(sign * one(f.dir_frac)), splat(one(F)));
      const dmvr::FixedRay ray = check_against_brute_force(r, c.name + " largest diagonal");
      EXPECT_GE(ray.count, (n - 1) * 1732 / 1000 - 1) << c.name;
      for (int a = 0; a < 3; ++a) {
        const Vec3i first = dmvr::sample_position(ray, ray.k_first);
        const Vec3i last = dmvr::sample_position(ray, ray.k_first + ray.count - 1);
        EXPECT_GE(std::min(first[a], last[a]), 0);
        EXPECT_LE(std::max(first[a], last[a]), lim);
      }
    }
    // A scene of that size (the registers only: no voxels are needed).
    dmvr::Volume vol;
    vol.dims = {int(n), int(n), int(n)};
    vol.name = "largest";
    for (auto [az, el] : {std::pair{30.0, 20.0}, {0.0, 0.0}, {-135.0, -35.0}})
      for (dmvr::Projection proj : {dmvr::Projection::perspective, dmvr::Projection::parallel})
        compare_with_float(
            orbit_scene(proj, az, el, 1.8, 0.5, 12, 12), vol, f,
            "largest " + std::to_string(n) + "^3 az " + std::to_string(az) + " [" + c.name + "]");
  }
}

TEST(FixedRayCaster, Misses) {
  make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac;
    const int64_t U1 = one(f.dir_frac);
    const Vec3i dims{8, 8, 8};
    const int64_t lim = 7 << F;
    const Vec3i ss = splat(one(F) / 2);
    struct Case {
      const char* what;
      Vec3i o, d, ss;
    };
    const std::vector<Case> cases{
        {"pointing away", {lim + one(F), lim / 2, lim / 2}, {U1, U1 / 5, 0}, ss},
        {"beside the box, parallel", {-one(F), lim + 3, lim / 2}, {U1, 0, U1 / 2}, ss},
        {"box behind the origin", {lim + 5 * one(F), lim + 5 * one(F), lim / 2}, {U1, U1, 0}, ss},
        {"passing a corner", {-one(F), lim + one(F) / 2 + 2, 0}, {U1, U1, 0}, ss},
        {"zero direction", {lim / 2, lim / 2, lim / 2}, {0, 0, 0}, ss},
        {"zero step scale", {lim / 2, lim / 2, lim / 2}, {U1, U1 / 3, 0}, {0, 0, 0}},
    };
    for (const Case& k : cases) {
      const FrameRegisters r = ray_registers(f, dims, k.o, k.d, k.ss);
      const dmvr::FixedRay ray = dmvr::cast_ray(r, 0, 0);
      EXPECT_EQ(ray.count, 0) << c.name << " " << k.what;
      EXPECT_EQ(ray.k_first, 0) << c.name << " " << k.what;
      check_against_brute_force(r, c.name + " " + k.what);
    }
    // All steps zero although the origin is inside: a miss by definition (§8.2).
    EXPECT_EQ(dmvr::clip_lattice({1, 1, 1}, {0, 0, 0}, dims, f), (dmvr::LatticeRange{}));
    // A wrong seed table is an error, not undefined behaviour.
    FrameRegisters bad = ray_registers(f, dims, {}, {U1, 0, 0}, ss);
    bad.rsqrt_seed.pop_back();
    EXPECT_THROW(dmvr::cast_ray(bad, 0, 0), dmvr::Error);
  }
}

TEST(FixedRayCaster, RandomRaysClipLikeTheBruteForce) {
  std::mt19937_64 rng = make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac;
    const int64_t U1 = one(f.dir_frac);
    std::uniform_int_distribution<int64_t> comp(-U1, U1);
    const int64_t nmax = std::min<int64_t>(48, one(f.dim_bits));
    std::uniform_int_distribution<int64_t> dim(1, nmax);
    int64_t hits = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3i dims{dim(rng), dim(rng), dim(rng)};
      Vec3i o{}, d{comp(rng), comp(rng), comp(rng)};
      d[i % 3] = (i & 4) ? U1 : -U1;
      if (i % 4 == 1) d[(i + 1) % 3] = 0;
      if (i % 8 == 3) d[(i + 1) % 3] = d[(i + 2) % 3] = 0;
      for (int a = 0; a < 3; ++a) {
        const int64_t lim = (dims[a] - 1) << F;
        o[a] = std::uniform_int_distribution<int64_t>(-lim - 4 * one(F), 2 * lim + 4 * one(F))(rng);
        if (i % 16 == a) o[a] = (i & 32) ? lim : 0;  // on a face
      }
      const int64_t s = std::uniform_int_distribution<int64_t>(one(F) / 4, 2 * one(F))(rng);
      const FrameRegisters r = ray_registers(f, dims, o, d, splat(s));
      hits += check_against_brute_force(r, c.name + " random " + std::to_string(i)).count > 0;
      if (::testing::Test::HasFailure()) return;
    }
    std::cout << "random clipping " << c.name << ": 3000 rays, " << hits << " hit\n";
  }
}

// ---------------------------------------------------------------------------------------------
// Sample addressing

TEST(FixedSampleAddress, BaseWeightsAndNeighbours) {
  std::mt19937_64 rng = make_rng();
  for (const NamedFormats& c : all_configs()) {
    const Formats& f = c.f;
    const int F = f.pos_frac, W = f.weight_bits;
    const int64_t nmax = one(f.dim_bits);
    for (const Vec3i dims : {Vec3i{1, 1, 1}, Vec3i{2, 3, 5}, Vec3i{nmax, 1, 17}, splat(nmax)}) {
      const Vec3i lim{(dims[0] - 1) << F, (dims[1] - 1) << F, (dims[2] - 1) << F};
      // p = (n-1)·2^F: base n-1, weight 0, the upper neighbour clamped to the base.
      const dmvr::SampleAddress top = dmvr::address_sample(lim, f);
      EXPECT_EQ(top.base, (Vec3i{dims[0] - 1, dims[1] - 1, dims[2] - 1})) << c.name;
      EXPECT_EQ(top.weight, (Vec3i{0, 0, 0})) << c.name;
      for (int idx = 0; idx < 8; ++idx)
        EXPECT_EQ(dmvr::neighbour(top.base, idx, dims), top.base) << c.name << " " << idx;
      // p = 0.
      const dmvr::SampleAddress zero = dmvr::address_sample({0, 0, 0}, f);
      EXPECT_EQ(zero.base, (Vec3i{0, 0, 0}));
      EXPECT_EQ(zero.weight, (Vec3i{0, 0, 0}));
      for (int idx = 0; idx < 8; ++idx) {
        const Vec3i nb = dmvr::neighbour(zero.base, idx, dims);
        for (int a = 0; a < 3; ++a)
          EXPECT_EQ(nb[a], std::min<int64_t>((idx >> a) & 1, dims[a] - 1)) << c.name;
      }
      // Just below a voxel plane: the largest weight.
      if (dims[0] > 1) {
        const dmvr::SampleAddress below = dmvr::address_sample({one(F) - 1, 0, 0}, f);
        EXPECT_EQ(below.base[0], 0);
        EXPECT_EQ(below.weight[0], one(W) - 1);
      }
      // Random positions in the box against the reference with / and %.
      for (int i = 0; i < 20000; ++i) {
        Vec3i p{};
        for (int a = 0; a < 3; ++a) p[a] = std::uniform_int_distribution<int64_t>(0, lim[a])(rng);
        if (i % 10 == 0) p[i % 3] = lim[i % 3];
        const dmvr::SampleAddress s = dmvr::address_sample(p, f);
        for (int a = 0; a < 3; ++a) {
          ASSERT_EQ(s.base[a], p[a] / one(F)) << c.name;
          ASSERT_EQ(s.weight[a], (p[a] % one(F)) / one(F - W)) << c.name;
          ASSERT_LT(s.weight[a], one(W));
        }
        for (int idx = 0; idx < 8; ++idx) {
          const Vec3i nb = dmvr::neighbour(s.base, idx, dims);
          const int64_t dx = idx % 2, dy = (idx / 2) % 2, dz = idx / 4;
          ASSERT_EQ(nb, (Vec3i{std::min(s.base[0] + dx, dims[0] - 1),
                               std::min(s.base[1] + dy, dims[1] - 1),
                               std::min(s.base[2] + dz, dims[2] - 1)}))
              << c.name << " index " << idx;
        }
      }
    }
  }
}

}  // namespace
