// dmvr::sim::Failure: what the harness throws when a simulation goes wrong (scoreboard mismatch,
// watchdog, RTL assertion). The message starts with the unit's name and gives the cycle, so a
// GoogleTest failure line says where to look; the test's printed seed repeats the run.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace dmvr::sim {

class Failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<unit>: cycle <n>: <what>"
[[noreturn]] void fail(const std::string& unit, std::uint64_t cycle, const std::string& what);

// Hexadecimal text of a beat, for messages.
std::string hex(std::uint64_t value);

// fail() unless a dut output equals what the model predicts:
// "<port> = <rtl>, model says <model><detail>".
inline void check_port(const std::string& unit, std::uint64_t cycle, const char* port,
                       std::uint64_t rtl, std::uint64_t model, const std::string& detail = {}) {
  if (rtl != model) {
    fail(unit, cycle, std::string(port) + " = " + hex(rtl) + ", model says " + hex(model) + detail);
  }
}

}  // namespace dmvr::sim
