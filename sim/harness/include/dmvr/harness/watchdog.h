// dmvr::sim::Watchdog: fails, naming the unit, when no beat has moved for `limit` cycles while
// work is outstanding, so a deadlock ends a test with a message instead of a ctest timeout.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "dmvr/harness/failure.h"

namespace dmvr::sim {

class Watchdog {
 public:
  Watchdog(std::string unit, std::uint64_t limit) : unit_(std::move(unit)), limit_(limit) {}

  // Once per cycle: `moved` = some beat moved on some interface at this edge, `busy` = the test
  // still waits for something (an idle test with nothing to send is not a hang). The count
  // starts at the first call.
  void cycle(std::uint64_t now, bool moved, bool busy = true) {
    if (moved || !busy || !started_) {
      last_ = now;
      started_ = true;
      return;
    }
    if (now - last_ >= limit_) {
      fail(unit_, now,
           "watchdog: no beat moved for " + std::to_string(now - last_) + " cycles (since cycle " +
               std::to_string(last_) + ")");
    }
  }

 private:
  std::string unit_;
  std::uint64_t limit_;
  std::uint64_t last_ = 0;
  bool started_ = false;
};

}  // namespace dmvr::sim
