// The start-up check of every verilated configuration: the widths its package was generated
// with (Verilator's public package constants) against the dmvr::Formats the model runs with.
#pragma once

#include <string>

#include "dmvr/formats.h"
#include "dmvr/harness/failure.h"

namespace dmvr::sim {

// Pkg is the verilated package class, e.g. Vdmvr_rpu_dmvr_fixed_pkg.
template <class Pkg>
Formats package_formats() {
  Formats f;
#define DMVR_FORMAT_FROM_PACKAGE(key, constant, lo, hi) f.key = static_cast<int>(Pkg::constant);
  DMVR_FORMAT_FIELDS(DMVR_FORMAT_FROM_PACKAGE)
#undef DMVR_FORMAT_FROM_PACKAGE
  return f;
}

// Throws a Failure naming the model and every width that differs.
inline void require_formats(const std::string& model, const Formats& built,
                            const Formats& expected) {
  std::string diff;
#define DMVR_FORMAT_DIFF(key, constant, lo, hi)                                           \
  if (built.key != expected.key)                                                          \
    diff += std::string(diff.empty() ? "" : ", ") + #key " built " +                      \
            std::to_string(built.key) + " expected " + std::to_string(expected.key);
  DMVR_FORMAT_FIELDS(DMVR_FORMAT_DIFF)
#undef DMVR_FORMAT_DIFF
  if (!diff.empty()) throw Failure(model + ": package widths differ from the model's: " + diff);
}

}  // namespace dmvr::sim
