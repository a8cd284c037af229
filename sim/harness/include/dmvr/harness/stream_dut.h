// Testing a unit with one stream in and one stream out against its model (CONVENTIONS.md
// "Tests": random source idles, random sink stalls, a scoreboard, every output compared):
//   StreamPorts, StreamDut<V>  a single-clock verilated unit behind a class-independent
//                   interface, so that one loop drives every parameter point of a test (one
//                   verilated class each). Ports as CONVENTIONS.md names them: clk_i, rst_i,
//                   in_valid_i, in_ready_o, in_data_i, out_valid_o, out_ready_i, out_data_o.
//                   Outputs beside the two streams (e.g. the sync FIFO's level_o): declare them
//                   in an interface derived from StreamPorts, pass it as `Ports`, and read them
//                   from `sim_` in a class derived from StreamDut<V, Ports>.
//   TrafficProfile  the source's idle and the sink's stall percentages
//   StreamTraffic   the beats, source, sink, scoreboard and watchdog around one dut, and a log of
//                   when each beat moved; a multi-clock test calls it at the edges of each side
//   run_clocked()   the whole loop for a StreamPorts dut and its cycle-level model: every output
//                   compared before every edge, every beat scoreboarded
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "dmvr/harness/failure.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/trace.h"
#include "dmvr/harness/watchdog.h"

namespace dmvr::sim {

// Sets in_valid_i and in_data_i. in_data_i is CData, SData, IData or QData depending on Width:
// the beat, already masked to Width by the caller, is narrowed to it.
template <class V>
void drive_in(V& dut, bool valid, std::uint64_t data) {
  dut.in_valid_i = valid;
  dut.in_data_i = static_cast<std::remove_reference_t<decltype(dut.in_data_i)>>(data);
}

class StreamPorts {
 public:
  virtual ~StreamPorts() = default;
  // Drive the inputs for this cycle and let combinational logic settle.
  virtual void drive(bool in_valid, std::uint64_t in_data, bool out_ready) = 0;
  virtual bool in_ready() = 0;
  virtual bool out_valid() = 0;
  virtual std::uint64_t out_data() = 0;
  virtual void tick() = 0;   // one clock (Clocked::tick)
  virtual void reset() = 0;  // rst_i for a few clocks (Clocked::reset)
  virtual std::uint64_t cycle() const = 0;
};

template <class V, class Ports = StreamPorts>
class StreamDut : public Ports {
 public:
  // `name` appears in failure messages and trace file names (DMVR_TRACE); `seed` picks the
  // random initial values.
  StreamDut(const std::string& name, std::uint64_t seed)
      : sim_(name, seed, TraceRequest::from_env(name)) {}
  void drive(bool in_valid, std::uint64_t in_data, bool out_ready) override {
    drive_in(sim_.dut(), in_valid, in_data);
    sim_->out_ready_i = out_ready;
    sim_.eval();
  }
  bool in_ready() override { return sim_->in_ready_o; }
  bool out_valid() override { return sim_->out_valid_o; }
  std::uint64_t out_data() override { return sim_->out_data_o; }
  void tick() override { sim_.tick(); }
  void reset() override { sim_.reset(); }
  std::uint64_t cycle() const override { return sim_.cycle(); }

 protected:
  Clocked<V> sim_;
};

// Factory for a test's table of parameter points: `Dut` behind its interface `Ports`.
template <class Dut, class Ports = StreamPorts>
std::unique_ptr<Ports> make_dut(const std::string& name, std::uint64_t seed) {
  return std::make_unique<Dut>(name, seed);
}

struct TrafficProfile {
  const char* name;
  unsigned idle_percent;   // source
  unsigned stall_percent;  // sink
};

// GoogleTest prints test parameters through PrintTo.
inline void PrintTo(const TrafficProfile& profile, std::ostream* os) { *os << profile.name; }

// What a run saw, for a test's own checks. "When" is the cycle of a single-clock unit, or the
// number of the edge of that side's clock.
struct StreamLog {
  std::vector<std::uint64_t> in_at;   // when each input beat moved
  std::vector<std::uint64_t> out_at;  // when each output beat moved
  std::uint64_t in_stalls = 0;        // input-side edges at which in_ready was low
  std::uint64_t max_inside = 0;       // most beats in and not yet out, after any edge
};

// Called once per cycle (or read-side edge) with its number; may hold the sink, e.g. for a
// deliberate long stall.
using SinkScript = std::function<void(std::uint64_t at, StreamSink& sink)>;

// Ready held low at [from, to).
inline SinkScript stall_sink(std::uint64_t from, std::uint64_t to) {
  return [=](std::uint64_t at, StreamSink& sink) { sink.hold(at >= from && at < to); };
}

class StreamTraffic {
 public:
  // `beats` random beats of `width` bits; `unit` names the dut in failure messages.
  StreamTraffic(std::string unit, std::uint64_t seed, unsigned width, const TrafficProfile& profile,
                unsigned beats, std::uint64_t watchdog_cycles)
      : unit_(std::move(unit)),
        rng_(seed),
        source_(rng_, profile.idle_percent),
        sink_(rng_, profile.stall_percent),
        scoreboard_(unit_),
        watchdog_(unit_, watchdog_cycles),
        beats_(beats) {
    for (unsigned i = 0; i < beats; ++i) {
      source_.push(rng_.bits(width));
    }
  }

