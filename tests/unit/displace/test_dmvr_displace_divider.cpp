// Unit test: hdl/displace/dmvr_displace_divider.sv against dmvr::divide_restoring()
// (cpp_model/include/dmvr/fixed/int_div.h), bit-exact: quotient and remainder whenever the
// quotient fits, and the overflow flag always (the quotient is don't care when it is set).
// Dividends are built from a random quotient and remainder of random bit lengths (so small and
// large values are both common), plus raw random ones that overflow, divisors of every bit
// length and 0, and the extremes; with random en_i gaps and bubbles (a side band whose valid
// bit is 0). Every valid result is scoreboarded and must leave exactly QuotBits enabled edges
// after it went in; while en_i is low, the outputs hold. The small point runs every dividend
// and divisor. Points: the unit's two divider shapes, the small and the widest, the netlist.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/int_div.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"
#include "divider_models.h"
#include "unit_test.h"

namespace {

using dmvr::sim::check_port;
using dmvr::sim::Rng;
using dmvr::unit::Bench;
using dmvr::unit::ParamName;

constexpr const char* kUnit = "dmvr_displace_divider";

class DividerPorts {
 public:
  virtual ~DividerPorts() = default;
  virtual void drive(bool en, std::uint64_t dividend, std::uint64_t divisor,
                     std::uint64_t side) = 0;
  virtual std::uint64_t quotient() = 0;
  virtual std::uint64_t remainder() = 0;
  virtual bool overflow() = 0;
  virtual std::uint64_t side() = 0;
  virtual void tick() = 0;
  virtual void reset() = 0;
  virtual std::uint64_t cycle() const = 0;
};

template <class V>
class DividerDut final : public DividerPorts {
 public:
  DividerDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, dmvr::sim::TraceRequest::from_env(name)) {}
  void drive(bool en, std::uint64_t dividend, std::uint64_t divisor,
             std::uint64_t side) override {
    sim_->en_i = en;
    sim_->dividend_i = static_cast<std::remove_reference_t<decltype(sim_->dividend_i)>>(dividend);
    sim_->divisor_i = static_cast<std::remove_reference_t<decltype(sim_->divisor_i)>>(divisor);
    sim_->side_i = static_cast<std::remove_reference_t<decltype(sim_->side_i)>>(side);
    sim_.eval();
  }
  std::uint64_t quotient() override { return sim_->quotient_o; }
  std::uint64_t remainder() override { return sim_->remainder_o; }
  bool overflow() override { return sim_->overflow_o; }
  std::uint64_t side() override { return sim_->side_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 private:
  dmvr::sim::Clocked<V> sim_;
};

template <class V>
std::unique_ptr<DividerPorts> make(const std::string& name, std::uint64_t seed) {
  return std::make_unique<DividerDut<V>>(name, seed);
}

struct Point {
  const char* name;
  unsigned dividend_bits, divisor_bits, quot_bits, side;
  unsigned values;  // random divisions per run (the netlist simulates far more slowly)
  std::unique_ptr<DividerPorts> (*make)(const std::string& name, std::uint64_t seed);
};

void PrintTo(const Point& point, std::ostream* os) { *os << point.name; }

#define DMVR_DIVIDER_POINT(name, dividend, divisor, quot, side, cls) \
  {"rtl_" #name, dividend, divisor, quot, side, 20000, &make<cls>},
const std::vector<Point> kPoints = {
    DMVR_DIVIDER_MODELS(DMVR_DIVIDER_POINT)
#ifdef DMVR_NETLIST
    {"netlist_xc7_t", 51, 27, 25, 9, 3000, &make<Vdmvr_displace_divider_netlist>},
#endif
};
#undef DMVR_DIVIDER_POINT

std::uint64_t mask(unsigned bits) {
  return bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
}

struct Division {
  std::uint64_t dividend, divisor;
};

struct Result {
  std::uint64_t quotient = 0, remainder = 0;
  bool overflow = false;
  std::uint64_t side = 0;
  bool operator==(const Result&) const = default;
};

std::string format(const Result& r) {
  std::ostringstream os;
  os << "{quotient " << r.quotient << ", remainder " << r.remainder << ", overflow "
     << r.overflow << ", side 0x" << std::hex << r.side << "}";
  return os.str();
}

// The model's result; quotient and remainder are don't care (0 here) on overflow.
Result model(const Point& p, const Division& d, std::uint64_t side) {
  if (d.divisor == 0 || (d.dividend >> p.quot_bits) >= d.divisor) return {0, 0, true, side};
  const dmvr::UnsignedQuotient q =
      dmvr::divide_restoring(d.dividend, d.divisor, static_cast<int>(p.quot_bits));
  return {q.quotient, q.remainder, false, side};
}

// A value of random bit length 0..bits.
std::uint64_t of_random_length(Rng& rng, unsigned bits) {
  const unsigned len = rng.below(bits + 1);
  return len == 0 ? 0 : rng.bits(len);
}

// Mostly quotients that fit (quotient·divisor + remainder), some raw dividends.
Division random_division(Rng& rng, const Point& p) {
  std::uint64_t divisor = of_random_length(rng, p.divisor_bits);
  if (divisor == 0 && !rng.percent(5)) divisor = 1;
  if (rng.percent(15) || divisor == 0) return {rng.bits(p.dividend_bits), divisor};
  const std::uint64_t quotient = of_random_length(rng, p.quot_bits);
  const std::uint64_t remainder = rng.next() % divisor;
  const unsigned __int128 dividend =
      static_cast<unsigned __int128>(quotient) * divisor + remainder;
  if (dividend > mask(p.dividend_bits)) return {rng.bits(p.dividend_bits), divisor};
  return {static_cast<std::uint64_t>(dividend), divisor};
}

std::vector<Division> extremes(const Point& p) {
  const std::uint64_t dmax = mask(p.divisor_bits), nmax = mask(p.dividend_bits);
  std::vector<Division> out;
  for (const std::uint64_t d : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{2}, dmax,
                                dmax - 1, (dmax >> 1) + 1})
    for (const std::uint64_t n : {std::uint64_t{0}, std::uint64_t{1}, nmax, nmax - 1,
                                  d << p.quot_bits, (d << p.quot_bits) - 1,
                                  (d << p.quot_bits) + 1})
      out.push_back({n & nmax, d});
  return out;
}

void run(DividerPorts& dut, const std::string& label, Rng& rng, const Point& p,
         const std::vector<Division>& divisions, unsigned en_gap_percent,
         unsigned bubble_percent) {
  const unsigned valid_bit = 1, index_bits = p.side - 1;
  dmvr::sim::Scoreboard<Result> scoreboard(label, format);
  dmvr::sim::Watchdog watchdog(label, 200);
  dut.drive(false, 0, 0, 0);
  dut.reset();
  watchdog.cycle(dut.cycle(), true);
  std::size_t next = 0;
  std::uint64_t enabled_edges = 0;
  std::vector<std::uint64_t> in_edge;
  while (next < divisions.size() || scoreboard.outstanding() > 0) {
    const bool en = !rng.percent(en_gap_percent);
    const bool bubble = next >= divisions.size() || rng.percent(bubble_percent);
    Division d{rng.bits(p.dividend_bits), rng.bits(p.divisor_bits)};
    std::uint64_t side = rng.bits(p.side) & ~std::uint64_t{valid_bit};
    if (!bubble) {
      d = divisions[next];
      side = ((next & mask(index_bits)) << 1) | valid_bit;
    }
    dut.drive(en, d.dividend, d.divisor, side);
    bool moved = false;
    if (en) {
      if (dut.side() & valid_bit) {
        const std::size_t out_index = scoreboard.matched();
        if (out_index < in_edge.size() && enabled_edges - in_edge[out_index] != p.quot_bits)
          dmvr::sim::fail(label, dut.cycle(),
                          "result " + std::to_string(out_index) + " left after " +
                              std::to_string(enabled_edges - in_edge[out_index]) +
                              " enabled edges, expected " + std::to_string(p.quot_bits));
        Result r{dut.quotient(), dut.remainder(), dut.overflow(), dut.side()};
        if (r.overflow) r.quotient = r.remainder = 0;
        scoreboard.observe(r, dut.cycle());
        moved = true;
      }
      if (!bubble) {
        scoreboard.expect(model(p, d, side));
        in_edge.push_back(enabled_edges);
        ++next;
        moved = true;
      }
      ++enabled_edges;
    }
    watchdog.cycle(dut.cycle(), moved || !en);
    const std::uint64_t quotient = dut.quotient(), remainder = dut.remainder(),
                        side_out = dut.side();
    dut.tick();
    if (!en) {  // the outputs hold at an edge without en_i
      dut.drive(false, 0, 0, 0);
      check_port(label, dut.cycle(), "quotient_o (held)", dut.quotient(), quotient);
      check_port(label, dut.cycle(), "remainder_o (held)", dut.remainder(), remainder);
      check_port(label, dut.cycle(), "side_o (held)", dut.side(), side_out);
    }
  }
  scoreboard.finish(dut.cycle());
}

class DividerPoint : public ::testing::TestWithParam<Point> {};

TEST_P(DividerPoint, RandomDivisions) {
  const Point& point = GetParam();
  Bench<DividerPorts> bench(kUnit, point);
  std::vector<Division> divisions;
  for (unsigned i = 0; i < point.values; ++i)
    divisions.push_back(random_division(bench.rng, point));
  run(*bench.dut, bench.label, bench.rng, point, divisions, 30, 20);
}

// The extremes at full rate and with gaps; every division of the small point.
TEST_P(DividerPoint, Extremes) {
  const Point& point = GetParam();
  Bench<DividerPorts> bench(kUnit, point);
  std::vector<Division> divisions = extremes(point);
  if (point.dividend_bits + point.divisor_bits <= 12)
    for (std::uint64_t n = 0; n <= mask(point.dividend_bits); ++n)
      for (std::uint64_t d = 0; d <= mask(point.divisor_bits); ++d) divisions.push_back({n, d});
  run(*bench.dut, bench.label, bench.rng, point, divisions, 0, 0);
  run(*bench.dut, bench.label, bench.rng, point, divisions, 50, 30);
}

INSTANTIATE_TEST_SUITE_P(Points, DividerPoint, ::testing::ValuesIn(kPoints), ParamName());

}  // namespace
