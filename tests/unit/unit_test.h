// What the RTL unit tests share beyond the harness, which does not depend on GoogleTest: the
// running test's name, the standard traffic profiles, the bench every run starts from, test
// names for INSTANTIATE_TEST_SUITE_P, and the throughput checks.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/stream_dut.h"

namespace dmvr::unit {

// "Suite.Name" of the running test.
inline std::string current_test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name();
}

// Source idles crossed with sink stalls.
inline const std::vector<dmvr::sim::TrafficProfile> kTrafficProfiles = {
    {"idle0_stall0", 0, 0},     {"idle0_stall50", 0, 50},   {"idle50_stall0", 50, 0},
    {"idle30_stall30", 30, 30}, {"idle10_stall90", 10, 90}, {"idle90_stall10", 90, 10},
};

// The start of every run: the seed, printed and derived from the test's name (which also names
// the trace file), the unit's label for messages ("dmvr_fifo_sync[rtl_w8_d2]"), and the dut of
// the parameter point (which has `name` and `make`).
template <class Ports>
struct Bench {
  template <class Point>
  Bench(const char* unit, const Point& point, const std::string& also = {})
      : name(current_test_name()),
        label(std::string(unit) + "[" + point.name + (also.empty() ? "" : ", " + also) + "]"),
        rng(dmvr::sim::test_seed(name)),
        dut(point.make(name, rng.next())) {}
  std::string name;
  std::string label;
  dmvr::sim::Rng rng;
  std::unique_ptr<Ports> dut;
};

// Test name from the parameters' `name`s, joined by '_' (rtl_w8_d2_idle0_stall0).
struct ParamName {
  template <class T>
  std::string operator()(const ::testing::TestParamInfo<T>& info) const {
    return join(info.param);
  }
  template <class T>
  static std::string join(const T& param) {
    return param.name;
  }
  template <class... T>
  static std::string join(const std::tuple<T...>& params) {
    std::string name;
    std::apply([&name](const auto&... param) { ((name += join(param) + "_"), ...); }, params);
    name.pop_back();
    return name;
  }
};

// When numbers run from the first to the last without a gap: a beat at every edge.
inline void expect_gapless(const std::vector<std::uint64_t>& at, const char* side) {
  ASSERT_FALSE(at.empty());
  EXPECT_EQ(at.back() - at.front(), at.size() - 1)
      << side << " side missed edges: a bubble where a beat should have moved";
}

// A single-clock unit without idles or stalls: every beat in and out, one per cycle, each out
// `latency` cycles after it went in, ready never low.
inline void expect_full_throughput(const dmvr::sim::StreamLog& log, unsigned beats,
                                   unsigned latency) {
  ASSERT_EQ(log.in_at.size(), beats);
  ASSERT_EQ(log.out_at.size(), beats);
  EXPECT_EQ(log.out_at.front(), log.in_at.front() + latency) << "latency";
  expect_gapless(log.in_at, "input");
  expect_gapless(log.out_at, "output");
  EXPECT_EQ(log.in_stalls, 0u);
}

// Ray queueing (docs/interfaces.md §8.10): the beats of rays, ray r in slot slot_of(r) of
// `slots`, interleaved beat by beat in random order (often twice the same slot in a row), each
// slot's beats in the order of its rays. One slot gives the rays back to back.
template <class Beat, class SlotOf>
std::vector<Beat> interleave_slots(const std::vector<std::vector<Beat>>& rays, unsigned slots,
                                   SlotOf slot_of, dmvr::sim::Rng& rng) {
  std::vector<std::deque<Beat>> queued(slots);
  for (std::size_t r = 0; r < rays.size(); ++r) {
    std::deque<Beat>& queue = queued.at(slot_of(r));
    queue.insert(queue.end(), rays[r].begin(), rays[r].end());
  }
  std::vector<Beat> beats;
  unsigned slot = 0;
  while (true) {
    std::vector<unsigned> waiting;
    for (unsigned s = 0; s < slots; ++s) {
      if (!queued[s].empty()) waiting.push_back(s);
    }
    if (waiting.empty()) return beats;
    if (queued[slot].empty() || !rng.percent(30)) {
      slot = waiting[rng.below(static_cast<std::uint32_t>(waiting.size()))];
    }
    beats.push_back(queued[slot].front());
    queued[slot].pop_front();
  }
}

}  // namespace dmvr::unit