  const std::string& unit() const { return unit_; }
  StreamSource& source() { return source_; }
  StreamSink& sink() { return sink_; }
  const StreamLog& log() const { return log_; }
  bool done() const { return scoreboard_.matched() >= beats_; }

  // An input-side edge; `in_ready` as the dut showed it before the edge.
  void in_edge(bool in_ready, std::uint64_t at) {
    const std::uint64_t data = source_.data();
    log_.in_stalls += in_ready ? 0 : 1;
    if (source_.edge(in_ready)) {
      scoreboard_.expect(data);
      log_.in_at.push_back(at);
      moved_ = true;
    }
  }

  // An output-side edge; `out_valid`, `out_data` as the dut showed them before the edge.
  void out_edge(bool out_valid, std::uint64_t out_data, std::uint64_t at, std::uint64_t cycle) {
    if (sink_.edge(out_valid)) {
      scoreboard_.observe(out_data, cycle);
      log_.out_at.push_back(at);
      moved_ = true;
    }
  }

  // After both sides of an edge (at the same instant, for two clocks).
  void end_edge(std::uint64_t cycle) {
    log_.max_inside =
        std::max<std::uint64_t>(log_.max_inside, log_.in_at.size() - log_.out_at.size());
    watchdog_.cycle(cycle, moved_);
    moved_ = false;
  }

  // Every beat went in and came out.
  void finish(std::uint64_t cycle) const {
    scoreboard_.finish(cycle);
    if (source_.pending() != 0) {
      fail(unit_, cycle, std::to_string(source_.pending()) + " beat(s) never went in");
    }
  }

 private:
  std::string unit_;
  Rng rng_;
  StreamSource source_;
  StreamSink sink_;
  Scoreboard<> scoreboard_;
  Watchdog watchdog_;
  unsigned beats_;
  bool moved_ = false;
  StreamLog log_;
};

// Resets the dut and the model, then sends the traffic through both side by side until every
// beat is out. Before every edge the dut's in_ready_o, out_valid_o and (while valid) out_data_o
// must equal the model's, and `each_cycle` checks whatever else the unit has (e.g. level_o);
// then 4 drained cycles, in which nothing more may come out. The model has the interface of
// StreamQueueModel: reset(), in_ready(), out_valid(), out_data(), edge(in_valid, in_data,
// out_ready).
template <class Model>
void run_clocked(StreamPorts& dut, Model& model, StreamTraffic& traffic,
                 const SinkScript& script = {}, const std::function<void()>& each_cycle = {}) {
  const auto compare = [&] {
    check_port(traffic.unit(), dut.cycle(), "in_ready_o", dut.in_ready(), model.in_ready());
    check_port(traffic.unit(), dut.cycle(), "out_valid_o", dut.out_valid(), model.out_valid());
    if (model.out_valid()) {
      check_port(traffic.unit(), dut.cycle(), "out_data_o", dut.out_data(), model.out_data());
    }
    if (each_cycle) {
      each_cycle();
    }
  };
  dut.drive(false, 0, false);
  dut.reset();
  model.reset();
  while (!traffic.done()) {
    if (script) {
      script(dut.cycle(), traffic.sink());
    }
    const bool in_valid = traffic.source().valid();
    const std::uint64_t in_data = traffic.source().data();
    const bool out_ready = traffic.sink().ready();
    dut.drive(in_valid, in_data, out_ready);
    compare();
    // The beats that move at this edge, from the dut's own handshake.
    traffic.in_edge(dut.in_ready(), dut.cycle());
    traffic.out_edge(dut.out_valid(), dut.out_data(), dut.cycle(), dut.cycle());
    traffic.end_edge(dut.cycle());
    model.edge(in_valid, in_data, out_ready);
    dut.tick();
  }
  for (int i = 0; i < 4; ++i) {
    dut.drive(false, 0, true);
    compare();
    check_port(traffic.unit(), dut.cycle(), "out_valid_o (drained)", dut.out_valid(), false);
    model.edge(false, 0, true);
    dut.tick();
  }
  traffic.finish(dut.cycle());
}

}  // namespace dmvr::sim
