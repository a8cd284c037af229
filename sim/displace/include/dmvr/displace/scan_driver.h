// Drives the verilated scan displacement unit (hdl/displace/dmvr_displace_scan.sv) through a
// frame: the frame registers, the screen triangles, a texture memory answering its port from
// the map, and its point and triangle streams collected as a dmvr::FixedScanStream (what
// dmvr::scan_displace_unit makes, bit for bit). Random source idles, sink stalls and texture
// latencies for the unit test; none by default, for dmvr render --model rtl.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "dmvr/fixed/displace_formats.h"
#include "dmvr/fixed/scan_displace.h"
#include "dmvr/harness/ports.h"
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

// A fragment of dmvr_displace_raster: the pixel and z at its centre.
struct Fragment {
  unsigned x, y;
  int64_t z;
  bool operator==(const Fragment&) const = default;
};

// One unit on the bench, dmvr_displace_scan or dmvr_displace_raster (which has no texture port
// and sends fragments): its frame registers, the triangles waiting for it, its texture memory
// and what it sent. eval() sets a cycle's inputs and takes what moves, tick() ends the cycle,
// so that two units can share a clock (the dual pipeline).
template <class V>
class ScanBench {
 public:
  static constexpr bool kDisplaces = requires(V& v) { v.tex_req_valid_o; };

  ScanBench(dmvr::sim::Clocked<V>& sim, const ScanDriveOptions& o, const std::string& name)
      : sim_(sim), o_(o), rng_(o.seed), watchdog_(name, o.watchdog_cycles) {
    if constexpr (kDisplaces) {
      sim->tex_req_ready_i = 0;
      sim->tex_rsp_valid_i = 0;
      sim->pts_ready_i = 0;
      sim->tris_ready_i = 0;
    } else {
      sim->frag_ready_i = 0;
    }
    sim->tri_valid_i = 0;
  }

  // The frame registers, while the unit is idle.
  void frame(const FixedScanSettings& s) {
    settings_ = s;
    if constexpr (kDisplaces) {
      sim_->perspective_i = s.perspective;
      sim_->wrap_u_i = s.map.wrap_u;
      sim_->map_width_i = static_cast<unsigned>(s.map.width);
      sim_->map_height_i = static_cast<unsigned>(s.map.height);
    }
    sim_->width_i = static_cast<unsigned>(s.width);
    sim_->height_i = static_cast<unsigned>(s.height);
  }

  // The unit numbers its points from reset on; the stream's from `first` on.
  void number_from(std::uint32_t first) { number_base_ = first; }
  std::deque<std::array<FixedScanVertex, 3>>& waiting() { return waiting_; }
  const FixedScanStream& stream() const { return stream_; }
  const std::vector<Fragment>& fragments() const { return fragments_; }

  // A cycle's inputs (triangles are taken only while `take_triangles`), evaluated.
  void eval(bool take_triangles = true) {
    if (!tri_valid_ && !waiting_.empty()) {
      tri_valid_ = !rng_.percent(o_.idle_percent);
      if (tri_valid_) offer(waiting_.front());
    }
    sim_->tri_valid_i = tri_valid_;
    bool moved = false;
    if constexpr (kDisplaces) {
      rsp_valid_ = rsp_valid_ || (!memory_.empty() && memory_.front().ready_at <= sim_.cycle());
      const bool req_ready = !rng_.percent(o_.request_stall_percent);
      const bool pts_ready = !rng_.percent(o_.stall_percent);
      const bool tris_ready = take_triangles && !rng_.percent(o_.stall_percent);
      sim_->tex_req_ready_i = req_ready;
      sim_->tex_rsp_valid_i = rsp_valid_;
      sim_->tex_rsp_data_i =
          rsp_valid_ ? texture_response(settings_.map, memory_.front().taps) : 0;
      sim_->pts_ready_i = pts_ready;
      sim_->tris_ready_i = tris_ready;
      sim_.eval();
      if (sim_->tex_req_valid_o && req_ready) {
        memory_.push_back({static_cast<std::uint64_t>(sim_->tex_req_data_o),
                           sim_.cycle() + o_.texture_latency + rng_.below(o_.texture_jitter + 1)});
        moved = true;
      }
      if (rsp_valid_ && sim_->tex_rsp_ready_o) {
        memory_.pop_front();
        rsp_valid_ = false;
        moved = true;
      }
      if (sim_->pts_valid_o && pts_ready) {
        take_point();
        moved = true;
      }
      if (sim_->tris_valid_o && tris_ready) {
        std::array<std::uint32_t, 3> t;
        for (unsigned k = 0; k < 3; ++k)
          t[k] = static_cast<std::uint32_t>(sim::port_bits(sim_->tris_data_o, 32 * k, 32)) -
                 number_base_;
        stream_.triangles.push_back(t);
        moved = true;
      }
    } else {
      const bool frag_ready = !rng_.percent(o_.stall_percent);
      sim_->frag_ready_i = frag_ready;
      sim_.eval();
      if (sim_->frag_valid_o && frag_ready) {
        const unsigned pb = kPixelBits, ub = kDisplaceFormats.unit_bits;
        fragments_.push_back(
            {static_cast<unsigned>(sim::port_bits(sim_->frag_data_o, 0, pb)),
             static_cast<unsigned>(sim::port_bits(sim_->frag_data_o, pb, pb)),
             sim::sign_extend(sim::port_bits(sim_->frag_data_o, 2 * pb, ub), ub)});
        moved = true;
      }
    }
    if (tri_valid_ && sim_->tri_ready_o) {
      waiting_.pop_front();
      tri_valid_ = false;
      moved = true;
    }
    // Not a hang: nothing to do, or a triangle held back by the consumer (whose own watchdog
    // watches it).
    watchdog_.cycle(sim_.cycle(), moved || idle() || !take_triangles);
  }
  void tick() { sim_.rising_edge(); }

