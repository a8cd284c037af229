// Run-time FST tracing for verilated models (see Simulation in simulation.h).
// A model can trace only if it was verilated with tracing (dmvr_verilate(... TRACE)); asking an
// untraced model for a trace fails with a message saying so.
//
// Environment (read by TraceRequest::from_env):
//   DMVR_TRACE=file.fst   trace to file.fst; "%n" in the name becomes the simulation's name
//                         (e.g. the GoogleTest name), so several tests can trace in one run
//   DMVR_TRACE_START=N    first cycle written (default 0)
//   DMVR_TRACE_END=M      first cycle not written (default: run to the end)
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include <verilated_fst_c.h>

namespace dmvr::sim {

struct TraceRequest {
  std::string file;  // empty: no trace
  std::uint64_t start = 0;
  std::uint64_t end = std::numeric_limits<std::uint64_t>::max();

  bool enabled() const { return !file.empty(); }
  bool covers(std::uint64_t cycle) const { return cycle >= start && cycle < end; }

  // From DMVR_TRACE / DMVR_TRACE_START / DMVR_TRACE_END; `name` replaces "%n" in the file name
  // (characters other than [A-Za-z0-9_.-] become '_').
  static TraceRequest from_env(const std::string& name);
};

// True when the model was verilated with --trace-fst.
template <class Model>
concept Traceable = requires(Model& model, VerilatedFstC* fst) { model.trace(fst, 99); };

}  // namespace dmvr::sim
