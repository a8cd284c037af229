// The harness's own tests: the checks the unit tests rely on do fail when they should
// (scoreboard on a lost, duplicated, corrupted or missing beat; watchdog on a hang; RTL
// assertions), the drivers keep the valid/ready contract, tracing honours its window, and the
// models behave as their headers say.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "Vdmvr_fifo_sync_w8_d2.h"
#ifdef DMVR_NETLIST
#include "Vdmvr_fifo_sync_netlist.h"
#endif
#include "dmvr/harness/clocks.h"
#include "dmvr/harness/failure.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/scoreboard.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/simulation.h"
#include "dmvr/harness/stream.h"
#include "dmvr/harness/stream_dut.h"
#include "dmvr/harness/watchdog.h"
#include "dmvr/stream_models.h"

namespace {

using dmvr::sim::Failure;

TEST(Scoreboard, PassesInOrderStream) {
  dmvr::sim::Scoreboard<> sb("unit");
  for (std::uint64_t v = 0; v < 10; ++v) {
    sb.expect(v);
  }
  for (std::uint64_t v = 0; v < 10; ++v) {
    sb.observe(v, v);
  }
  EXPECT_NO_THROW(sb.finish(10));
  EXPECT_EQ(sb.matched(), 10u);
}

TEST(Scoreboard, CatchesDroppedBeat) {
  dmvr::sim::Scoreboard<> sb("unit");
  sb.expect(1);
  sb.expect(2);
  sb.expect(3);
  sb.observe(1, 5);
  EXPECT_THROW(sb.observe(3, 6), Failure);  // 2 was dropped
}

TEST(Scoreboard, CatchesDuplicatedBeat) {
  dmvr::sim::Scoreboard<> sb("unit");
  sb.expect(1);
  sb.observe(1, 5);
  EXPECT_THROW(sb.observe(1, 6), Failure);
}

TEST(Scoreboard, CatchesMissingBeatAtFinish) {
  dmvr::sim::Scoreboard<> sb("unit");
  sb.expect(1);
  sb.expect(2);
  sb.observe(1, 5);
  EXPECT_THROW(sb.finish(9), Failure);
}

TEST(Scoreboard, MessageNamesUnitAndCycle) {
  dmvr::sim::Scoreboard<> sb("dmvr_x");
  sb.expect(0xab);
  try {
    sb.observe(0xcd, 42);
    FAIL() << "no throw";
  } catch (const Failure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dmvr_x: cycle 42"), std::string::npos) << what;
    EXPECT_NE(what.find("0xcd"), std::string::npos) << what;
    EXPECT_NE(what.find("0xab"), std::string::npos) << what;
  }
}

TEST(Watchdog, FiresNamingTheUnit) {
  dmvr::sim::Watchdog dog("dmvr_y", 10);
  dog.cycle(0, true);
  for (std::uint64_t c = 1; c < 10; ++c) {
    dog.cycle(c, false);
  }
  try {
    dog.cycle(10, false);
    FAIL() << "no throw";
  } catch (const Failure& e) {
    EXPECT_NE(std::string(e.what()).find("dmvr_y"), std::string::npos);
  }
}

// A watchdog made late in a run (after a long set-up) counts from its first call.
TEST(Watchdog, CountsFromItsFirstCall) {
  dmvr::sim::Watchdog dog("u", 10);
  for (std::uint64_t c = 1000; c < 1010; ++c) dog.cycle(c, false);
  EXPECT_THROW(dog.cycle(1010, false), Failure);
}

TEST(Watchdog, QuietWhenIdleOrMoving) {
  dmvr::sim::Watchdog dog("u", 3);
  for (std::uint64_t c = 0; c < 100; ++c) {
    dog.cycle(c, c % 3 == 0);
  }
  for (std::uint64_t c = 100; c < 200; ++c) {
    dog.cycle(c, false, /*busy=*/false);
  }
  SUCCEED();
}

TEST(StreamSource, HoldsBeatUntilAcceptedAndNeverLooksAtReady) {
  dmvr::sim::Rng rng(1);
  dmvr::sim::StreamSource source(rng, 50);
  for (std::uint64_t v = 0; v < 200; ++v) {
    source.push(v);
  }
  std::uint64_t next = 0;
  for (int cycle = 0; cycle < 2000 && next < 200; ++cycle) {
    const bool valid = source.valid();
    const std::uint64_t data = source.data();
    const bool ready = rng.percent(50);
    if (valid) {
      EXPECT_EQ(data, next);
    }
    const bool moved = source.edge(ready);
    EXPECT_EQ(moved, valid && ready);
    if (moved) {
      ++next;
    } else if (valid) {
      EXPECT_TRUE(source.valid()) << "valid dropped before the beat moved";
      EXPECT_EQ(source.data(), data);
    }
  }
  EXPECT_EQ(next, 200u);
}

TEST(Rng, SameSeedSameSequence) {
  dmvr::sim::Rng a(99);
  dmvr::sim::Rng b(99);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(a.next(), b.next());
  }
  dmvr::sim::Rng c(7);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_LT(c.bits(5), 32u);
    EXPECT_LT(c.below(7), 7u);
  }
}

