// dmvr::sim::Simulation<Model>: one verilated model in its own VerilatedContext, seeded so that
// --x-initial unique / --x-assign unique give random but repeatable values (reliance on unreset
// state shows as a seed-dependent failure), RTL assertion failures turned into
// dmvr::sim::Failure, and optional FST tracing limited to a window of cycles.
// dmvr::sim::Clocked<Model>: the same for a model with one clock `clk_i` and a synchronous
// reset `rst_i`: tick() is one clock, 10 time units (rising edge at 10*c + 5, so inputs driven
// between ticks appear in the trace at 10*c, half a clock before the edge that samples them).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include <verilated.h>

#include "dmvr/harness/failure.h"
#include "dmvr/harness/trace.h"

namespace dmvr::sim {

// Verilator takes a non-zero int seed (0 means "pick one").
inline int verilator_seed(std::uint64_t seed) {
  return static_cast<int>((seed ^ (seed >> 31)) % 2147483646u) + 1;
}

template <class Model>
class Simulation {
 public:
  // `name` is used in failure messages and trace file names; `time_resolution` is the trace's
  // unit ("1ns": a 100 MHz clock is 10 units; multi-clock tests use "1ps").
  Simulation(std::string name, std::uint64_t seed,
             TraceRequest trace = TraceRequest::from_env(std::string()),
             const char* time_resolution = "1ns")
      : name_(std::move(name)), trace_(std::move(trace)), context_(new VerilatedContext) {
    context_->randReset(2);
    context_->randSeed(verilator_seed(seed));
    context_->fatalOnError(false);  // assertion failures: checked after each eval, thrown
    if (trace_.enabled()) {
      if constexpr (Traceable<Model>) {
        context_->traceEverOn(true);
      } else {
        throw Failure(name_ + ": trace " + trace_.file +
                      " requested, but this model was verilated without tracing "
                      "(dmvr_verilate(... TRACE))");
      }
    }
    Verilated::threadContextp(context_.get());
    model_ = std::make_unique<Model>(context_.get(), "TOP");
    if constexpr (Traceable<Model>) {
      if (trace_.enabled()) {
        fst_ = std::make_unique<VerilatedFstC>();
        model_->trace(fst_.get(), 99);
        fst_->set_time_unit(time_resolution);
        fst_->set_time_resolution(time_resolution);
      }
    }
  }

  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  virtual ~Simulation() {
    Verilated::threadContextp(context_.get());  // the model's destructor uses it
    if constexpr (Traceable<Model>) {
      if (fst_) {
        fst_->close();
      }
    }
    model_->final();
    model_.reset();
    Verilated::threadContextp(nullptr);
  }

  Model& dut() { return *model_; }
  const Model& dut() const { return *model_; }
  Model* operator->() { return model_.get(); }
  const std::string& name() const { return name_; }
  VerilatedContext& context() { return *context_; }

  // Reference cycle number, used in messages and for the trace window.
  std::uint64_t cycle() const { return cycle_; }
  void set_cycle(std::uint64_t cycle) { cycle_ = cycle; }

  // Evaluate after changing inputs; throws if an RTL assertion failed.
  void eval() {
    // Verilator's runtime (random values, assertion reports) goes through the thread's
    // context; several simulations may be alive in one thread.
    Verilated::threadContextp(context_.get());
    model_->eval();
    if (context_->gotError()) {
      fail(name_, cycle_, "RTL assertion or $error (Verilator's message is above)");
    }
  }

  // Write the trace at `time` (trace units) if the current cycle is inside the window.
  void dump(std::uint64_t time) {
    if constexpr (Traceable<Model>) {
      if (!fst_) {
        return;
      }
      if (trace_.covers(cycle_)) {
        if (!fst_->isOpen()) {
          fst_->open(trace_.file.c_str());
        }
        fst_->dump(time);
      } else if (fst_->isOpen() && cycle_ >= trace_.end) {
        fst_->close();
      }
    } else {
      (void)time;
    }
  }

 protected:
  std::uint64_t cycle_ = 0;

 private:
  std::string name_;
  TraceRequest trace_;
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Model> model_;
  std::conditional_t<Traceable<Model>, std::unique_ptr<VerilatedFstC>, std::nullptr_t> fst_{};
};

template <class Model>
class Clocked : public Simulation<Model> {
 public:
  using Simulation<Model>::Simulation;

  // One clock. Inputs set before the call are sampled at its rising edge.
  void tick() {
    this->eval();
    rising_edge();
  }

  // The same when eval() ran after the last input change (saves an evaluation per cycle).
  // The falling edge is evaluated with the next cycle's inputs: no logic runs on it.
  void rising_edge() {
    Model& m = this->dut();
    this->dump(10 * this->cycle_);
    m.clk_i = 1;
    this->eval();
    this->dump(10 * this->cycle_ + 5);
    m.clk_i = 0;
    ++this->cycle_;
  }

  // rst_i high for `cycles` rising edges; inputs are left as the caller set them.
  void reset(unsigned cycles = 4) {
    this->dut().rst_i = 1;
    for (unsigned i = 0; i < cycles; ++i) {
      tick();
    }
    this->dut().rst_i = 0;
  }
};

}  // namespace dmvr::sim
