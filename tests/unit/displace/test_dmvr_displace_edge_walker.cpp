// Unit test: hdl/displace/dmvr_displace_edge_walker.sv against dmvr::fixed_edge_ends() and
// dmvr::fixed_edge_walk() (cpp_model/include/dmvr/fixed/scan_displace.h), bit-exact: every
// crossing beat (the job, the row or column) and the end beat through a scoreboard, and the
// ordered ends a_o, b_o whenever a crossing goes out; with random load idles and sink stalls.
// Edges of every kind: random and steep, flat, horizontal (on a row centre and not), vertical,
// through pixel centres, a point, within a pixel, off the image on each side and at the guard
// band; both orders of the ends; u either side of a wrap; images from 1x1 to the largest. Also
// on the Yosys xc7 netlist.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "Vdmvr_displace_edge_walker.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_displace_edge_walker_netlist.h"
#endif
#include "dmvr/fixed/displace_formats.h"
#include "dmvr/fixed/scan_displace.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"
#include "scan_beats.h"
#include "unit_test.h"
#include "wide_bits.h"

namespace {

using dmvr::FixedEdgeCrossing;
using dmvr::FixedSample;
using dmvr::kDisplaceFormats;
using dmvr::sim::Rng;
using dmvr::unit::Bench;
using dmvr::unit::Bits;
using dmvr::unit::kSampleBits;
using dmvr::unit::kUnitOne;
using dmvr::unit::pick;

constexpr const char* kUnit = "dmvr_displace_edge_walker";
constexpr unsigned SB = kDisplaceFormats.screen_bits;
constexpr unsigned ON = 2 * SB + 1;
constexpr unsigned kIndexBits = 13;
constexpr unsigned kOutWidth = 5 * SB + ON + 1 + kIndexBits + 2;

struct Beat {
  bool end = false;
  dmvr::FixedPointJob job;
  int index = 0;
  bool column = false;
  bool operator==(const Beat& o) const {
    if (end || o.end) return end == o.end;
    const auto fields = [](const Beat& b) {
      const dmvr::FixedPointJob& j = b.job;
      return std::tuple(j.t_num, j.t_den, j.x, j.y, j.offset_num, j.offset_den, j.offset_on_y,
                        b.index, b.column);
    };
    return fields(*this) == fields(o);
  }
};

std::string format(const Beat& b) {
  if (b.end) return "{end}";
  std::ostringstream os;
  const dmvr::FixedPointJob& j = b.job;
  os << "{" << (b.column ? "column " : "row ") << b.index << ", t " << j.t_num << "/" << j.t_den
     << ", x " << j.x << ", y " << j.y << ", offset " << j.offset_num << "/" << j.offset_den
     << (j.offset_on_y ? " on y" : " on x") << "}";
  return os.str();
}

Beat decode(const Bits& bits) {
  unsigned pos = 0;
  const auto get = [&](unsigned n, bool is_signed) {
    const std::uint64_t v = bits.get(pos, n);
    pos += n;
    return is_signed ? dmvr::unit::sext(v, n) : static_cast<int64_t>(v);
  };
  Beat b;
  b.job.t_num = get(SB, false), b.job.t_den = get(SB, false), b.job.x = get(SB, true);
  b.job.y = get(SB, true), b.job.offset_num = get(ON, true), b.job.offset_den = get(SB, false);
  b.job.offset_on_y = get(1, false), b.index = static_cast<int>(get(kIndexBits, false));
  b.column = get(1, false), b.end = get(1, false);
  return b;
}

std::string describe(const FixedSample& s) {
  std::ostringstream os;
  os << "{sx " << s.sx << ", sy " << s.sy << ", z " << s.z << ", q " << s.q << ", uq " << s.uq
     << ", vq " << s.vq << ", u " << s.u << ", v " << s.v << ", H of Q (" << s.maximal[0] << " "
     << s.maximal[1] << " " << s.maximal[2] << " " << s.maximal[3] << ")}";
  return os.str();
}

// An edge's ends, one of the kinds in the header.
std::pair<FixedSample, FixedSample> random_edge(Rng& rng, int width, int height) {
  const int64_t reach = rng.percent(70) ? int64_t{std::max(width, height) + 4} << 8
                                        : int64_t{1} << (SB - 1);
  FixedSample a = dmvr::unit::random_sample(rng, reach), b = dmvr::unit::random_sample(rng, reach);
  const auto near = [&](int64_t v, int64_t r) { return v + pick(rng, -r, r); };
  switch (rng.below(9)) {
    case 0: b.sx = near(a.sx, 8 * 256), b.sy = near(a.sy, 256); break;      // flat
    case 1: b.sy = a.sy; break;                                              // horizontal
    case 2: a.sy = (a.sy & ~int64_t{255}) | 128, b.sy = a.sy; break;         // on a row
    case 3: b.sx = a.sx; break;                                              // vertical
    case 4: a.sx = (a.sx & ~int64_t{255}) | 128, a.sy = (a.sy & ~int64_t{255}) | 128;
            b.sx = a.sx + 256 * pick(rng, -9, 9), b.sy = a.sy + 256 * pick(rng, -9, 9);
            break;                                                           // centre to centre
    case 5: b.sx = a.sx, b.sy = a.sy; break;                                 // a point
    case 6: b.sx = near(a.sx, 200), b.sy = near(a.sy, 200); break;           // within a pixel
    default: break;                                                          // anywhere
  }
  const int64_t screen = int64_t{1} << (SB - 1);
  for (FixedSample* s : {&a, &b}) {
    s->sx = std::clamp(s->sx, -screen, screen - 1);
    s->sy = std::clamp(s->sy, -screen, screen - 1);
  }
  if (rng.percent(30))  // half a period apart, give or take two units
    b.u = a.u + pick(rng, kUnitOne / 2 - 2, kUnitOne / 2 + 2) * (rng.percent(50) ? 1 : -1);
  return {a, b};
}

template <class V>
void walk_edges(const char* point_name, const dmvr::sim::TrafficProfile& traffic,
                unsigned edges_per_frame) {
  struct Point {
    const char* name;
    std::unique_ptr<dmvr::sim::Clocked<V>> (*make)(const std::string&, std::uint64_t);
  };
  const Point point{point_name, [](const std::string& name, std::uint64_t seed) {
                      return std::make_unique<dmvr::sim::Clocked<V>>(
                          name, seed, dmvr::sim::TraceRequest::from_env(name));
                    }};
  Bench<dmvr::sim::Clocked<V>> bench(kUnit, point, traffic.name);
  Rng& rng = bench.rng;
  auto& sim = *bench.dut;
  for (unsigned frame = 0; frame < 6; ++frame) {
    const int width = frame == 0 ? 1 : frame == 1 ? kDisplaceFormats.max_side
                                                  : 1 + static_cast<int>(rng.below(300));
    const int height = frame == 0 ? 1 : frame == 1 ? kDisplaceFormats.max_side
                                                   : 1 + static_cast<int>(rng.below(300));
    const bool perspective = rng.percent(50), wrap = rng.percent(50);
    sim->perspective_i = perspective;
    sim->wrap_u_i = wrap;
    sim->width_i = static_cast<unsigned>(width);
    sim->height_i = static_cast<unsigned>(height);
    sim->load_valid_i = 0;
    sim->out_ready_i = 0;
    sim.reset();
    const std::string label = bench.label + " " + std::to_string(width) + "x" +
                              std::to_string(height);
    dmvr::sim::Scoreboard<Beat> beats(label, format);
    // A culled column crossing costs a cycle with nothing out: up to a row of the image.
    dmvr::sim::Watchdog watchdog(label, 100 + width);
    std::vector<std::pair<FixedSample, FixedSample>> edges, ordered;
    for (unsigned k = 0; k < edges_per_frame; ++k)
      edges.push_back(random_edge(rng, width, height));
    std::size_t next = 0, walking = 0;  // edges loaded, the edge whose crossings go out
    bool load_valid = false;
    std::uint64_t crossings = 0;
    while (next < edges.size() || beats.outstanding() > 0) {
      if (!load_valid && next < edges.size()) load_valid = !rng.percent(traffic.idle_percent);
      const bool out_ready = !rng.percent(traffic.stall_percent);
      sim->load_valid_i = load_valid;
      if (load_valid) {
        Bits in(2 * kSampleBits);
        dmvr::unit::put_sample(in, 0, edges[next].first);
        dmvr::unit::put_sample(in, kSampleBits, edges[next].second);
        dmvr::unit::to_port(sim->load_data_i, in);
      }
      sim->out_ready_i = out_ready;
      sim.eval();
      bool moved = false;
      if (load_valid && sim->load_ready_o) {
        auto [a, b] = edges[next];
        dmvr::fixed_edge_ends(a, b, perspective, wrap);
        ordered.push_back({a, b});
        for (const FixedEdgeCrossing& c : dmvr::fixed_edge_walk(a, b, width, height)) {
          beats.expect({false, c.job, c.row >= 0 ? c.row : c.column, c.row < 0});
          ++crossings;
        }
        Beat end_of_edge;
        end_of_edge.end = true;
        beats.expect(end_of_edge);
        ++next;
        load_valid = false;
        moved = true;
      }
      if (sim->out_valid_o && out_ready) {
        const Beat beat = decode(dmvr::unit::from_port(sim->out_data_o, kOutWidth));
        if (!beat.end) {
          const auto end = [](const auto& port) {
            return dmvr::unit::get_sample(dmvr::unit::from_port(port, kSampleBits), 0);
          };
          const FixedSample a = end(sim->a_o), b = end(sim->b_o);
          const auto& [model_a, model_b] = ordered.at(walking);
          if (!dmvr::unit::same_sample(a, model_a) || !dmvr::unit::same_sample(b, model_b))
            dmvr::sim::fail(label, sim.cycle(),
                            "edge " + std::to_string(walking) + ": the ordered ends are " +
                                describe(a) + " and " + describe(b) + ", the model's " +
                                describe(model_a) + " and " + describe(model_b));
        }
        walking += beat.end;
        beats.observe(beat, sim.cycle());
        moved = true;
      }
      watchdog.cycle(sim.cycle(), moved);
      sim.rising_edge();
    }
    beats.finish(sim.cycle());
    if (width > 8 && height > 8) {
      EXPECT_GT(crossings, edges_per_frame) << "the edges should cross the grid";
    }
  }
}

class EdgeWalker : public ::testing::TestWithParam<dmvr::sim::TrafficProfile> {};

TEST_P(EdgeWalker, MatchesModel) {
  walk_edges<Vdmvr_displace_edge_walker>("rtl", GetParam(), 300);
}

#ifdef DMVR_NETLIST
// The Yosys xc7 netlist, fewer edges (it simulates more slowly).
TEST_P(EdgeWalker, NetlistMatchesModel) {
  walk_edges<Vdmvr_displace_edge_walker_netlist>("netlist_xc7", GetParam(), 60);
}
#endif

INSTANTIATE_TEST_SUITE_P(Traffic, EdgeWalker, ::testing::ValuesIn(dmvr::unit::kTrafficProfiles),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