TEST(ClockScheduler, PciAgainstCore) {
  dmvr::sim::ClockScheduler s;
  const unsigned core = s.add("core", 10000);
  const unsigned pci = s.add("pci", 30000);
  unsigned together = 0;
  while (s.now_ps() < 300000) {
    const auto e = s.next();
    if (e.rises(core) && e.rises(pci)) {
      ++together;
    }
  }
  EXPECT_EQ(s.rises(core), 31u);  // 0, 10, ..., 300 ns
  EXPECT_EQ(s.rises(pci), 11u);
  EXPECT_EQ(together, 11u);  // every PCI edge coincides with a core edge
}

TEST(Models, SyncFifoCapacityAndOrder) {
  dmvr::SyncFifoModel m(4);
  for (std::uint64_t v = 0; v < 6; ++v) {
    m.edge(true, v, false);
  }
  EXPECT_EQ(m.level(), 4u);
  EXPECT_FALSE(m.in_ready());
  EXPECT_EQ(m.out_data(), 0u);
  EXPECT_THROW(dmvr::SyncFifoModel(3), std::invalid_argument);
}

TEST(Models, AsyncFifoSeesWritesAfterSynchroniser) {
  dmvr::AsyncFifoModel m(4);
  m.edge(true, true, false, false, false, 0, false);  // out of reset: in_ready rises
  ASSERT_TRUE(m.in_ready());
  m.edge(true, false, false, false, true, 7, true);  // write one beat
  // Read edges 1 and 2 move the write pointer through the synchroniser, edge 3 fetches.
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(m.out_valid());
    m.edge(false, true, false, false, false, 0, true);
  }
  EXPECT_TRUE(m.out_valid());
  EXPECT_EQ(m.out_data(), 7u);
}

// run_clocked() compares every cycle: a FIFO of Depth 2 is a 2-beat queue, not a 3-beat one
// (in_ready_o differs once two beats wait).
TEST(RunClocked, CatchesModelMismatch) {
  const auto run = [](unsigned capacity) {
    dmvr::sim::StreamDut<Vdmvr_fifo_sync_w8_d2> dut("run_clocked", 1);
    dmvr::StreamQueueModel model(capacity);
    dmvr::sim::StreamTraffic traffic("u", 2, 8, {"busy", 30, 60}, 200, 100);
    dmvr::sim::run_clocked(dut, model, traffic);
  };
  EXPECT_NO_THROW(run(2));
  EXPECT_THROW(run(3), Failure);
}

// An RTL assertion turns into a Failure (InHold: data changed while valid waited).
TEST(Simulation, RtlAssertionThrows) {
  dmvr::sim::Clocked<Vdmvr_fifo_sync_w8_d2> sim("assert_test", 1, dmvr::sim::TraceRequest{});
  sim->in_valid_i = 0;
  sim->out_ready_i = 0;
  sim.reset();
  EXPECT_THROW(
      {
        for (int c = 0; c < 10; ++c) {  // fill it, then keep changing data while not ready
          sim->in_valid_i = 1;
          sim->in_data_i = static_cast<CData>(c);
          sim.tick();
        }
      },
      Failure);
}

// A trace covers only its window and is written only when the window is reached.
TEST(Simulation, TraceWindow) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dmvr_trace_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "w.fst";
  const fs::path never = dir / "never.fst";
  {
    dmvr::sim::Clocked<Vdmvr_fifo_sync_w8_d2> sim("t", 1,
                                                  dmvr::sim::TraceRequest{file.string(), 5, 10});
    dmvr::sim::Clocked<Vdmvr_fifo_sync_w8_d2> late(
        "t2", 1, dmvr::sim::TraceRequest{never.string(), 1000, 2000});
    sim->in_valid_i = 0;
    late->in_valid_i = 0;
    sim.reset();
    late.reset();
    for (int c = 0; c < 20; ++c) {
      sim.tick();
      late.tick();
    }
  }
  EXPECT_TRUE(fs::exists(file));
  EXPECT_GT(fs::file_size(file), 0u);
  EXPECT_FALSE(fs::exists(never));
  fs::remove_all(dir);
}

TEST(TraceRequest, FromEnvironment) {
  setenv("DMVR_TRACE", "/tmp/x_%n.fst", 1);
  setenv("DMVR_TRACE_START", "100", 1);
  setenv("DMVR_TRACE_END", "0x200", 1);
  const auto r = dmvr::sim::TraceRequest::from_env("Suite/Test.name/1");
  unsetenv("DMVR_TRACE");
  unsetenv("DMVR_TRACE_START");
  unsetenv("DMVR_TRACE_END");
  EXPECT_EQ(r.file, "/tmp/x_Suite_Test.name_1.fst");
  EXPECT_EQ(r.start, 100u);
  EXPECT_EQ(r.end, 512u);
  EXPECT_FALSE(dmvr::sim::TraceRequest::from_env("x").enabled());
}

#ifdef DMVR_NETLIST
// Netlist models are verilated without tracing: asking for a trace says so.
TEST(Simulation, TraceOnUntracedModelThrows) {
  EXPECT_THROW(dmvr::sim::Clocked<Vdmvr_fifo_sync_netlist>(
                   "n", 1, dmvr::sim::TraceRequest{"/tmp/never.fst", 0, 1}),
               Failure);
}
#endif

}  // namespace
