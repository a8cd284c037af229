// Seeds for randomised tests. One base seed per process, from $DMVR_SEED (decimal or 0x...) or
// else from std::random_device; each test derives its own seed from the base and its name, so
// one DMVR_SEED=<base> repeats every test of a run. test_seed() prints both.
#pragma once

#include <cstdint>
#include <string>

namespace dmvr::sim {

// The process's base seed (read or drawn once).
std::uint64_t base_seed();

// Seed for the test called `name`; prints
// "[dmvr] <name>: seed <s> (base <b>; repeat with DMVR_SEED=<b>)".
std::uint64_t test_seed(const std::string& name);

}  // namespace dmvr::sim