  // Nothing waiting, nothing in flight.
  bool idle() const {
    return waiting_.empty() && !tri_valid_ && sim_->idle_o && memory_.empty();
  }

  ScanDriveResult counters() const {
    ScanDriveResult r;
    r.scanned = sim_->scanned_o;
    r.degenerate = sim_->degenerate_o;
    r.rows = sim_->rows_o;
    r.error = sim_->error_o;
    r.overflow = sim_->overflow_o;
    return r;
  }

 private:
  // A fragment's column and row: $clog2(MAX_IMAGE_SIDE) bits.
  static constexpr unsigned kPixelBits =
      std::bit_width(static_cast<unsigned>(kDisplaceFormats.max_side - 1));

  void offer(const std::array<FixedScanVertex, 3>& t) {
    const DisplaceFormats& f = kDisplaceFormats;
    const unsigned sb = f.screen_bits, ub = f.unit_bits, hb = f.homog_bits;
    unsigned pos = 0;
    const auto put = [&](unsigned n, int64_t x) {
      sim::set_port_bits(sim_->tri_data_i, pos, n, static_cast<std::uint64_t>(x));
      pos += n;
    };
    for (const FixedScanVertex& v : t) {
      put(sb, v.sx);
      put(sb, v.sy);
      put(ub, v.z);
      if constexpr (kDisplaces) {
        for (const int64_t x : {v.q, v.u, v.v}) put(ub, x);
        for (const int64_t m : v.maximal) put(hb, m);
      }
    }
  }

  void take_point() {
    const unsigned hb = kDisplaceFormats.homog_bits;
    ScanPoint<std::array<int64_t, 4>> p{};
    for (unsigned c = 0; c < 4; ++c)
      p.point[c] = sim::sign_extend(sim::port_bits(sim_->pts_data_o, c * hb, hb), hb);
    p.role = static_cast<ScanRole>(sim::port_bits(sim_->pts_data_o, 4 * hb, kScanRoleBits));
    p.crossing = static_cast<std::int32_t>(sim::sign_extend(
        sim::port_bits(sim_->pts_data_o, 4 * hb + kScanRoleBits, kScanCrossingBits),
        kScanCrossingBits));
    stream_.points.push_back(p);
  }

  struct Request {
    std::uint64_t taps, ready_at;
  };
  dmvr::sim::Clocked<V>& sim_;
  ScanDriveOptions o_;
  dmvr::sim::Rng rng_;
  dmvr::sim::Watchdog watchdog_;
  FixedScanSettings settings_;
  std::deque<std::array<FixedScanVertex, 3>> waiting_;
  bool tri_valid_ = false, rsp_valid_ = false;
  std::uint32_t number_base_ = 0;
  std::deque<Request> memory_;
  FixedScanStream stream_;
  std::vector<Fragment> fragments_;
};

// Clocks the bench until its unit is done; returns the cycles.
template <class V>
std::uint64_t run_to_idle(ScanBench<V>& bench, dmvr::sim::Clocked<V>& sim) {
  const std::uint64_t start = sim.cycle();
  while (true) {
    bench.eval();
    const bool done = bench.idle();
    bench.tick();
    if (done) return sim.cycle() - start;
  }
}

