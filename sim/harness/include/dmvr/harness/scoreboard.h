// dmvr::sim::Scoreboard: in-order comparison of a unit's output beats with expected beats,
// independent of latency. expect() when a beat is predicted (usually: the model's result for a
// beat that went in), observe() when the dut delivers one; a mismatch, an extra beat (dropped or
// duplicated beat upstream) or, at finish(), a missing beat throws dmvr::sim::Failure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include "dmvr/harness/failure.h"

namespace dmvr::sim {

template <class T = std::uint64_t>
class Scoreboard {
 public:
  using Format = std::function<std::string(const T&)>;

  explicit Scoreboard(std::string unit, Format format = default_format)
      : unit_(std::move(unit)), format_(std::move(format)) {}

  void expect(const T& beat) { expected_.push_back(beat); }

  void observe(const T& beat, std::uint64_t cycle) {
    if (expected_.empty()) {
      fail(unit_, cycle,
           "output beat " + std::to_string(matched_) + " = " + format_(beat) +
               " was not expected (duplicated or invented beat)");
    }
    if (!(beat == expected_.front())) {
      fail(unit_, cycle,
           "output beat " + std::to_string(matched_) + " = " + format_(beat) + ", expected " +
               format_(expected_.front()) + " (" + std::to_string(expected_.size()) +
               " outstanding; lost, reordered or corrupted beat)");
    }
    expected_.pop_front();
    ++matched_;
  }

  // At the end of a test: every expected beat must have come out.
  void finish(std::uint64_t cycle) const {
    if (!expected_.empty()) {
      fail(unit_, cycle,
           std::to_string(expected_.size()) + " expected beat(s) never came out; next is " +
               format_(expected_.front()) + " after " + std::to_string(matched_) + " matched");
    }
  }

  std::size_t matched() const { return matched_; }
  std::size_t outstanding() const { return expected_.size(); }

 private:
  static std::string default_format(const T& beat) {
    if constexpr (std::is_integral_v<T>) {
      return hex(static_cast<std::uint64_t>(beat));
    } else {
      std::ostringstream os;
      os << beat;
      return os.str();
    }
  }

  std::string unit_;
  Format format_;
  std::deque<T> expected_;
  std::size_t matched_ = 0;
};

}  // namespace dmvr::sim
