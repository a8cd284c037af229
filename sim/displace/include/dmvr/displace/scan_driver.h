// Drives the verilated scan displacement unit (hdl/displace/dmvr_displace_scan.sv) through a
// frame: the frame registers, the screen triangles, a texture memory answering its port from
// the map, and its point and triangle streams collected as a dmvr::FixedScanStream (what
// dmvr::scan_displace_unit makes, bit for bit). Random source idles, sink stalls and texture
// latencies for the unit test; none by default, for dmvr render --model rtl.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <type_traits>
#include <utility>

#include "dmvr/fixed/displace_formats.h"
#include "dmvr/fixed/scan_displace.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/watchdog.h"
#include "dmvr/scan_displace.h"

namespace dmvr::displace {

struct ScanDriveOptions {
  unsigned texture_latency = 2;  // cycles from a request to its response, >= 1
  unsigned texture_jitter = 0;   // 0..jitter more per request
  unsigned idle_percent = 0;     // cycles without a triangle offered when one waits
  unsigned stall_percent = 0;    // cycles the point and triangle streams are not taken
  unsigned request_stall_percent = 0;  // cycles the texture port takes no request
  std::uint64_t seed = 1;
  std::uint64_t watchdog_cycles = 100000;  // nothing moving for this long is a hang
};

struct ScanDriveResult {
  FixedScanStream stream;
  std::uint64_t cycles = 0;  // from the first triangle offered to idle
  std::uint32_t scanned = 0, degenerate = 0, rows = 0;  // the unit's counters
  bool error = false, overflow = false;                 // its sticky flags
};

namespace detail {

// A field of `width` bits at `pos` of a Verilator port (an integer or a VlWide).
template <class Port>
void put_bits(Port& port, unsigned pos, unsigned width, std::uint64_t value) {
  for (unsigned i = 0; i < width; ++i) {
    const unsigned b = pos + i;
    const bool bit = (value >> i) & 1u;
    if constexpr (std::is_integral_v<Port>) {
      port = bit ? port | (Port{1} << b) : port & ~(Port{1} << b);
    } else {
      const std::uint32_t m = std::uint32_t{1} << (b % 32);
      port.at(b / 32) = bit ? port.at(b / 32) | m : port.at(b / 32) & ~m;
    }
  }
}
template <class Port>
std::uint64_t get_bits(const Port& port, unsigned pos, unsigned width) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < width; ++i) {
    const unsigned b = pos + i;
    std::uint64_t bit;
    if constexpr (std::is_integral_v<Port>) bit = (static_cast<std::uint64_t>(port) >> b) & 1u;
    else bit = (port.at(b / 32) >> (b % 32)) & 1u;
    v |= bit << i;
  }
  return v;
}
inline int64_t sign_extend(std::uint64_t v, unsigned n) {
  const std::uint64_t half = std::uint64_t{1} << (n - 1);
  return static_cast<int64_t>((v ^ half) - half);
}

}  // namespace detail

// The texture port's response to a request (docs/interfaces.md §12.6): the texels (i0, j0),
// (i1, j0), (i0, j1), (i1, j1) of the map for the taps i0, i1, j0, j1, 16 bits each.
inline std::uint64_t texture_response(const FixedMapPort& map, std::uint64_t taps) {
  const unsigned mb = kDisplaceFormats.map_side_bits, xb = kDisplaceFormats.texel_bits;
  const std::uint64_t field = (std::uint64_t{1} << mb) - 1;
  const auto texel = [&](unsigned i, unsigned j) {
    const std::uint64_t ti = (taps >> (i * mb)) & field, tj = (taps >> (j * mb)) & field;
    return std::uint64_t{map.texels[tj * static_cast<std::uint64_t>(map.width) + ti]};
  };
  return texel(0, 2) | texel(1, 2) << xb | texel(0, 3) << 2 * xb | texel(1, 3) << 3 * xb;
}

// The stream layouts of dmvr_displace_scan (docs/interfaces.md §12.6).
inline constexpr unsigned kScanRoleBits = 3, kScanCrossingBits = 15;

