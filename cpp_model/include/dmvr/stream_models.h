// Cycle-level models of the stream primitives in hdl/common: what a scoreboard and a
// cycle-by-cycle comparison need (which beats move at each edge, and the outputs between edges).
//   dmvr::StreamQueueModel  behaviour shared by the skid buffer and the synchronous FIFO
//   dmvr::SkidBufferModel   hdl/common/dmvr_skid_buffer.sv  (cycle-exact)
//   dmvr::SyncFifoModel     hdl/common/dmvr_fifo_sync.sv    (cycle-exact, incl. level_o)
//   dmvr::AsyncFifoModel    hdl/common/dmvr_fifo_async.sv   (exact at every clock edge)
// Integers only. A beat is an unsigned integer of up to 64 bits; the caller masks it to the
// unit's Width. Usage per clock edge: read in_ready()/out_valid()/out_data() (the values the
// RTL shows before the edge), then call edge() with the inputs the RTL sees at that edge.
#pragma once

#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>

namespace dmvr {

using Beat = std::uint64_t;

// Which beats moved at an edge (valid && ready on that side).
struct StreamMoves {
  bool in = false;
  bool out = false;
};

// A unit with one clock that holds up to `capacity` beats and shows each accepted beat at its
// output one edge later: out_valid = (held > 0), in_ready = (held < capacity), out_data = oldest.
// Both the skid buffer (capacity 2) and the synchronous FIFO (capacity Depth) behave like this.
class StreamQueueModel {
 public:
  explicit StreamQueueModel(unsigned capacity) : capacity_(capacity) {
    if (capacity == 0) {
      throw std::invalid_argument("StreamQueueModel: capacity must be >= 1");
    }
  }

  bool in_ready() const { return held_.size() < capacity_; }
  bool out_valid() const { return !held_.empty(); }
  // Oldest beat; only meaningful while out_valid().
  Beat out_data() const { return held_.empty() ? 0 : held_.front(); }
  unsigned level() const { return static_cast<unsigned>(held_.size()); }
  unsigned capacity() const { return capacity_; }

  // Reset: the unit empties (a reset edge; inputs are ignored).
  void reset() { held_.clear(); }

  // One rising edge with the inputs seen at it.
  StreamMoves edge(bool in_valid, Beat in_data, bool out_ready) {
    const StreamMoves moved{in_valid && in_ready(), out_valid() && out_ready};
    if (moved.out) {
      held_.pop_front();
    }
    if (moved.in) {
      held_.push_back(in_data);
    }
    return moved;
  }

 private:
  unsigned capacity_;
  std::deque<Beat> held_;
};

// dmvr_skid_buffer: an output register and a skid register, i.e. two beats.
class SkidBufferModel : public StreamQueueModel {
 public:
  SkidBufferModel() : StreamQueueModel(2) {}
};

// dmvr_fifo_sync #(.Depth(depth)): level() is level_o.
class SyncFifoModel : public StreamQueueModel {
 public:
  explicit SyncFifoModel(unsigned depth) : StreamQueueModel(checked_depth(depth)) {}

 private:
  static unsigned checked_depth(unsigned depth) {
    if (depth < 2 || (depth & (depth - 1)) != 0) {
      throw std::invalid_argument("SyncFifoModel: depth " + std::to_string(depth) +
                                  " is not a power of two >= 2");
    }
    return depth;
  }
};

// dmvr_fifo_async #(.Depth(depth)), modelled at pointer level, exact at every edge of either
// clock (the simulator has no metastability, so a synchroniser is a 2-edge delay):
//  - the write side counts beats written (wr), the read side beats taken from the RAM (rd),
//    both modulo 2*depth, published from flops;
//  - each side sees the other's count through two flops of its own clock (seen_rd, seen_wr);
//  - in_ready (a flop) = after this edge's write, wr - seen_rd != depth;
//  - the read side's output register refills from the RAM when it is empty or leaves now and
//    rd != seen_wr.
// Inputs are the values before the edge; when both clocks rise at once, each side samples the
// other's pre-edge state, as non-blocking assignments do.
class AsyncFifoModel {
 public:
  explicit AsyncFifoModel(unsigned depth) : depth_(depth), modulus_(2 * depth) {
    if (depth < 2 || (depth & (depth - 1)) != 0) {
      throw std::invalid_argument("AsyncFifoModel: depth " + std::to_string(depth) +
                                  " is not a power of two >= 2");
    }
    reset_write();
    reset_read();
  }

  // Write-domain outputs.
  bool in_ready() const { return in_ready_; }
  // Read-domain outputs.
  bool out_valid() const { return out_valid_; }
  Beat out_data() const { return out_data_; }
  // Beats in the RAM (not yet in the output register); never more than depth.
  unsigned ram_level() const { return static_cast<unsigned>(ram_.size()); }
  unsigned depth() const { return depth_; }

  // One instant at which wr_clk (wr_edge) and/or rd_clk (rd_edge) rise. wr_rst / rd_rst are the
  // synchronous resets seen at those edges.
  StreamMoves edge(bool wr_edge, bool rd_edge, bool wr_rst, bool rd_rst, bool in_valid,
                   Beat in_data, bool out_ready) {
    // Pre-edge values that cross the clock domains.
    const unsigned wr_published = wr_;
    const unsigned rd_published = rd_;
    StreamMoves moved;

    if (wr_edge) {
      if (wr_rst) {
        reset_write();
      } else {
        moved.in = in_valid && in_ready_;
        if (moved.in) {
          ram_.push_back(in_data);
          wr_ = (wr_ + 1) % modulus_;
          if (ram_.size() > depth_) {
            throw std::logic_error("AsyncFifoModel: RAM overflow (model broken)");
          }
        }
        in_ready_ = (wr_ + modulus_ - seen_rd_[1]) % modulus_ != depth_;
        seen_rd_[1] = seen_rd_[0];
        seen_rd_[0] = rd_published;
      }
    }

    if (rd_edge) {
      if (rd_rst) {
        reset_read();
      } else {
        moved.out = out_valid_ && out_ready;
        const bool fetch = rd_ != seen_wr_[1] && (!out_valid_ || out_ready);
        if (fetch) {
          if (ram_.empty()) {
            throw std::logic_error("AsyncFifoModel: read of an empty RAM (model broken)");
          }
          out_data_ = ram_.front();
          ram_.pop_front();
          rd_ = (rd_ + 1) % modulus_;
        }
        out_valid_ = fetch || (out_valid_ && !out_ready);
        seen_wr_[1] = seen_wr_[0];
        seen_wr_[0] = wr_published;
      }
    }
    return moved;
  }

 private:
  // Reset only ever happens on both sides together (see the RTL header), so the RAM is
  // cleared by whichever side resets; the pointers of both then start at 0.
  void reset_write() {
    wr_ = 0;
    seen_rd_[0] = seen_rd_[1] = 0;
    in_ready_ = false;
    ram_.clear();
  }
  void reset_read() {
    rd_ = 0;
    seen_wr_[0] = seen_wr_[1] = 0;
    out_valid_ = false;
    out_data_ = 0;
    ram_.clear();
  }

  unsigned depth_;
  unsigned modulus_;
  unsigned wr_ = 0;
  unsigned rd_ = 0;
  unsigned seen_rd_[2] = {0, 0};  // [0] first synchroniser flop, [1] second
  unsigned seen_wr_[2] = {0, 0};
  bool in_ready_ = false;
  bool out_valid_ = false;
  Beat out_data_ = 0;
  std::deque<Beat> ram_;  // written, not yet taken by the read side, oldest first
};

}  // namespace dmvr
