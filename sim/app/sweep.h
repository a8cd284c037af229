// dmvr sweep (DESIGN §6, docs/interfaces.md §9): render a scene at every point of the cross
// product of the --set lists with the fixed, float and exact models and tabulate the errors
// between them (fixed-float: arithmetic, float-exact: the hardware's approximations,
// fixed-exact: both) with the counts and wall time of each model.
//   KEY is `config` (hdl/configs/NAME) or a dotted scene key path (`sampling.step`).
//   --csv is resumable: points already in it are skipped, new ones appended as they finish.
//   --markdown and --plot are written from every row of the CSV (or of this run without one).
// Every point is validated (scene keys by the scene parser, configurations by their loader)
// before anything is rendered or written.
#pragma once

#include <string>
#include <vector>

namespace dmvr {

struct SweepArgs {
  std::string scene;
  std::vector<std::string> sets;  // "KEY=V1,V2,..."
  std::string csv, plot, markdown;
};

int run_sweep(const SweepArgs& args);

}  // namespace dmvr
