// What the scan displacement unit's tests share: the layout of a sample on the ports
// (dmvr_displace_pkg::displace_sample_t, LSB first) and random samples as the unit's edges and
// spans see them.
#pragma once

#include <algorithm>
#include <cstdint>

#include "dmvr/fixed/displace_formats.h"
#include "dmvr/fixed/scan_point.h"
#include "dmvr/harness/random.h"
#include "wide_bits.h"

namespace dmvr::unit {

inline constexpr unsigned kScreenBits = kDisplaceFormats.screen_bits;
inline constexpr unsigned kUnitBits = kDisplaceFormats.unit_bits;
inline constexpr unsigned kTexCoordBits = kDisplaceFormats.tex_coord_bits;
inline constexpr unsigned kHomogBits = kDisplaceFormats.homog_bits;
inline constexpr unsigned kSampleBits =
    2 * kScreenBits + 2 * kUnitBits + 4 * kTexCoordBits + 4 * kHomogBits;
inline constexpr int64_t kUnitOne = int64_t{1} << kDisplaceFormats.unit_frac;

inline void put_sample(Bits& bits, unsigned pos, const FixedSample& s) {
  const auto put = [&](unsigned n, int64_t v) {
    bits.put(pos, n, mask(v, n));
    pos += n;
  };
  put(kScreenBits, s.sx), put(kScreenBits, s.sy), put(kUnitBits, s.z), put(kUnitBits, s.q);
  put(kTexCoordBits, s.uq), put(kTexCoordBits, s.vq);
  for (const int64_t m : s.maximal) put(kHomogBits, m);
  put(kTexCoordBits, s.u), put(kTexCoordBits, s.v);
}

inline FixedSample get_sample(const Bits& bits, unsigned pos) {
  const auto get = [&](unsigned n) {
    const int64_t v = sext(bits.get(pos, n), n);
    pos += n;
    return v;
  };
  FixedSample s{};
  s.sx = get(kScreenBits), s.sy = get(kScreenBits), s.z = get(kUnitBits), s.q = get(kUnitBits);
  s.uq = get(kTexCoordBits), s.vq = get(kTexCoordBits);
  for (int64_t& m : s.maximal) m = get(kHomogBits);
  s.u = get(kTexCoordBits), s.v = get(kTexCoordBits);
  return s;
}

inline bool same_sample(const FixedSample& a, const FixedSample& b) {
  return a.key() == b.key() && a.u == b.u && a.v == b.v;
}

// A value in [lo, hi], the ends favoured.
inline int64_t pick(dmvr::sim::Rng& rng, int64_t lo, int64_t hi) {
  if (rng.percent(10)) return lo;
  if (rng.percent(10)) return hi;
  return lo + static_cast<int64_t>(rng.next() % static_cast<std::uint64_t>(hi - lo + 1));
}

// A sample as the walker's: a screen position within +-screen_span (and the guard band), q in
// (0, 1], u and v (and u·q, v·q) within 5 units, H anywhere in its format.
inline FixedSample random_sample(dmvr::sim::Rng& rng, int64_t screen_span) {
  const int64_t screen = int64_t{1} << (kScreenBits - 1);
  const int64_t tex = 5 * kUnitOne - 1;
  const int64_t homog = int64_t{1} << (kHomogBits - 1);
  const auto coordinate = [&] {
    return rng.percent(60) ? pick(rng, -kUnitOne, 2 * kUnitOne) : pick(rng, -tex, tex);
  };
  FixedSample s{};
  s.sx = pick(rng, -std::min(screen, screen_span), std::min(screen - 1, screen_span));
  s.sy = pick(rng, -std::min(screen, screen_span), std::min(screen - 1, screen_span));
  s.z = pick(rng, -(int64_t{1} << (kUnitBits - 1)), (int64_t{1} << (kUnitBits - 1)) - 1);
  s.q = rng.percent(15) ? 1 : pick(rng, 1, kUnitOne);
  s.uq = coordinate(), s.vq = coordinate();
  for (int64_t& m : s.maximal)
    m = rng.percent(50) ? pick(rng, -homog, homog - 1)
                        : pick(rng, -(int64_t{1} << 30), int64_t{1} << 30);
  s.u = coordinate(), s.v = coordinate();
  return s;
}

// Random bits in every field: what a port must ignore.
inline FixedSample garbage_sample(dmvr::sim::Rng& rng) {
  FixedSample s{};
  for (int64_t* f : {&s.sx, &s.sy, &s.z, &s.q, &s.uq, &s.vq, &s.u, &s.v})
    *f = static_cast<int64_t>(rng.next());
  for (int64_t& m : s.maximal) m = static_cast<int64_t>(rng.next());
  return s;
}

}  // namespace dmvr::unit
