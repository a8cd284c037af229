// Unit test: hdl/raycast/dmvr_rsqrt.sv against dmvr::rsqrt() (cpp_model/src/fixed/rsqrt.cpp),
// bit-exact on every q, with the host's SEED table (dmvr::make_rsqrt_seed) loaded through the
// write port. q: every bit length 1..QBits (random below the leading one), extremes (1, 2, 3,
// powers of two and four with their neighbours, all ones, q whose normalised m lies at the ends
// of its range [2^R, 2^(R+2)) and of the seed cells), with random en_i gaps and random bubbles
// (a side band whose valid bit is 0, carrying don't-care q including 0). Every valid side band
// that comes out is scoreboarded with the model's (y, k) and must leave exactly Latency enabled
// edges after it went in; while en_i is low, the outputs hold. Points: the default and narrow
// configurations at several QBits and side-band widths, and the Yosys xc7 netlist (default).
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/host_setup.h"
#include "dmvr/fixed/rsqrt.h"
#include "dmvr/formats.h"
#include "dmvr/formats_io.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"
#include "rsqrt_models.h"
#include "unit_test.h"

namespace {

using dmvr::Formats;
using dmvr::sim::check_port;
using dmvr::sim::Rng;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_rsqrt";

class RsqrtPorts {
 public:
  virtual ~RsqrtPorts() = default;
  virtual void drive(bool en, std::uint64_t q, std::uint64_t side) = 0;
  virtual void seed_write(bool we, std::uint64_t addr, std::uint64_t data) = 0;
  virtual std::uint64_t y() = 0;
  virtual std::uint64_t k() = 0;
  virtual std::uint64_t side() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class RsqrtDut final : public RsqrtPorts {
 public:
  RsqrtDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void drive(bool en, std::uint64_t q, std::uint64_t side) override {
    sim_->en_i = en;
    sim_->q_i = static_cast<std::remove_reference_t<decltype(sim_->q_i)>>(q);
    sim_->side_i = static_cast<std::remove_reference_t<decltype(sim_->side_i)>>(side);
    sim_.eval();
  }
  void seed_write(bool we, std::uint64_t addr, std::uint64_t data) override {
    sim_->seed_we_i = we;
    sim_->seed_addr_i = static_cast<std::remove_reference_t<decltype(sim_->seed_addr_i)>>(addr);
    sim_->seed_data_i = static_cast<std::remove_reference_t<decltype(sim_->seed_data_i)>>(data);
    sim_.eval();
  }
  std::uint64_t y() override { return sim_->y_o; }
  std::uint64_t k() override { return sim_->k_o; }
  std::uint64_t side() override { return sim_->side_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<RsqrtPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<RsqrtDut<V>>(name, seed);
}

struct Point {
  const char* name;
  const char* config;
  unsigned qbits;
  unsigned side;
  unsigned values;  // random q per run (the netlist simulates far more slowly)
  std::unique_ptr<RsqrtPorts> (*make)(const std::string& name, std::uint64_t seed);
  dmvr::Formats (*built)();
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_RSQRT_POINT(config, qbits, side, cls)                              \
  {"rtl_" #config "_q" #qbits, #config, qbits, side, 30000, &make<cls>, \
   &dmvr::sim::package_formats<cls##_dmvr_fixed_pkg>},
const std::vector<Point> kPoints = {
    DMVR_RSQRT_MODELS(DMVR_RSQRT_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_default_q64", "default", 64, 9, 4000, &make<Vdmvr_rsqrt_netlist>,
     &dmvr::sim::package_formats<Vdmvr_rsqrt_default_q64_dmvr_fixed_pkg>},
#endif
};
#undef DMVR_RSQRT_POINT

std::uint64_t mask(unsigned bits) {
  return bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
}

struct Result {
  std::int64_t y = 0;
  int k = 0;
  std::uint64_t side = 0;
  bool operator==(const Result&) const = default;
};

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{y " << r.y << ", k " << r.k << ", side 0x" << std::hex << r.side << "}";
  return os.str();
}

// q with bitlen(q) = len (1..qbits), random below the leading one.
std::uint64_t q_of_length(Rng& rng, unsigned len) {
  const std::uint64_t top = std::uint64_t{1} << (len - 1);
  return top | (rng.next() & (top - 1));
}

// The extreme values of q for this width and configuration.
std::vector<std::uint64_t> extreme_qs(const Point& p, const Formats& f) {
  std::vector<std::uint64_t> qs = {1, 2, 3, mask(p.qbits)};
  const auto add = [&](std::uint64_t q) {
    if (q != 0 && (q & ~mask(p.qbits)) == 0) qs.push_back(q);
  };
  for (unsigned j = 0; j < p.qbits; ++j) {
    const std::uint64_t pw = std::uint64_t{1} << j;
    add(pw);
    add(pw - 1);
    add(pw + 1);
    add(pw | (pw >> 1));                   // 1.5 · 2^j
    add(pw + (pw >> 1) + 1);
    add((pw << 1) - 1 > pw ? (pw << 1) - 1 : pw);  // all ones of length j + 1
  }
  // m at the edges of the seed cells: q = c · 2^(2k - R + R + 2 - S) for cell boundaries c.
  const int R = f.rsqrt_frac, S = f.rsqrt_seed_bits;
  for (int k = 0; 2 * k + 1 < static_cast<int>(p.qbits); ++k) {
    for (std::uint64_t c = std::uint64_t{1} << (S - 2); c <= (std::uint64_t{1} << S); ++c) {
      // m = c · 2^(R+2-S) corresponds to q = m · 4^k / 2^R.
      const int sh = 2 * k + R + 2 - S - R;
      if (sh < 0 || sh >= 63) continue;
      const std::uint64_t q = c << sh;
      if (q >> sh != c) continue;
      add(q);
      add(q - 1);
      add(q + 1);
    }
  }
  return qs;
}

// The test's view of the unit through one run: the seed table loaded through the write port
// (garbage written first, then the host's table, in a random order), then the q values with
// random enable gaps and bubbles; every valid result scoreboarded.
void run(RsqrtPorts& dut, const std::string& label, Rng& rng, const Point& p, const Formats& f,
         const std::vector<std::uint64_t>& qs, unsigned en_gap_percent,
         unsigned bubble_percent) {
  const std::vector<std::int64_t> seed = dmvr::make_rsqrt_seed(f);
  const unsigned latency = 3 + 3 * static_cast<unsigned>(f.newton_steps);
  const unsigned r = static_cast<unsigned>(f.rsqrt_frac);
  const unsigned valid_bit = 1, index_bits = p.side - 1;
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, 200);

  dut.seed_write(false, 0, 0);
  dut.drive(false, 0, 0);
  dut.reset();
  // Load: random garbage at random addresses, then the table in a random order, twice over
  // for some entries; writes are independent of en_i.
  for (unsigned i = 0; i < 64; ++i) {
    dut.seed_write(true, rng.below(static_cast<std::uint32_t>(seed.size())), rng.bits(r));
    dut.drive(rng.percent(50), rng.bits(p.qbits), 0);
    dut.tick();
  }
  std::vector<std::size_t> order(seed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  for (std::size_t j : order) {
    dut.seed_write(true, j, static_cast<std::uint64_t>(seed[j]));
    dut.drive(false, 0, 0);
    dut.tick();
  }
  dut.seed_write(false, 0, 0);

  watchdog.cycle(dut.cycle(), true);
  std::size_t next = 0, in_count = 0;
  std::uint64_t enabled_edges = 0;
  std::vector<std::uint64_t> in_edge;  // the enabled edge at which each valid value went in
  while (next < qs.size() || scoreboard.outstanding() > 0) {
    const bool en = !rng.percent(en_gap_percent);
    const bool bubble = next >= qs.size() || rng.percent(bubble_percent);
    std::uint64_t q = 0, side = 0;
    if (bubble) {
      q = rng.percent(20) ? 0 : rng.bits(p.qbits);
      side = rng.bits(p.side) & ~std::uint64_t{valid_bit};
    } else {
      q = qs[next];
      side = ((next & mask(index_bits)) << 1) | valid_bit;
    }
    dut.drive(en, q, side);
    bool moved = false;
    if (en) {
      // The result leaving at this edge (the output registers change after it).
      if (dut.side() & valid_bit) {
        const std::size_t out_index = scoreboard.matched();
        if (out_index < in_edge.size() && enabled_edges - in_edge[out_index] != latency) {
          dmvr::sim::fail(label, dut.cycle(),
                          "result " + std::to_string(out_index) + " left after " +
                              std::to_string(enabled_edges - in_edge[out_index]) +
                              " enabled edges, expected " + std::to_string(latency));
        }
        scoreboard.observe({static_cast<std::int64_t>(dut.y()), static_cast<int>(dut.k()),
                            dut.side()},
                           dut.cycle());
        moved = true;
      }
      if (!bubble) {
        const dmvr::RsqrtResult m = dmvr::rsqrt(q, f, seed);
        scoreboard.expect({m.y, m.k, side});
        in_edge.push_back(enabled_edges);
        ++next;
        ++in_count;
        moved = true;
      }
      ++enabled_edges;
    }
    watchdog.cycle(dut.cycle(), moved || !en);
    const std::uint64_t y = dut.y(), k = dut.k(), side_out = dut.side();
    dut.tick();
    if (!en) {  // the outputs hold at an edge without en_i
      dut.drive(false, 0, 0);
      check_port(label, dut.cycle(), "y_o (held)", dut.y(), y);
      check_port(label, dut.cycle(), "k_o (held)", dut.k(), k);
      check_port(label, dut.cycle(), "side_o (held)", dut.side(), side_out);
    }
  }
  scoreboard.finish(dut.cycle());
  EXPECT_EQ(in_count, qs.size());
}

class RsqrtPoint : public ::testing::TestWithParam<Point> {};

TEST_P(RsqrtPoint, BuiltWidthsEqualTheConfiguration) {
  const Point& point = GetParam();
  EXPECT_NO_THROW(dmvr::sim::require_formats(
      point.name, point.built(), dmvr::load_formats(dmvr::config_file(point.config))));
}

// Every bit length 1..QBits, many values each, with enable gaps and bubbles.
TEST_P(RsqrtPoint, RandomLengths) {
  const Point& point = GetParam();
  const Formats f = dmvr::load_formats(dmvr::config_file(point.config));
  Bench<RsqrtPorts> bench(kUnit, point);
  std::vector<std::uint64_t> qs;
  for (unsigned i = 0; i < point.values; ++i) {
    qs.push_back(q_of_length(bench.rng, 1 + bench.rng.below(point.qbits)));
  }
  run(*bench.dut, bench.label, bench.rng, point, f, qs, 30, 20);
}

// The extremes, with and without gaps.
TEST_P(RsqrtPoint, Extremes) {
  const Point& point = GetParam();
  const Formats f = dmvr::load_formats(dmvr::config_file(point.config));
  Bench<RsqrtPorts> bench(kUnit, point);
  const std::vector<std::uint64_t> qs = extreme_qs(point, f);
  run(*bench.dut, bench.label, bench.rng, point, f, qs, 0, 0);
  run(*bench.dut, bench.label, bench.rng, point, f, qs, 50, 30);
}

// q values the ray caster produces (q = d·d of random directions), at full rate.
TEST_P(RsqrtPoint, FullRate) {
  const Point& point = GetParam();
  const Formats f = dmvr::load_formats(dmvr::config_file(point.config));
  Bench<RsqrtPorts> bench(kUnit, point);
  std::vector<std::uint64_t> qs;
  for (unsigned i = 0; i < point.values / 4; ++i) {
    std::uint64_t q = 0;
    for (int a = 0; a < 3; ++a) {
      const std::uint64_t d = bench.rng.bits(static_cast<unsigned>(f.dir_frac) + 2);
      q += d * d;
    }
    q &= mask(point.qbits);
    qs.push_back(q == 0 ? 1 : q);
  }
  run(*bench.dut, bench.label, bench.rng, point, f, qs, 0, 0);
}

INSTANTIATE_TEST_SUITE_P(Sweep, RsqrtPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
