// dmvr::sim::IdealMemory: a cycle-level ideal voxel memory behind the RPU's memory port
// (docs/interfaces.md §8.8 `mem_req`, `mem_rsp`; DESIGN §3 "an ideal memory (configurable
// latency, optional reordering) behind the same port"). It answers every request (tag, base)
// with the eight words of dmvr::VoxelMemory at min(base + d, n - 1) per axis, in the order
// dx + 2·dy + 4·dz (the memory clamps: read_neighbours(neighbour_box(base, dims)), exactly the
// fixed model's read). Not a template over the verilated model: plain calls once per cycle, so
// a unit test and the RPU top's harness drive it alike.
//
// Use, every cycle (single clock):
//   dut.req_ready_i = mem.req_ready();
//   dut.rsp_valid_i = mem.rsp_valid();  pack_mem_rsp(dut.rsp_data_i, tag_bits, mem.rsp_tag(),
//                                                    mem.rsp_words());
//   eval; then at the edge
//   mem.step(req_valid && mem.req_ready(), tag, base, mem.rsp_valid() && rsp_ready);
// The outputs depend only on the memory's state (never combinationally on the dut), and a
// presented response holds (valid, tag, words) until it moves: the valid/ready contract.
//
// Timing. A request taken at edge t can move as a response at edge t + latency + j at the
// earliest, j uniform in [0, jitter] per request (latency >= 1; latency 1: the response is
// valid in the cycle after the request moved). In order (reorder = false): responses leave in
// request order, so a slow request holds back the ones behind it. Reordered: when no response is
// presented, one of the requests that are due is picked at random, or with youngest_first the
// one taken last (adversarial: the oldest waits while younger ones keep coming). gap_percent: in a cycle where
// a response could be presented, the chance that none is (a random response gap).
// max_outstanding: req_ready() is low while that many requests are taken and not answered.
// Counters: requests, responses, the largest number outstanding after any edge.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/pipeline.h"
#include "dmvr/fixed/sample_address.h"
#include "dmvr/harness/ports.h"
#include "dmvr/harness/random.h"

namespace dmvr::sim {

struct IdealMemoryConfig {
  unsigned latency = 4;            // cycles from a request to its earliest response, >= 1
  unsigned jitter = 0;             // extra random latency per request, 0..jitter cycles
  bool reorder = false;            // responses in random order instead of request order
  unsigned max_outstanding = 64;   // req_ready() low at this many outstanding, >= 1
  unsigned gap_percent = 0;        // chance of no response in a cycle that could have one
  bool youngest_first = false;     // reordered: the youngest due request first, not a random one
};

class IdealMemory {
 public:
  using Words = std::array<std::uint32_t, 8>;

  // `voxels` (dims and words) and `rng` must outlive the memory.
  IdealMemory(const dmvr::VoxelMemory& voxels, const IdealMemoryConfig& config, Rng& rng)
      : voxels_(voxels), config_(config), rng_(rng) {
    if (config_.latency < 1) throw std::invalid_argument("IdealMemory: latency must be >= 1");
    if (config_.max_outstanding < 1) {
      throw std::invalid_argument("IdealMemory: max_outstanding must be >= 1");
    }
  }

  // Forget every request (with the dut's reset); counters restart.
  void reset() {
    pending_.clear();
    presented_ = -1;
    now_ = 0;
    requests_ = responses_ = max_outstanding_seen_ = 0;
  }

  bool req_ready() const { return pending_.size() < config_.max_outstanding; }
  bool rsp_valid() const { return presented_ >= 0; }
  std::uint64_t rsp_tag() const { return rsp_valid() ? current().tag : 0; }
  const Words& rsp_words() const { return rsp_valid() ? current().words : zero_; }