// Runs `in` through the unit from reset.
template <class V>
ScanDriveResult drive_scan_unit(dmvr::sim::Clocked<V>& sim, const FixedScanInput& in,
                                const ScanDriveOptions& o = {}) {
  ScanBench<V> bench(sim, o, "dmvr_displace_scan");
  bench.frame(in.settings);
  sim.reset();
  bench.waiting().assign(in.triangles.begin(), in.triangles.end());
  const std::uint64_t cycles = run_to_idle(bench, sim);
  ScanDriveResult r = bench.counters();
  r.cycles = cycles;
  r.stream = bench.stream();
  return r;
}

// The two passes of a frame (docs/interfaces.md §12.7): the displacement pass and the second
// pass over its mesh (dmvr::fixed_second_pass).
struct TwoPassResult {
  ScanDriveResult first;   // its cycles until the displacement unit was done
  ScanDriveResult second;  // single: its stream and cycles; dual: the raster unit's counters
  std::vector<Fragment> fragments;  // dual: the raster unit's
  std::uint64_t cycles = 0;         // the frame's
  ScanStats counts;                 // of the second pass's input: dropped, saturated
};

// The single pipeline: the unit runs the first pass, then the second over the first's stream
// with its frame registers changed (no reset between: its point numbers go on, and the second
// stream's are given from 0).
template <class V>
TwoPassResult drive_single_pipeline(dmvr::sim::Clocked<V>& sim, const FixedScanInput& in,
                                    const ScanDriveOptions& o = {}) {
  TwoPassResult r;
  r.first = drive_scan_unit(sim, in, o);
  const FixedScanInput second =
      fixed_second_pass(r.first.stream, in.settings.width, in.settings.height, r.counts);
  ScanBench<V> bench(sim, o, "dmvr_displace_scan (second pass)");
  bench.frame(second.settings);
  bench.number_from(static_cast<std::uint32_t>(r.first.stream.points.size()));
  bench.waiting().assign(second.triangles.begin(), second.triangles.end());
  const std::uint64_t cycles = run_to_idle(bench, sim);
  r.second = bench.counters();
  r.second.cycles = cycles;
  r.second.stream = bench.stream();
  r.cycles = r.first.cycles + r.second.cycles;
  return r;
}

// The dual pipeline: the displacement unit `a` and the raster unit `b` (dmvr_displace_raster)
// on one clock; each triangle `a` sends goes, projected, into a queue of `queue_depth` before
// `b` (the projection itself is the host's, not timed), and `a` sends no triangle while the
// queue is full.
template <class V, class R>
TwoPassResult drive_dual_pipeline(dmvr::sim::Clocked<V>& a, dmvr::sim::Clocked<R>& b,
                                  const FixedScanInput& in, const ScanDriveOptions& o = {},
                                  std::size_t queue_depth = 16) {
  ScanBench<V> first(a, o, "dmvr_displace_scan");
  ScanDriveOptions ob = o;
  ob.seed = o.seed ^ 0x5bd1e995u;
  ScanBench<R> second(b, ob, "dmvr_displace_raster");
  first.frame(in.settings);
  second.frame(fixed_second_pass_settings(in.settings.width, in.settings.height));
  a.reset();
  b.reset();
  first.waiting().assign(in.triangles.begin(), in.triangles.end());
  TwoPassResult r;
  std::array<FixedScanVertex, 3> projected;
  std::size_t forwarded = 0;
  bool first_done = false;
  while (true) {
    first.eval(second.waiting().size() < queue_depth);
    second.eval();
    for (; forwarded < first.stream().triangles.size(); ++forwarded)
      if (fixed_second_pass_triangle(first.stream(), first.stream().triangles[forwarded],
                                     projected, r.counts))
        second.waiting().push_back(projected);
    if (!first_done && first.idle()) {
      first_done = true;
      r.first.cycles = r.cycles + 1;
    }
    const bool done = first_done && second.idle();
    first.tick();
    second.tick();
    ++r.cycles;
    if (done) break;
  }
  const std::uint64_t first_cycles = r.first.cycles;
  r.first = first.counters();
  r.first.cycles = first_cycles;
  r.first.stream = first.stream();
  r.second = second.counters();
  r.second.cycles = r.cycles;
  r.fragments = second.fragments();
  return r;
}

}  // namespace dmvr::displace
