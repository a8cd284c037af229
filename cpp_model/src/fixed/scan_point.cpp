// The point datapath of the fixed scan displacement unit: interpolation at an exact parameter,
// the division per point, the sampler with its texture port and the displacer, in the order of
// dmvr_displace_point's stages.
#include "dmvr/fixed/scan_point.h"

#include "dmvr/fixed/displace_formats.h"

namespace dmvr {

FixedSample fixed_scan_sample(const FixedSample& a, const FixedSample& b,
                              const FixedPointJob& job, bool perspective) {
  const int64_t t = displace_parameter(job.t_num, job.t_den);
  const int64_t offset = displace_round_quotient(job.offset_num, job.offset_den);
  FixedSample r;
  r.sx = job.x + (job.offset_on_y ? 0 : offset);
  r.sy = job.y + (job.offset_on_y ? offset : 0);
  r.z = displace_lerp(a.z, b.z, t);
  r.q = displace_lerp(a.q, b.q, t);
  r.uq = displace_lerp(a.uq, b.uq, t);
  r.vq = displace_lerp(a.vq, b.vq, t);
  for (int c = 0; c < 4; ++c) r.maximal[c] = displace_lerp(a.maximal[c], b.maximal[c], t);
  if (job.vertex) {
    r.u = a.u;
    r.v = a.v;
  } else {
    r.u = perspective ? displace_divide(r.uq, r.q) : r.uq;
    r.v = perspective ? displace_divide(r.vq, r.q) : r.vq;
  }
  return r;
}

std::array<int64_t, 4> fixed_displace_sample(const FixedSample& s, const FixedMapPort& map) {
  const DisplaceTaps tu = displace_taps(s.u, map.width, map.wrap_u);
  const DisplaceTaps tv = displace_taps(s.v, map.height, false);
  const auto texel = [&](int i, int j) {
    return int64_t{map.texels[static_cast<std::size_t>(j) * map.width + i]};
  };
  const int64_t d = displace_bilinear(texel(tu.i0, tv.i0), texel(tu.i1, tv.i0),
                                      texel(tu.i0, tv.i1), texel(tu.i1, tv.i1), tu.weight,
                                      tv.weight);
  const int xy = kDisplaceFormats.homog_xy_frac - kDisplaceFormats.screen_frac;
  const std::array<int64_t, 4> base{s.sx * (int64_t{1} << xy), s.sy * (int64_t{1} << xy), s.z,
                                    int64_t{1} << kDisplaceFormats.unit_frac};
  std::array<int64_t, 4> p;
  for (int c = 0; c < 4; ++c) p[c] = displace_component(base[c], s.maximal[c], d);
  return p;
}

}  // namespace dmvr