  // The clock edge: what moved (as the dut and the memory showed it before the edge). A
  // request's base is the one of mem_req, before the clamp.
  void step(bool req_fire, std::uint64_t tag, const dmvr::Vec3i& base, bool rsp_fire) {
    if (rsp_fire) {
      if (!rsp_valid()) throw std::logic_error("IdealMemory: rsp_fire without a response");
      pending_.erase(pending_.begin() + presented_);
      presented_ = -1;
      ++responses_;
    }
    if (req_fire) {
      if (!req_ready()) throw std::logic_error("IdealMemory: req_fire while not ready");
      for (const auto& b : base) {
        if (b < 0) throw std::out_of_range("IdealMemory: negative base voxel");
      }
      Pending p;
      p.tag = tag;
      p.due = now_ + config_.latency +
              (config_.jitter ? rng_.below(config_.jitter + 1) : 0);
      p.words = voxels_.read_neighbours(dmvr::neighbour_box(base, voxels_.dims));
      pending_.push_back(p);
      ++requests_;
    }
    ++now_;
    if (pending_.size() > max_outstanding_seen_) max_outstanding_seen_ = pending_.size();
    if (presented_ < 0) choose();
  }

  std::uint64_t requests() const { return requests_; }
  std::uint64_t responses() const { return responses_; }
  std::uint64_t max_outstanding() const { return max_outstanding_seen_; }
  std::size_t outstanding() const { return pending_.size(); }
  const IdealMemoryConfig& config() const { return config_; }

 private:
  struct Pending {
    std::uint64_t tag = 0;
    std::uint64_t due = 0;  // the first edge at which it may move
    Words words{};
  };

  const Pending& current() const { return pending_[static_cast<std::size_t>(presented_)]; }

  // The response for the coming cycle (none presented now).
  void choose() {
    if (pending_.empty()) return;
    if (config_.gap_percent && rng_.percent(config_.gap_percent)) return;
    if (!config_.reorder) {
      if (pending_.front().due <= now_) presented_ = 0;
      return;
    }
    std::vector<std::size_t> due;
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      if (pending_[i].due <= now_) due.push_back(i);
    }
    if (due.empty()) return;
    presented_ = static_cast<long>(
        config_.youngest_first ? due.back()
                               : due[rng_.below(static_cast<std::uint32_t>(due.size()))]);
  }

  const dmvr::VoxelMemory& voxels_;
  IdealMemoryConfig config_;
  Rng& rng_;
  std::vector<Pending> pending_;  // in request order
  long presented_ = -1;           // index into pending_, -1: no response this cycle
  std::uint64_t now_ = 0;         // edges so far
  std::uint64_t requests_ = 0, responses_ = 0, max_outstanding_seen_ = 0;
  static inline const Words zero_{};
};

// mem_req, LSB first: tag [tag_bits], base x, y, z [dim_bits each], level [4].
struct MemRequest {
  std::uint64_t tag = 0;
  dmvr::Vec3i base{};
  unsigned level = 0;
  bool operator==(const MemRequest&) const = default;
};

inline constexpr unsigned kMemLevelBits = 4;
inline constexpr unsigned kVoxelWordBits = 32;

template <class Port>
MemRequest unpack_mem_req(const Port& req_data, unsigned tag_bits, unsigned dim_bits) {
  MemRequest r;
  r.tag = port_bits(req_data, 0, tag_bits);
  for (unsigned a = 0; a < 3; ++a) {
    r.base[a] = static_cast<int64_t>(port_bits(req_data, tag_bits + a * dim_bits, dim_bits));
  }
  r.level = static_cast<unsigned>(port_bits(req_data, tag_bits + 3 * dim_bits, kMemLevelBits));
  return r;
}

// mem_rsp, LSB first: tag [tag_bits], the eight words [8 x 32] (dx + 2·dy + 4·dz).
template <class Port>
void pack_mem_rsp(Port& rsp_data, unsigned tag_bits, std::uint64_t tag,
                  const IdealMemory::Words& words) {
  set_port_bits(rsp_data, 0, tag_bits, tag);
  for (unsigned i = 0; i < 8; ++i) {
    set_port_bits(rsp_data, tag_bits + i * kVoxelWordBits, kVoxelWordBits, words[i]);
  }
}

}  // namespace dmvr::sim
