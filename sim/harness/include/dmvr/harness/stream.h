// Random stream drivers that obey the valid/ready contract (CONVENTIONS.md):
//   StreamSource presents queued beats with random idle cycles; once valid is up it holds valid
//                and data until the beat moves, and valid never looks at ready.
//   StreamSink   raises ready with random stalls.
// Use per clock: drive dut inputs from valid()/data() and ready(), evaluate, then at the edge
// call edge(...) with what the dut showed before the edge.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "dmvr/harness/random.h"

namespace dmvr::sim {

class StreamSource {
 public:
  // idle_percent: chance that the source shows no beat in a cycle where it could start one.
  StreamSource(Rng& rng, unsigned idle_percent) : rng_(rng), idle_percent_(idle_percent) {
    choose();
  }

  void push(std::uint64_t beat) {
    queue_.push_back(beat);
    if (!valid_) {
      choose();
    }
  }

  bool valid() const { return valid_; }
  std::uint64_t data() const { return valid_ ? queue_.front() : 0; }
  std::size_t pending() const { return queue_.size(); }

  // The clock edge; `ready` is the dut's ready before the edge. Returns whether a beat moved.
  bool edge(bool ready) {
    const bool moved = valid_ && ready;
    if (moved) {
      queue_.pop_front();
      valid_ = false;
    }
    if (!valid_) {
      choose();
    }
    return moved;
  }

 private:
  void choose() { valid_ = !queue_.empty() && !rng_.percent(idle_percent_); }

  Rng& rng_;
  unsigned idle_percent_;
  std::deque<std::uint64_t> queue_;
  bool valid_ = false;
};

class StreamSink {
 public:
  // stall_percent: chance that ready is low in a cycle.
  StreamSink(Rng& rng, unsigned stall_percent) : rng_(rng), stall_percent_(stall_percent) {
    choose();
  }

  bool ready() const { return ready_ && !held_; }

  // Force ready low (true) or back to random (false), e.g. for a deliberate long stall.
  void hold(bool held) { held_ = held; }

  // The clock edge; `valid` is the dut's valid before the edge. Returns whether a beat moved.
  bool edge(bool valid) {
    const bool moved = valid && ready();
    choose();
    return moved;
  }

 private:
  void choose() { ready_ = !rng_.percent(stall_percent_); }

  Rng& rng_;
  unsigned stall_percent_;
  bool ready_ = true;
  bool held_ = false;
};

}  // namespace dmvr::sim
