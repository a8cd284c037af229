// Non-template parts of the harness: failure messages, seeds, trace requests from the
// environment.
#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "dmvr/harness/failure.h"
#include "dmvr/harness/seed.h"
#include "dmvr/harness/trace.h"

namespace dmvr::sim {

void fail(const std::string& unit, std::uint64_t cycle, const std::string& what) {
  throw Failure(unit + ": cycle " + std::to_string(cycle) + ": " + what);
}

std::string hex(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%" PRIx64, value);
  return text;
}

namespace {

// Whole string as an unsigned number (decimal or 0x hex), or throw naming the variable.
std::uint64_t parse_env_number(const char* variable, const char* text) {
  char* end = nullptr;
  const unsigned long long value = std::strtoull(text, &end, 0);
  if (end == text || *end != '\0') {
    throw Failure(std::string(variable) + "=" + text + " is not a number");
  }
  return value;
}

std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t base_seed() {
  static const std::uint64_t seed = [] {
    if (const char* text = std::getenv("DMVR_SEED"); text != nullptr && *text != '\0') {
      return parse_env_number("DMVR_SEED", text);
    }
    std::random_device device;
    return (std::uint64_t{device()} << 32) ^ device();
  }();
  return seed;
}

std::uint64_t test_seed(const std::string& name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a of the name
  for (unsigned char c : name) {
    h = (h ^ c) * 0x100000001b3ULL;
  }
  const std::uint64_t seed = mix(base_seed() ^ h);
  std::printf("[dmvr] %s: seed %" PRIu64 " (base %" PRIu64 "; repeat with DMVR_SEED=%" PRIu64
              ")\n",
              name.c_str(), seed, base_seed(), base_seed());
  std::fflush(stdout);
  return seed;
}

TraceRequest TraceRequest::from_env(const std::string& name) {
  TraceRequest request;
  const char* file = std::getenv("DMVR_TRACE");
  if (file == nullptr || *file == '\0') {
    return request;
  }
  std::string safe;
  for (unsigned char c : name) {
    safe += (std::isalnum(c) || c == '_' || c == '.' || c == '-') ? static_cast<char>(c) : '_';
  }
  request.file = file;
  for (std::size_t at = request.file.find("%n"); at != std::string::npos;
       at = request.file.find("%n", at + safe.size())) {
    request.file.replace(at, 2, safe);
  }
  if (const char* start = std::getenv("DMVR_TRACE_START"); start != nullptr && *start != '\0') {
    request.start = parse_env_number("DMVR_TRACE_START", start);
  }
  if (const char* end = std::getenv("DMVR_TRACE_END"); end != nullptr && *end != '\0') {
    request.end = parse_env_number("DMVR_TRACE_END", end);
  }
  return request;
}

}  // namespace dmvr::sim