template <class V>
ScanDriveResult drive_scan_unit(dmvr::sim::Clocked<V>& sim, const FixedScanInput& in,
                                const ScanDriveOptions& o = {}) {
  const DisplaceFormats& f = kDisplaceFormats;
  const unsigned sb = f.screen_bits, ub = f.unit_bits, hb = f.homog_bits;
  const FixedScanSettings& s = in.settings;
  dmvr::sim::Rng rng(o.seed);
  sim->perspective_i = s.perspective;
  sim->wrap_u_i = s.map.wrap_u;
  sim->width_i = static_cast<unsigned>(s.width);
  sim->height_i = static_cast<unsigned>(s.height);
  sim->map_width_i = static_cast<unsigned>(s.map.width);
  sim->map_height_i = static_cast<unsigned>(s.map.height);
  sim->tri_valid_i = 0;
  sim->tex_req_ready_i = 0;
  sim->tex_rsp_valid_i = 0;
  sim->pts_ready_i = 0;
  sim->tris_ready_i = 0;
  sim.reset();

  const auto offer = [&](const std::array<FixedScanVertex, 3>& t) {
    unsigned pos = 0;
    for (const FixedScanVertex& v : t) {
      for (const auto& [n, x] : {std::pair{sb, v.sx}, {sb, v.sy}, {ub, v.z}, {ub, v.q},
                                 {ub, v.u}, {ub, v.v}}) {
        detail::put_bits(sim->tri_data_i, pos, n, static_cast<std::uint64_t>(x));
        pos += n;
      }
      for (const int64_t m : v.maximal) {
        detail::put_bits(sim->tri_data_i, pos, hb, static_cast<std::uint64_t>(m));
        pos += hb;
      }
    }
  };

  struct Request {
    std::uint64_t taps, ready_at;
  };
  std::deque<Request> memory;
  ScanDriveResult r;
  dmvr::sim::Watchdog watchdog("dmvr_displace_scan", o.watchdog_cycles);
  std::size_t next = 0;
  bool tri_valid = false, rsp_valid = false;
  const std::uint64_t start = sim.cycle();
  while (true) {
    if (!tri_valid && next < in.triangles.size()) {
      tri_valid = !rng.percent(o.idle_percent);
      if (tri_valid) offer(in.triangles[next]);
    }
    rsp_valid = rsp_valid || (!memory.empty() && memory.front().ready_at <= sim.cycle());
    const std::uint64_t rsp = rsp_valid ? texture_response(s.map, memory.front().taps) : 0;
    const bool req_ready = !rng.percent(o.request_stall_percent);
    const bool pts_ready = !rng.percent(o.stall_percent);
    const bool tris_ready = !rng.percent(o.stall_percent);
    sim->tri_valid_i = tri_valid;
    sim->tex_req_ready_i = req_ready;
    sim->tex_rsp_valid_i = rsp_valid;
    sim->tex_rsp_data_i = rsp;
    sim->pts_ready_i = pts_ready;
    sim->tris_ready_i = tris_ready;
    sim.eval();
    bool moved = false;
    if (tri_valid && sim->tri_ready_o) {
      ++next;
      tri_valid = false;
      moved = true;
    }
    if (sim->tex_req_valid_o && req_ready) {
      memory.push_back({static_cast<std::uint64_t>(sim->tex_req_data_o),
                        sim.cycle() + o.texture_latency + rng.below(o.texture_jitter + 1)});
      moved = true;
    }
    if (rsp_valid && sim->tex_rsp_ready_o) {
      memory.pop_front();
      rsp_valid = false;
      moved = true;
    }
    if (sim->pts_valid_o && pts_ready) {
      ScanPoint<std::array<int64_t, 4>> p{};
      for (unsigned c = 0; c < 4; ++c)
        p.point[c] = detail::sign_extend(detail::get_bits(sim->pts_data_o, c * hb, hb), hb);
      p.role = static_cast<ScanRole>(detail::get_bits(sim->pts_data_o, 4 * hb, kScanRoleBits));
      p.crossing = static_cast<std::int32_t>(detail::sign_extend(
          detail::get_bits(sim->pts_data_o, 4 * hb + kScanRoleBits, kScanCrossingBits),
          kScanCrossingBits));
      r.stream.points.push_back(p);
      moved = true;
    }
    if (sim->tris_valid_o && tris_ready) {
      r.stream.triangles.push_back(
          {static_cast<std::uint32_t>(detail::get_bits(sim->tris_data_o, 0, 32)),
           static_cast<std::uint32_t>(detail::get_bits(sim->tris_data_o, 32, 32)),
           static_cast<std::uint32_t>(detail::get_bits(sim->tris_data_o, 64, 32))});
      moved = true;
    }
    watchdog.cycle(sim.cycle(), moved);
    const bool done = next == in.triangles.size() && !tri_valid && sim->idle_o && memory.empty();
    sim.tick();
    if (done) break;
  }
  r.cycles = sim.cycle() - start;
  r.scanned = sim->scanned_o;
  r.degenerate = sim->degenerate_o;
  r.rows = sim->rows_o;
  r.error = sim->error_o;
  r.overflow = sim->overflow_o;
  return r;
}

}  // namespace dmvr::displace
