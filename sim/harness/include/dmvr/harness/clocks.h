// dmvr::sim::ClockScheduler: the instants at which several free-running clocks change, for
// models with more than one clock domain (e.g. PCI 33 MHz against the 100 MHz core). Periods and
// phases are integers in picoseconds; a clock is high for the first half of its period
// (period/2 rounded down) starting at its phase. Edges of different clocks that fall on the same
// picosecond are reported together, as one simultaneous event.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dmvr::sim {

class ClockScheduler {
 public:
  struct Event {
    std::uint64_t time_ps = 0;
    std::uint32_t rising = 0;   // bit i: clock i rises now
    std::uint32_t falling = 0;  // bit i: clock i falls now
    bool rises(unsigned clock) const { return (rising >> clock) & 1u; }
    bool falls(unsigned clock) const { return (falling >> clock) & 1u; }
  };

  // Returns the clock's index (its bit in Event masks).
  unsigned add(std::string name, std::uint64_t period_ps, std::uint64_t phase_ps = 0) {
    if (period_ps < 2) {
      throw std::invalid_argument("ClockScheduler: clock " + name + " period below 2 ps");
    }
    if (clocks_.size() >= 32) {
      throw std::invalid_argument("ClockScheduler: at most 32 clocks");
    }
    clocks_.push_back({std::move(name), period_ps, phase_ps, phase_ps, true, 0});
    return static_cast<unsigned>(clocks_.size() - 1);
  }

  // Advance to the next instant at which any clock changes.
  Event next() {
    std::uint64_t t = std::numeric_limits<std::uint64_t>::max();
    for (const Clock& c : clocks_) {
      t = std::min(t, c.next_ps);
    }
    Event e;
    e.time_ps = t;
    for (std::size_t i = 0; i < clocks_.size(); ++i) {
      Clock& c = clocks_[i];
      if (c.next_ps != t) {
        continue;
      }
      if (c.next_is_rise) {
        e.rising |= 1u << i;
        ++c.rises;
        c.next_ps += c.period_ps / 2;
      } else {
        e.falling |= 1u << i;
        c.next_ps += c.period_ps - c.period_ps / 2;
      }
      c.next_is_rise = !c.next_is_rise;
    }
    now_ = t;
    return e;
  }

  std::uint64_t now_ps() const { return now_; }
  // Rising edges of clock `clock` so far.
  std::uint64_t rises(unsigned clock) const { return clocks_.at(clock).rises; }
  const std::string& name(unsigned clock) const { return clocks_.at(clock).name; }

 private:
  struct Clock {
    std::string name;
    std::uint64_t period_ps;
    std::uint64_t phase_ps;
    std::uint64_t next_ps;
    bool next_is_rise;
    std::uint64_t rises;
  };
  std::vector<Clock> clocks_;
  std::uint64_t now_ = 0;
};

}  // namespace dmvr::sim
